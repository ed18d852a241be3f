# The thesis lab session with a fusion rule written in Python (trust_median.py) beside AdpWA1 and
# the log-odds map: the base session of trust_median_design.yaml.
#   gridfuse run examples/python/lab_with_rule.yaml --out out/lab-with-rule
session: {name: lab-with-rule, seed: 1, end: {distance_cm: 400}}
local_grid: {size_x_cm: 140, size_y_cm: 240, cell_cm: 5}
global_grid: {size_x_cm: 800, size_y_cm: 240, update: overwrite_nonzero}
evaluation: {world: ../../configs/worlds/thesis_lab.yaml}

drivers:
  - name: lab
    plugin: sim_lab
    params:
      world: ../../configs/worlds/thesis_lab.yaml
      speed_cm_s: 10
      sonar_s: 0.35          # sonar read → fuse
      laser_s: 0.35          # laser read → fuse
      camera_pan_s: 0.6      # 4 pans → fuse: about 38 fusion cycles over 400 cm (algorithms.md §3)
      camera_pans_deg: [-50.1, -16.7, 16.7, 50.1]

logical_sensors:
  - {name: US1, plugin: sonar_grid, input: lab/sonar, params: {combine: or}}
  - {name: US2, plugin: sonar_grid, input: lab/sonar, params: {combine: probabilistic}}
  - {name: LASER1, plugin: laser_endpoints, input: lab/laser, params: {stride: 1}}
  - {name: LASER2, plugin: laser_endpoints, input: lab/laser, params: {stride: 3}}
  - name: CAM1   # tuned for the red cylinders
    plugin: camera_blobs
    input: lab/camera
    params: {threshold: 120, erode_iterations: 0, dilate_iterations: 0, area_windows: [[15000, 47000]]}
  - name: CAM2   # small decoys (plus obstacles)
    plugin: camera_blobs
    input: lab/camera
    params: {threshold: 120, erode_iterations: 3, dilate_iterations: 5, area_windows: [[20000, 33000], [600, 1200]]}
  - name: CAM3   # large decoys (plus obstacles)
    plugin: camera_blobs
    input: lab/camera
    params: {threshold: 150, erode_iterations: 3, dilate_iterations: 4, area_windows: [[20000, 33000], [8000, 20000]]}


fusion:
  - name: AdpWA1
    plugin: adpwa
    params:
      performance_measure: type1
      smoothing: exponential
      first_cycle: weight_sum_divisor
      initial_weights: {US1: 0.3, US2: 0.3, CAM1: 0.1, CAM2: 0.1, CAM3: 0.1, LASER1: 1.0, LASER2: 1.0}
  - {name: LogOdds, plugin: log_odds, params: {p_hit: 0.7, p_miss: 0.4}}
  - name: TrustMedian
    plugin: python
    params:
      module: trust_median          # trust_median.py, beside this file
      function: fuse
      args:
        initial_trust: {US1: 0.3, US2: 0.3, CAM1: 0.1, CAM2: 0.1, CAM3: 0.1, LASER1: 1.0, LASER2: 1.0}
        smoothing: 0.5              # weight of the newest united measure in the trust

outputs: {formats: [csv, pgm, png]}
