add_subdirectory(plugins)

# Integration tests: the real registry (Boost.DLL) and session runtime on contract plugins.
add_executable(gridfuse_integration_tests registry_test.cpp session_test.cpp)
target_link_libraries(gridfuse_integration_tests PRIVATE gridfuse::core GTest::gtest_main ${CMAKE_DL_LIBS})
add_dependencies(gridfuse_integration_tests ${GRIDFUSE_TEST_PLUGIN_TARGETS})
target_compile_definitions(gridfuse_integration_tests PRIVATE
  GRIDFUSE_TEST_PLUGIN_DIR="${GRIDFUSE_TEST_PLUGIN_DIR}"
  GRIDFUSE_LIFETIME_PLUGIN="$<TARGET_FILE:test_lifetime_probe>"
  GRIDFUSE_NO_EXPORTS_PLUGIN="$<TARGET_FILE:test_no_exports>"
  GRIDFUSE_BAD_VERSION_PLUGIN="$<TARGET_FILE:test_bad_version>")
gtest_discover_tests(gridfuse_integration_tests)
