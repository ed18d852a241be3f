add_subdirectory(plugins)

# Integration tests: the real registry (Boost.DLL) and session runtime on contract plugins.
add_executable(gridfuse_integration_tests registry_test.cpp session_test.cpp)
target_link_libraries(gridfuse_integration_tests PRIVATE gridfuse::core gridfuse::report GTest::gtest_main
                                                         ${CMAKE_DL_LIBS})
add_dependencies(gridfuse_integration_tests ${GRIDFUSE_TEST_PLUGIN_TARGETS})
target_compile_definitions(gridfuse_integration_tests PRIVATE
  GRIDFUSE_TEST_PLUGIN_DIR="${GRIDFUSE_TEST_PLUGIN_DIR}"
  GRIDFUSE_LIFETIME_PLUGIN="$<TARGET_FILE:test_lifetime_probe>"
  GRIDFUSE_NO_EXPORTS_PLUGIN="$<TARGET_FILE:test_no_exports>"
  GRIDFUSE_BAD_VERSION_PLUGIN="$<TARGET_FILE:test_bad_version>")
gtest_discover_tests(gridfuse_integration_tests)

# End-to-end tests through the real CLI and the shipped plugins and configs.
add_executable(gridfuse_cli_tests cli_test.cpp evaluate_test.cpp heldout_test.cpp replay_test.cpp docs_test.cpp
                                  bad_input_test.cpp)
target_link_libraries(gridfuse_cli_tests PRIVATE gridfuse::core GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(gridfuse_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
add_dependencies(gridfuse_cli_tests gridfuse gridfuse_foxglove gridfuse_vote gridfuse_afl gridfuse_adpwa gridfuse_log_odds
                 gridfuse_sonar_grid gridfuse_laser_endpoints gridfuse_camera_blobs gridfuse_sim_lab gridfuse_carmen_log)
if(TARGET gridfuse_rosbag1)
  add_dependencies(gridfuse_cli_tests gridfuse_rosbag1)
endif()
target_compile_definitions(gridfuse_cli_tests PRIVATE GRIDFUSE_CLI="$<TARGET_FILE:gridfuse>"
                                                      GRIDFUSE_BUILD_PLUGIN_DIR="${GRIDFUSE_PLUGIN_BUILD_DIR}"
                                                      GRIDFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(gridfuse_cli_tests)

# Every example session and design in configs/ must validate, so examples cannot go stale.
# Sessions on real data read their logs from the data path: GRIDFUSE_TEST_DATA_DIR (top level).
set(GRIDFUSE_TEST_DATA ${GRIDFUSE_TEST_DATA_DIR})
file(GLOB _sessions ${PROJECT_SOURCE_DIR}/configs/*.yaml ${PROJECT_SOURCE_DIR}/configs/experiments/logs/*.yaml)
foreach(s ${_sessions})
  # configs/aces.yaml → aces, configs/experiments/logs/aces.yaml → experiments.logs.aces
  file(RELATIVE_PATH _n ${PROJECT_SOURCE_DIR}/configs ${s})
  string(REGEX REPLACE "\\.yaml$" "" _n "${_n}")
  string(REPLACE "/" "." _n "${_n}")
  file(READ ${s} _text)
  if(_text MATCHES "plugin: ros1" AND NOT TARGET gridfuse_ros1)
    message(STATUS "no ROS 1 (libroscpp-dev): not validating ${s}")
    continue()
  endif()
  if(_text MATCHES "plugin: (carmen_log|rosbag1)")
    if(NOT GRIDFUSE_TEST_DATA)
      message(STATUS "no datasets (scripts/get-datasets.sh): not validating ${s}")
      continue()
    endif()
    add_test(NAME config_validates.${_n} COMMAND gridfuse validate ${s})
    set_tests_properties(config_validates.${_n} PROPERTIES ENVIRONMENT GRIDFUSE_DATA_PATH=${GRIDFUSE_TEST_DATA})
  else()
    add_test(NAME config_validates.${_n} COMMAND gridfuse validate ${s})
  endif()
endforeach()

file(GLOB _designs ${PROJECT_SOURCE_DIR}/configs/experiments/*.yaml)
foreach(d ${_designs})
  get_filename_component(_n ${d} NAME_WE)
  file(READ ${d} _text)
  if(_text MATCHES "heldout:")  # designs on logs: their base sessions read the datasets
    if(NOT GRIDFUSE_TEST_DATA)
      message(STATUS "no datasets (scripts/get-datasets.sh): not validating configs/experiments/${_n}.yaml")
      continue()
    endif()
    add_test(NAME design_validates.${_n} COMMAND gridfuse evaluate ${d} --check)
    set_tests_properties(design_validates.${_n} PROPERTIES ENVIRONMENT GRIDFUSE_DATA_PATH=${GRIDFUSE_TEST_DATA})
  else()
    add_test(NAME design_validates.${_n} COMMAND gridfuse evaluate ${d} --check)
  endif()
endforeach()

# docs/results.md: the tables of the shipped thesis designs and of the thesis's own raw data must
# equal a regeneration from the runs (scripts/results.py --check).
find_program(GRIDFUSE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRIDFUSE_PYTHON3)
  find_program(GRIDFUSE_PYTHON3 NAMES python3)
endif()
if(GRIDFUSE_PYTHON3)
  add_test(NAME results_tables_match
           COMMAND ${GRIDFUSE_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/results.py --check
                   --build ${CMAKE_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/results-check --jobs 1
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(results_tables_match PROPERTIES TIMEOUT 600)
endif()

# Distributed evaluation through a real one-node Slurm cluster (skipped without Slurm or root).
add_test(NAME slurm_executor
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:gridfuse>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/slurm-test)
set_tests_properties(slurm_executor PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# A quick seeded fuzz run of every input the CLI reads (scripts/fuzz-sanitized.sh runs a longer
# one under the sanitizers).
if(GRIDFUSE_PYTHON3)
  add_test(NAME fuzz_quick
           COMMAND ${GRIDFUSE_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/fuzz.py --gridfuse $<TARGET_FILE:gridfuse>
                   --seed 1 --cases 180 --time 150 --keep ${CMAKE_BINARY_DIR}/fuzz-failures)
  set_tests_properties(fuzz_quick PROPERTIES TIMEOUT 400)
endif()

# The evaluation report as headless Chromium shows it: plots and pictures in the DOM and on screen.
find_program(GRIDFUSE_CHROMIUM NAMES chromium chromium-browser)
if(GRIDFUSE_PYTHON3 AND GRIDFUSE_CHROMIUM)
  add_test(NAME report_in_browser
           COMMAND ${GRIDFUSE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py
                   --gridfuse $<TARGET_FILE:gridfuse> --chromium ${GRIDFUSE_CHROMIUM}
                   --design ${PROJECT_SOURCE_DIR}/configs/experiments/adpwa.yaml
                   --work ${CMAKE_BINARY_DIR}/report-browser)
  set_tests_properties(report_in_browser PROPERTIES TIMEOUT 300)
else()
  message(STATUS "GridFuse: chromium not found; the report_in_browser test is not built "
                 "(scripts/install-deps.sh installs it)")
endif()

# The live view through Foxglove's own client, decoder and recorder (npm packages pinned by
# tests/live/package-lock.json, installed into the build folder when the test runs).
find_program(GRIDFUSE_NODE NAMES node nodejs)
find_program(GRIDFUSE_NPM NAMES npm)
if(GRIDFUSE_NODE AND GRIDFUSE_NPM)
  add_test(NAME live_foxglove
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/run.sh ${CMAKE_BINARY_DIR}/live-test
                   $<TARGET_FILE:gridfuse> ${PROJECT_SOURCE_DIR}/configs/thesis_lab.yaml
                   ${PROJECT_SOURCE_DIR}/configs/live/foxglove_layout.json)
  set_tests_properties(live_foxglove PROPERTIES TIMEOUT 400)
else()
  message(STATUS "GridFuse: node/npm not found; the live_foxglove test is not built "
                 "(scripts/install-deps.sh installs them)")
endif()

# The ros1 driver and ros1_map sink on a real ROS 1 master fed by rosbag play (skipped without
# ROS 1 or the UoB bag).
add_test(NAME ros1_live
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros1_test.sh $<TARGET_FILE:gridfuse>
                 ${PROJECT_SOURCE_DIR} "${GRIDFUSE_TEST_DATA_DIR}" ${CMAKE_BINARY_DIR}/ros1-test)
set_tests_properties(ros1_live PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77)
