# Real data: the University of Freiburg building 079 CARMEN log with SLAM-corrected poses, replayed
# through two laser logical sensors into building-sized evidence maps (occupied / free / unknown):
# OR, a persistent log-odds map, a persistent Dempster-Shafer map with its conflict layer, and
# AdpWA1.
#   gridfuse run configs/fr079.yaml --out out/fr079
session: {name: fr079, seed: 1}                    # runs to the end of the log
local_grid: {size_x_cm: 2000, size_y_cm: 2000, cell_cm: 5}
global_grid: {size: auto, cell_cm: 5, update: overwrite_nonzero}   # grows to the building
drivers:
  - name: log
    plugin: carmen_log
    params: {file: carmen_gmapping_corrected/freiburg-079-corrected.log, pose: laser,
             laser_types: [FLASER], max_range_cm: 8000}
logical_sensors:
  - name: LASER1
    plugin: laser_endpoints
    input: log/laser
    params: {stride: 1, mount_from_reading: true, free_space: ray}
  - name: LASER2
    plugin: laser_endpoints
    input: log/laser
    params: {stride: 3, mount_from_reading: true, free_space: ray}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
  - {name: LogOdds, plugin: log_odds, update: accumulate, params: {p_hit: 0.7, p_miss: 0.4}}
  - {name: Evidential, plugin: evidential, update: accumulate, params: {rule: dempster, parameterisation: matched}}
  - {name: AdpWA1, plugin: adpwa, params: {performance_measure: type1, smoothing: exponential, first_cycle: weight_sum_divisor, initial_weights: {LASER1: 1.0, LASER2: 1.0}}}
outputs: {formats: [csv, pgm, png]}
