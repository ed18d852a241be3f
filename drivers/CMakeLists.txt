add_subdirectory(sim_lab)
add_subdirectory(carmen_log)
