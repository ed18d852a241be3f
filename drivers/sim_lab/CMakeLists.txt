gridfuse_add_plugin(gridfuse_sim_lab SOURCES src/sim_lab.cpp)
# The round-trip tests run the real camera pipeline, laser and sonar mappers on rendered readings.
gridfuse_add_plugin_test(gridfuse_sim_lab SOURCES test/sim_lab_test.cpp
  LIBRARIES gridfuse_camera_blobs_obj gridfuse_laser_endpoints_obj gridfuse_sonar_grid_obj
  DEFINITIONS GRIDFUSE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
if(TARGET gridfuse_sim_lab_tests)
  target_include_directories(gridfuse_sim_lab_tests PRIVATE
    ${PROJECT_SOURCE_DIR}/plugins/camera_blobs/src ${PROJECT_SOURCE_DIR}/plugins/laser_endpoints/src
    ${PROJECT_SOURCE_DIR}/plugins/sonar_grid/src)
endif()
