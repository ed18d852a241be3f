gridfuse_add_plugin(gridfuse_afl SOURCES src/afl.cpp src/fuzzy.cpp)
gridfuse_add_plugin_test(gridfuse_afl SOURCES test/afl_test.cpp)
