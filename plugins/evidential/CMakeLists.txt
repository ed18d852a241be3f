gridfuse_add_plugin(gridfuse_evidential SOURCES src/evidential.cpp src/masses.cpp)
gridfuse_add_plugin_test(gridfuse_evidential SOURCES test/evidential_test.cpp)
