# The UT Austin ACES log (SLAM-corrected poses) as the base session of the held-out designs:
# one laser logical sensor (the designs split it into parts), 10 cm cells, the thesis's fusion
# algorithms beside the Bayesian and evidential ones. The designs withhold scans from it to form
# their reference map; run alone it maps every scan:
#   gridfuse run configs/experiments/logs/aces.yaml --out out/aces-10cm
session: {name: aces-10cm, seed: 1}
local_grid: {size_x_cm: 1600, size_y_cm: 1600, origin_x_cm: -800, cell_cm: 10}
global_grid: {size: auto, cell_cm: 10, update: overwrite_nonzero}
drivers:
  - name: log
    plugin: carmen_log
    params: {file: carmen_gmapping_corrected/aces-corrected.log, pose: laser,
             laser_types: [FLASER], max_range_cm: 5000}
logical_sensors:
  - name: LASER
    plugin: laser_endpoints
    input: log/laser
    params: {mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
  - {name: MOST, plugin: vote, params: {min_votes: majority}}
  - name: AFL
    plugin: afl
    params: {initial: {LASER: {tt: 0.9, ff: 0.9}}, smoothing: exponential}
  - name: AdpWA1
    plugin: adpwa
    params: {performance_measure: type1, smoothing: exponential,
             first_cycle: weight_sum_divisor, initial_weights: {LASER: 1.0}}
  # log-odds 2.0 for a hit and -0.5 for a miss, clamped at +-10
  - name: LogOdds
    plugin: log_odds
    update: accumulate
    params: {p_hit: 0.8807970779778823, p_miss: 0.3775406687981454,
             clamp_min: 0.00004539786870243442, clamp_max: 0.9999546021312976}
  - name: Dempster
    plugin: evidential
    update: accumulate
    params: {rule: dempster, parameterisation: matched, l_hit: 2.0, l_free: -0.5, forgetting: 0}
  - name: Yager
    plugin: evidential
    update: accumulate
    params: {rule: yager, parameterisation: matched, l_hit: 2.0, l_free: -0.5, forgetting: 0}
outputs: {formats: [csv, pgm, png]}
