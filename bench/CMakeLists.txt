# Benchmarks (Google Benchmark). Targets are checked as ratios against baselines measured in the
# same run; see docs/performance.md.
add_executable(gridfuse_fusion_bench fusion_bench.cpp)
target_link_libraries(gridfuse_fusion_bench PRIVATE benchmark::benchmark gridfuse_vote_obj gridfuse_afl_obj
                      gridfuse_adpwa_obj gridfuse_log_odds_obj gridfuse_evidential_obj)
target_include_directories(gridfuse_fusion_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
  ${PROJECT_SOURCE_DIR}/plugins/vote/src ${PROJECT_SOURCE_DIR}/plugins/afl/src
  ${PROJECT_SOURCE_DIR}/plugins/adpwa/src ${PROJECT_SOURCE_DIR}/plugins/log_odds/src
  ${PROJECT_SOURCE_DIR}/plugins/evidential/src)

find_package(mrpt-maps QUIET)
find_package(mrpt-obs QUIET)
if(mrpt-maps_FOUND AND mrpt-obs_FOUND)
  add_executable(gridfuse_mappers_bench mappers_bench.cpp)
  target_link_libraries(gridfuse_mappers_bench PRIVATE benchmark::benchmark mrpt::maps mrpt::obs
                        gridfuse_laser_endpoints_obj gridfuse_sonar_grid_obj gridfuse_camera_blobs_obj
                        gridfuse_sim_lab_obj)
  target_include_directories(gridfuse_mappers_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
    ${PROJECT_SOURCE_DIR}/plugins/laser_endpoints/src ${PROJECT_SOURCE_DIR}/plugins/sonar_grid/src
    ${PROJECT_SOURCE_DIR}/plugins/camera_blobs/src ${PROJECT_SOURCE_DIR}/drivers/sim_lab/src)
  target_compile_definitions(gridfuse_mappers_bench PRIVATE GRIDFUSE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
  # The Intel map by GridFuse's fastest single-sensor log-odds session and by MRPT, same run.
  add_executable(gridfuse_intel_vs_mrpt intel_vs_mrpt.cpp)
  target_link_libraries(gridfuse_intel_vs_mrpt PRIVATE gridfuse::core mrpt::maps mrpt::obs)
else()
  message(STATUS "MRPT not found: gridfuse_mappers_bench is not built")
endif()

# Building a rotated paste's plan against the baseline stepping, same run.
add_executable(gridfuse_paste_bench paste_bench.cpp)
target_link_libraries(gridfuse_paste_bench PRIVATE benchmark::benchmark gridfuse::core)

# The task pool's batches with its threads spinning before they sleep against sleeping at once.
add_executable(gridfuse_pool_bench pool_bench.cpp)
target_link_libraries(gridfuse_pool_bench PRIVATE benchmark::benchmark gridfuse::core)

# What handing data between two cores costs now (a local grid's bytes, a cache line's round trip).
add_executable(gridfuse_cores_bench cores_bench.cpp)
target_link_libraries(gridfuse_cores_bench PRIVATE benchmark::benchmark Threads::Threads)
