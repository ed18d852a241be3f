# Beyond the thesis: the thesis's best algorithms against the field-standard Bayesian baseline,
# AdpWA with GridFuse's agreement measure and Dempster-Shafer evidence grids (fixed and learnt
# reliability discounting), on the conditions of the AdpWA set.
#   gridfuse evaluate configs/experiments/beyond.yaml --out out/beyond
design:
  name: beyond
  base_session: ../thesis_lab.yaml
  algorithms: [AdpWA1, AFL, LogOdds, AdpWA-agreement, Evidential, Evidential-learnt]
  measures: [OO, EE, OE, EO]
  repetitions: 6
  alpha: 0.05
  beta: 0.2
  delta: 0.15
  seed: 1
experiments:
  - name: "1"
    sensors: {US1: empty, LASER1: full, CAM2: {shift: [40, -60]}, CAM3: {shift: [-60, 40]}}
  - name: "2"
    sensors: {US2: empty, LASER2: full, CAM1: {shift: [100, -100]}}
  - name: "3"
    sensors: {US1: empty, LASER2: empty, CAM1: empty, CAM3: {shift: [100, -120]}}
  - name: "4"
    sensors: {US1: empty, LASER2: empty}
    environment: {lights_off_from_cycle: 0}
