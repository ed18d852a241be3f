# A GridFuse plugin built outside the GridFuse tree, against the installed package only:
#   cmake -S examples/plugin_template -B build-ext -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-ext && ctest --test-dir build-ext
#   <prefix>/bin/gridfuse run examples/plugin_template/session.yaml --plugin-path build-ext --out out/median
cmake_minimum_required(VERSION 3.25)
project(adpwa_median LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # the host checks NDEBUG in the build fingerprint
endif()

find_package(GridFuse 0.1 CONFIG REQUIRED)
gridfuse_add_plugin(adpwa_median SOURCES src/adpwa_median.cpp)

enable_testing()
find_package(GTest REQUIRED)
add_executable(adpwa_median_test test/adpwa_median_test.cpp)
target_link_libraries(adpwa_median_test PRIVATE adpwa_median_obj GTest::gtest_main)
target_include_directories(adpwa_median_test PRIVATE src)
add_test(NAME adpwa_median_test COMMAND adpwa_median_test)
