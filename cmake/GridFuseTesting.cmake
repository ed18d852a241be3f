# gridfuse_add_plugin_test(<plugin> SOURCES <test.cpp>... [LIBRARIES <lib>...] [DEFINITIONS <d>...])
#
# The unit tests of an in-tree plugin (or driver): an executable linking the plugin's OBJECT
# library directly, with the plugin's src/ and the shared test helpers (tests/support) on the
# include path, registered test by test with CTest.
function(gridfuse_add_plugin_test plugin)
  if(NOT GRIDFUSE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;DEFINITIONS" ${ARGN})
  add_executable(${plugin}_tests ${ARG_SOURCES})
  target_link_libraries(${plugin}_tests PRIVATE ${plugin}_obj GTest::gtest_main ${ARG_LIBRARIES})
  target_include_directories(${plugin}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                     ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(${plugin}_tests PRIVATE ${ARG_DEFINITIONS})
  gtest_discover_tests(${plugin}_tests)
endfunction()
