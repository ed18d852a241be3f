# Real data: University of Birmingham Pioneer 3-DX, CS lower-ground floor (ROS 1 bag, read with
# Debian's librosbag-storage). Raw wheel odometry from tf odom→base_link: it drifts (see
# docs/real-data.md), so the map shows the corridors but is not globally consistent.
#   gridfuse run configs/uob_lgfloor.yaml --out out/uob-lgfloor
session: {name: uob-lgfloor, seed: 1}
local_grid: {size_x_cm: 1200, size_y_cm: 1200, cell_cm: 5, origin_x_cm: -600}   # centred: the laser sees sideways
global_grid: {size: auto, cell_cm: 5, update: overwrite_nonzero}
drivers:
  - name: bag
    plugin: rosbag1
    params: {file: uob_pioneer3dx_lgfloor/lgfloor2.bag, scan_topic: /base_scan,
             odom_topic: '', tf_topic: /tf, odom_frame: odom, base_frame: base_link, laser_frame: laser, pose: odom}
logical_sensors:
  - {name: LASER1, plugin: laser_endpoints, input: bag/laser, params: {stride: 1, mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}}
  - {name: LASER2, plugin: laser_endpoints, input: bag/laser, params: {stride: 3, mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
  - {name: LogOdds, plugin: log_odds, params: {p_hit: 0.7, p_miss: 0.4}}
