# The example plugin on the simulated lab, next to AdpWA1:
#   <prefix>/bin/gridfuse run examples/plugin_template/session.yaml --plugin-path build-ext --out out/median
session: {name: adpwa-median, seed: 1, end: {distance_cm: 400}}
local_grid: {size_x_cm: 140, size_y_cm: 240, cell_cm: 5}
global_grid: {size_x_cm: 800, size_y_cm: 240}
evaluation: {world: ../../configs/worlds/thesis_lab.yaml}
drivers:
  - {name: lab, plugin: sim_lab, params: {world: ../../configs/worlds/thesis_lab.yaml}}
logical_sensors:
  - {name: US1, plugin: sonar_grid, input: lab/sonar, params: {combine: or}}
  - {name: LASER1, plugin: laser_endpoints, input: lab/laser, params: {stride: 1}}
  - {name: CAM1, plugin: camera_blobs, input: lab/camera, params: {threshold: 120, area_windows: [[15000, 47000]]}}
fusion:
  - {name: AdpWA1, plugin: adpwa, params: {initial_weights: {US1: 0.3, LASER1: 1.0, CAM1: 0.1}}}
  - {name: AdpWA-median, plugin: adpwa_median, params: {window: 5, initial_weights: {US1: 0.3, LASER1: 1.0, CAM1: 0.1}}}
