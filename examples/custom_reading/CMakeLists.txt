# A driver and a logical sensor that exchange a reading type of their own
# (include/example/point_cloud.hpp), built outside the GridFuse tree against the installed
# package: the core is not rebuilt and has never heard of the type.
#   cmake -S examples/custom_reading -B build-cr -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-cr
#   <prefix>/bin/gridfuse run examples/custom_reading/session.yaml --plugin-path build-cr
cmake_minimum_required(VERSION 3.25)
project(custom_reading LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # the host checks NDEBUG in the build fingerprint
endif()

find_package(GridFuse 0.1 CONFIG REQUIRED)
gridfuse_add_plugin(example_ring_scanner SOURCES src/ring_scanner.cpp)
gridfuse_add_plugin(example_cloud_grid SOURCES src/cloud_grid.cpp)
# The same logical sensor compiled against version 2 of the reading: the host must refuse to wire
# it to the version-1 driver (checked by scripts/sdk-test.sh).
gridfuse_add_plugin(example_cloud_grid_v2 SOURCES src/cloud_grid.cpp OUTPUT_DIR ${CMAKE_BINARY_DIR}/v2)
foreach(t example_ring_scanner example_cloud_grid example_cloud_grid_v2)
  target_include_directories(${t}_obj PRIVATE include)
endforeach()
target_compile_definitions(example_cloud_grid_v2_obj PRIVATE EXAMPLE_POINT_CLOUD_VERSION=2)
