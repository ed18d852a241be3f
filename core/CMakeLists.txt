# libgridfuse_core: the host runtime and everything plugins share. Computes; renders nothing
# (pictures, Markdown, HTML and plots live in the report library, apps/report).
add_library(gridfuse_core SHARED
  src/error.cpp
  src/version.cpp
  src/grid/geometry.cpp
  src/grid/ops.cpp
  src/grid/huge_pages.cpp
  src/io/atomic_file.cpp
  src/io/format.cpp
  src/io/output_dir.cpp
  src/io/grid_csv.cpp
  src/io/map_server.cpp
  src/config/config_node.cpp
  src/plugin/interfaces.cpp
  src/plugin/params.cpp
  src/registry/registry.cpp
  src/registry/elf_check.cpp
  src/registry/registry_json.cpp
  src/blackboard/blackboard.cpp
  src/measures/performance.cpp
  src/measures/map_quality.cpp
  src/world/world.cpp
  src/world/camera_calibration.cpp
  src/session/session_config.cpp
  src/session/wiring.cpp
  src/session/session.cpp
  src/session/allocator.cpp
  src/session/cycle.cpp
  src/session/scan_filter.cpp
  src/session/manifest.cpp
  src/session/outputs.cpp
  src/session/sinks.cpp
  src/session/task_pool.cpp
  src/stats/stats.cpp
  src/stats/scores_csv.cpp
  src/eval/design.cpp
  src/eval/heldout.cpp
  src/eval/runner.cpp
  src/eval/outcome_file.cpp
  src/eval/results_db.cpp
  src/eval/analysis.cpp
  src/eval/outputs.cpp
)
add_library(gridfuse::core ALIAS gridfuse_core)
set_target_properties(gridfuse_core PROPERTIES
  OUTPUT_NAME gridfuse_core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME core)
target_compile_features(gridfuse_core PUBLIC cxx_std_20)
target_include_directories(gridfuse_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gridfuse_core
  PUBLIC Eigen3::Eigen yaml-cpp Boost::headers
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt Threads::Threads SQLite::SQLite3 ${CMAKE_DL_LIBS})
# Floating-point results must not depend on the CPU a kernel clone runs on (gridfuse/kernels/
# simd.hpp) or on -march flags: no multiply-add contraction, for the core and everything built
# against it.
target_compile_options(gridfuse_core PUBLIC -ffp-contract=off)
if(NOT GRIDFUSE_SIMD_CLONES)
  target_compile_definitions(gridfuse_core PUBLIC GRIDFUSE_NO_SIMD_CLONES)
endif()
# boost::dll::fs = std::filesystem: the importing side needs no Boost library.
target_compile_definitions(gridfuse_core PRIVATE
  BOOST_DLL_USE_STD_FS
  GRIDFUSE_VERSION="${PROJECT_VERSION}"
  GRIDFUSE_YAML_CPP_VERSION="${yaml-cpp_VERSION}"
  GRIDFUSE_BUILD_PLUGIN_DIR="${GRIDFUSE_PLUGIN_BUILD_DIR}"
  GRIDFUSE_INSTALLED_PLUGIN_DIR="${GRIDFUSE_PLUGIN_INSTALL_DIR}"
  GRIDFUSE_BUILD_DATA_DIR="${PROJECT_SOURCE_DIR}/datasets")
gridfuse_set_warnings(gridfuse_core)

install(TARGETS gridfuse_core EXPORT GridFuseTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(GRIDFUSE_BUILD_TESTS)
  add_executable(gridfuse_core_tests
    test/blackboard_test.cpp test/config_test.cpp test/grid_test.cpp test/io_test.cpp
    test/measures_test.cpp test/world_test.cpp test/stats_test.cpp test/analysis_test.cpp
    test/outcome_file_test.cpp test/heldout_test.cpp test/task_pool_test.cpp
    test/kernels_test.cpp)
  target_link_libraries(gridfuse_core_tests PRIVATE gridfuse::core GTest::gtest_main)
  target_compile_definitions(gridfuse_core_tests PRIVATE GRIDFUSE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
  gtest_discover_tests(gridfuse_core_tests)
endif()
