add_subdirectory(sim_lab)
