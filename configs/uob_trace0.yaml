# Real data: University of Birmingham Pioneer 3-DX, CS lower-ground floor (ROS 1 bag, read with
# Debian's librosbag-storage). Poses from the localizer that ran during recording (map→odom composed with the wheel odometry),
# so the map is consistent; its reference map.pgm is missing (see docs/real-data.md).
#   gridfuse run configs/uob_lgfloor.yaml --out out/uob-trace0
session: {name: uob-trace0, seed: 1}
local_grid: {size_x_cm: 1200, size_y_cm: 1200, cell_cm: 5, origin_x_cm: -600}   # centred: the laser sees sideways
global_grid: {size: auto, cell_cm: 5, update: overwrite_nonzero}
drivers:
  - name: bag
    plugin: rosbag1
    params: {file: uob_pioneer3dx_lgfloor/trace0.bag, scan_topic: /base_scan,
             odom_topic: /odom, tf_topic: /tf, odom_frame: odom, base_frame: base_link, laser_frame: laser, pose: map}
logical_sensors:
  - {name: LASER1, plugin: laser_endpoints, input: bag/laser, params: {stride: 1, mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}}
  - {name: LASER2, plugin: laser_endpoints, input: bag/laser, params: {stride: 3, mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
  - {name: LogOdds, plugin: log_odds, params: {p_hit: 0.7, p_miss: 0.4}}
