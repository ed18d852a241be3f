# The traversal's inner loops are a few instructions long; where they happen to fall relative to
# 64-byte fetch blocks changed their speed by a quarter between builds, so pin them to one.
set_source_files_properties(src/free_space.cpp PROPERTIES COMPILE_OPTIONS -falign-loops=64)
gridfuse_add_plugin(gridfuse_laser_endpoints SOURCES src/laser_endpoints.cpp src/free_space.cpp)
gridfuse_add_plugin_test(gridfuse_laser_endpoints SOURCES test/laser_endpoints_test.cpp)
