gridfuse_add_plugin(gridfuse_adpwa SOURCES src/adpwa.cpp)
gridfuse_add_plugin_test(gridfuse_adpwa SOURCES test/adpwa_test.cpp)
