gridfuse_add_plugin(gridfuse_carmen_log SOURCES src/carmen_log.cpp)
gridfuse_add_plugin_test(gridfuse_carmen_log SOURCES test/carmen_log_test.cpp
                         DEFINITIONS GRIDFUSE_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
