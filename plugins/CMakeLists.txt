# In-tree plugin unit tests: link the plugin's OBJECT library directly.
function(gridfuse_add_plugin_test plugin)
  if(NOT GRIDFUSE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${plugin}_tests ${ARG_SOURCES})
  target_link_libraries(${plugin}_tests PRIVATE ${plugin}_obj GTest::gtest_main ${ARG_LIBRARIES})
  target_include_directories(${plugin}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                     ${CMAKE_CURRENT_SOURCE_DIR}/src)
  gtest_discover_tests(${plugin}_tests)
endfunction()

add_subdirectory(vote)
add_subdirectory(afl)
add_subdirectory(adpwa)
add_subdirectory(log_odds)
add_subdirectory(sonar_grid)
add_subdirectory(laser_endpoints)
