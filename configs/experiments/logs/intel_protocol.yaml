# The Intel Research Lab log as the published held-out protocol maps it (Berlenko & Krinkin 2026):
# 10 cm cells, one laser logical sensor (the protocol's designs cut it into chunks), and three
# accumulating maps with map-level fusion: each logical sensor's scans build a map of their own
# and the maps are fused (maps: per_sensor). LogOdds adds 2.0 for a hit and -0.5 for a miss,
# clamped at +-10; Dempster and Yager take the masses whose pignistic probability equals those
# log-odds, without forgetting.
#   gridfuse run configs/experiments/logs/intel_protocol.yaml --out out/intel-protocol-map
session: {name: intel-protocol, seed: 1}
local_grid: {size_x_cm: 1600, size_y_cm: 1600, origin_x_cm: -800, cell_cm: 10}
global_grid: {size: auto, cell_cm: 10, update: overwrite_nonzero}
drivers:
  - name: log
    plugin: carmen_log
    params: {file: carmen_gmapping_corrected/intel-corrected.log, pose: laser,
             laser_types: [FLASER], max_range_cm: 8000}
logical_sensors:
  - name: LASER
    plugin: laser_endpoints
    input: log/laser
    params: {mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}
fusion:
  - name: LogOdds
    plugin: log_odds
    update: accumulate
    params: {p_hit: 0.8807970779778823, p_miss: 0.3775406687981454,
             clamp_min: 0.00004539786870243442, clamp_max: 0.9999546021312976, maps: per_sensor}
  - name: Dempster
    plugin: evidential
    update: accumulate
    params: {rule: dempster, parameterisation: matched, l_hit: 2.0, l_free: -0.5, forgetting: 0,
             maps: per_sensor}
  - name: Yager
    plugin: evidential
    update: accumulate
    params: {rule: yager, parameterisation: matched, l_hit: 2.0, l_free: -0.5, forgetting: 0,
             maps: per_sensor}
outputs: {formats: [csv, pgm, png]}
