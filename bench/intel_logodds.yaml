# GridFuse's fastest single-sensor log-odds session on the Intel log, the one bench/intel_vs_mrpt
# sets beside MRPT: one laser logical sensor (every beam, rays, endpoints only), one accumulating
# LogOdds map with MRPT's default update certainty (0.65 for a hit and for a miss), 5 cm cells,
# a 20 m x 20 m local grid around the robot and beams cut at 10 m (MRPT: maxDistanceInsertion).
# The local grid keeps the map's heading, as MRPT draws its beams straight into the map: the laser
# turns its beams by the robot's heading and every local cell is pasted onto one global cell.
session: {name: intel-logodds, seed: 1}
local_grid: {size_x_cm: 2000, size_y_cm: 2000, origin_x_cm: -1000, cell_cm: 5, heading: map}
global_grid: {size: auto, cell_cm: 5}
drivers:
  - name: log
    plugin: carmen_log
    params: {file: carmen_gmapping_corrected/intel-corrected.log, pose: laser,
             laser_types: [FLASER], max_range_cm: 8000}
logical_sensors:
  - name: LASER
    plugin: laser_endpoints
    input: log/laser
    params: {mount_from_reading: true, free_space: ray, stamp_radii_cm: [0], max_range_cm: 1000}
fusion:
  - {name: LogOdds, plugin: log_odds, update: accumulate, params: {p_hit: 0.65, p_miss: 0.35}}
outputs: {formats: [csv]}
