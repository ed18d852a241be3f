# One folder per plugin: src/, test/, README.md.
add_subdirectory(vote)
add_subdirectory(afl)
add_subdirectory(adpwa)
add_subdirectory(log_odds)
add_subdirectory(evidential)
add_subdirectory(sonar_grid)
add_subdirectory(laser_endpoints)
add_subdirectory(camera_blobs)
