cmake_minimum_required(VERSION 3.25)
project(GridFuse VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks default to on only when GridFuse is the project being built (not when it
# is pulled into another one with add_subdirectory / FetchContent).
option(GRIDFUSE_SANITIZE "Build with address, undefined-behaviour and float-cast sanitizers" OFF)
option(GRIDFUSE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(GRIDFUSE_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(GRIDFUSE_SIMD_CLONES "Also compile cell-wise kernels and the paste plans' stepping for AVX2, chosen at run time" ON)

# The language standard comes from gridfuse::core (cxx_std_20) to everything that links it.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(GridFuseWarnings)
include(GridFuseSanitizers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)

# Python: the `gridfuse` package (apps/python) and the `python` fusion plugin, built against
# Debian's own interpreter (/usr/bin/python3: the one python3-numpy and pybind11-dev are for), not
# whichever python3 comes first on PATH. Off when pybind11 or the interpreter's headers are missing.
option(GRIDFUSE_PYTHON "Build the Python package and the python fusion plugin" ON)
if(GRIDFUSE_PYTHON AND GRIDFUSE_SANITIZE)
  # An instrumented extension cannot be imported by an interpreter that is not.
  message(STATUS "GridFuse: no Python package in a sanitizer build")
  set(GRIDFUSE_PYTHON OFF)
endif()
if(GRIDFUSE_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module Development.Embed)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(STATUS "GridFuse: no Python package (needs pybind11-dev and python3-dev)")
    set(GRIDFUSE_PYTHON OFF)
  else()
    message(STATUS "GridFuse: Python package for ${Python3_EXECUTABLE} ${Python3_VERSION}")
  endif()
endif()

# Plugins land in one folder of the build tree so the CLI finds them without flags.
set(GRIDFUSE_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
set(GRIDFUSE_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/gridfuse/plugins)
include(GridFusePlugin)
include(GridFuseTesting)

if(GRIDFUSE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# The public robot logs the real-data tests read (scripts/get-datasets.sh fetches them into
# datasets/ of the checkout). Without that folder, a datasets/ folder in a directory beside the
# checkout is used when one holds the logs; tests needing a missing log are skipped.
if(NOT DEFINED GRIDFUSE_TEST_DATA_DIR)
  set(_data "")
  if(EXISTS ${PROJECT_SOURCE_DIR}/datasets)
    set(_data ${PROJECT_SOURCE_DIR}/datasets)
  else()
    file(GLOB _beside LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/../*/datasets)
    foreach(d ${_beside})
      if(IS_DIRECTORY ${d}/carmen_gmapping_corrected AND _data STREQUAL "")
        get_filename_component(_data ${d} ABSOLUTE)
      endif()
    endforeach()
  endif()
  set(GRIDFUSE_TEST_DATA_DIR "${_data}" CACHE PATH "Folder of the public robot logs for the real-data tests")
endif()

include(GridFuseRos1)
add_subdirectory(core)
add_subdirectory(apps/report)
add_subdirectory(plugins)
add_subdirectory(drivers)
add_subdirectory(apps/gridfuse)
if(GRIDFUSE_PYTHON)
  add_subdirectory(apps/python)
endif()
if(GRIDFUSE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GRIDFUSE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gridfuse/configs)
# The documents the configs, help texts and plugin descriptions refer to (docs/algorithms.md).
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md"
        PATTERN "*.png")

# CMake package: find_package(GridFuse CONFIG) gives GridFuse::core and gridfuse_add_plugin().
include(CMakePackageConfigHelpers)
set(GRIDFUSE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/GridFuse)
install(EXPORT GridFuseTargets NAMESPACE GridFuse:: DESTINATION ${GRIDFUSE_CMAKE_DIR})
configure_package_config_file(cmake/GridFuseConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/GridFuseConfig.cmake
                              INSTALL_DESTINATION ${GRIDFUSE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/GridFuseConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/GridFuseConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/GridFuseConfigVersion.cmake
              cmake/GridFusePlugin.cmake DESTINATION ${GRIDFUSE_CMAKE_DIR})
