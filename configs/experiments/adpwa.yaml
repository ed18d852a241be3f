# algorithms.md §9.1, second table: the AdpWA set (AdpWA1-4 and AFL), 4 experiments x 6 repetitions.
#   gridfuse evaluate configs/experiments/adpwa.yaml --out out/adpwa
design:
  name: adpwa
  base_session: ../thesis_lab.yaml
  algorithms: [AdpWA1, AdpWA2, AdpWA3, AdpWA4, AFL]
  measures: [OO, EE, OE, EO]
  repetitions: 6
  alpha: 0.05             # sign test and repetitions check
  comparison_alpha: 0.05  # multiple comparisons as the thesis ran them: k = 5, n = 6 → 15
  sign_test_pair: [AdpWA1, AFL]  # the thesis's comparison (its Table 31)
  beta: 0.2
  delta: 0.2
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
