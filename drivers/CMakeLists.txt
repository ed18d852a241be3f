add_subdirectory(sim_lab)
add_subdirectory(carmen_log)
add_subdirectory(rosbag1)
add_subdirectory(ros1)
