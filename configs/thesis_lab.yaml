# The thesis lab session (Kapach 2007): the simulated Pioneer 2-AT drives 400 cm straight
# through the lab of algorithms.md §7/10; seven logical sensors feed ten fusion algorithms side by side.
#   gridfuse run configs/thesis_lab.yaml --out out/thesis-lab
session: {name: thesis-lab, seed: 1, end: {distance_cm: 400}}
local_grid: {size_x_cm: 140, size_y_cm: 240, cell_cm: 5}           # algorithms.md §2.1: 28 x 48
global_grid: {size_x_cm: 800, size_y_cm: 240, update: overwrite_nonzero}  # algorithms.md §2.2: 160 x 48
evaluation: {world: worlds/thesis_lab.yaml}                       # algorithms.md §7 truth map, algorithms.md §8 measures

drivers:
  - name: lab
    plugin: sim_lab
    params:
      world: worlds/thesis_lab.yaml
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
  - {name: OR, plugin: vote, params: {min_votes: 1}}
  - {name: AND, plugin: vote, params: {min_votes: all}}
  - {name: MOST, plugin: vote, params: {min_votes: majority}}
  - name: AFL
    plugin: afl
    params:
      smoothing: exponential  # the appendix code (docs/results.md: the prose's two-point mean fits no better)
      initial: &afl_initial   # algorithms.md §5.3
        US1: {tt: 0.85, ff: 0.90}
        US2: {tt: 0.78, ff: 0.91}
        CAM1: {tt: 0.80, ff: 0.70}
        CAM2: {tt: 0.60, ff: 0.90}
        CAM3: {tt: 0.88, ff: 0.91}
        LASER1: {tt: 0.92, ff: 0.95}
        LASER2: {tt: 0.93, ff: 0.95}
  # AdpWA as the appendix code ran it, the two choices that reproduce the thesis's raw data best
  # (docs/results.md): exponential smoothing, and the first cycle divided by the initial weights.
  - name: AdpWA1
    plugin: adpwa
    params:
      performance_measure: type1
      enhancement: false
      smoothing: exponential
      first_cycle: weight_sum_divisor
      initial_weights: &adpwa_initial   # algorithms.md §5.3
        {US1: 0.3, US2: 0.3, CAM1: 0.1, CAM2: 0.1, CAM3: 0.1, LASER1: 1.0, LASER2: 1.0}
  - {name: AdpWA2, plugin: adpwa, params: {performance_measure: type2, enhancement: false, smoothing: exponential, first_cycle: weight_sum_divisor, initial_weights: *adpwa_initial}}
  - {name: AdpWA3, plugin: adpwa, params: {performance_measure: type1, enhancement: true, smoothing: exponential, first_cycle: weight_sum_divisor, initial_weights: *adpwa_initial}}
  - {name: AdpWA4, plugin: adpwa, params: {performance_measure: type2, enhancement: true, smoothing: exponential, first_cycle: weight_sum_divisor, initial_weights: *adpwa_initial}}
  # Beyond the thesis: the field-standard Bayesian baseline, AdpWA with the agreement measure, and
  # Dempster-Shafer evidence grids with fixed and with learnt (Type I UM) reliability discounting.
  # These read the sensors' free / unknown evidence; the thesis's algorithms above read counts only.
  - {name: LogOdds, plugin: log_odds, params: {p_hit: 0.7, p_miss: 0.4}}
  - {name: AdpWA-agreement, plugin: adpwa, params: {performance_measure: agreement, initial_weights: *adpwa_initial}}
  - {name: Evidential, plugin: evidential, params: {rule: dempster, parameterisation: matched}}
  - {name: Evidential-learnt, plugin: evidential, params: {rule: dempster, parameterisation: matched, discounting: type1_um, sensors: {US1: {reliability: 0.3}, US2: {reliability: 0.3}, CAM1: {reliability: 0.1}, CAM2: {reliability: 0.1}, CAM3: {reliability: 0.1}}}}

outputs: {formats: [csv, pgm, png]}
