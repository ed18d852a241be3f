gridfuse_add_plugin(gridfuse_sim_lab SOURCES src/sim_lab.cpp)
if(GRIDFUSE_BUILD_TESTS)
  # The round-trip tests run the real camera pipeline on rendered images.
  add_executable(gridfuse_sim_lab_tests test/sim_lab_test.cpp)
  target_link_libraries(gridfuse_sim_lab_tests PRIVATE gridfuse_sim_lab_obj gridfuse_camera_blobs_obj
                        gridfuse_laser_endpoints_obj gridfuse_sonar_grid_obj GTest::gtest_main)
  target_include_directories(gridfuse_sim_lab_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support src
    ${PROJECT_SOURCE_DIR}/plugins/camera_blobs/src ${PROJECT_SOURCE_DIR}/plugins/laser_endpoints/src
    ${PROJECT_SOURCE_DIR}/plugins/sonar_grid/src)
  target_compile_definitions(gridfuse_sim_lab_tests PRIVATE GRIDFUSE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
  gtest_discover_tests(gridfuse_sim_lab_tests)
endif()
