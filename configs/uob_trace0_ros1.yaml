# The UoB Pioneer 3-DX trace (configs/uob_trace0.yaml) from a live ROS 1 master instead of the bag:
# the ros1 driver subscribes to the robot's scan, odometry and tf, the ros1_map sink publishes the maps
# as latched nav_msgs/OccupancyGrid topics (/map: OR; /gridfuse/<fusion>/map: each). To try it:
#   rosmaster --core -p 11311 &                       # or roscore
#   gridfuse run configs/uob_trace0_ros1.yaml &
#   rosbag play --wait-for-subscribers uob_pioneer3dx_lgfloor/trace0.bag
# With the same settings as the bag replay, the maps are the bag replay's, cell for cell.
session: {name: uob-trace0-ros1, seed: 1}
local_grid: {size_x_cm: 1200, size_y_cm: 1200, cell_cm: 5, origin_x_cm: -600}
global_grid: {size: auto, cell_cm: 5, update: overwrite_nonzero}
drivers:
  - name: robot
    plugin: ros1
    params: {scan_topic: /base_scan, odom_topic: /odom, tf_topic: /tf, odom_frame: odom,
             base_frame: base_link, laser_frame: laser, pose: map, idle_s: 3}
logical_sensors:
  - {name: LASER1, plugin: laser_endpoints, input: robot/laser, params: {stride: 1, mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}}
  - {name: LASER2, plugin: laser_endpoints, input: robot/laser, params: {stride: 3, mount_from_reading: true, free_space: ray, stamp_radii_cm: [0]}}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
  - {name: LogOdds, plugin: log_odds, params: {p_hit: 0.7, p_miss: 0.4}}
sinks:
  - {name: map, plugin: ros1_map, params: {map_fusion: OR, max_rate_hz: 1}}
