# algorithms.md §9.1, first table: the extended framework (OR, AND, MOST, AFL), 7 experiments x 7 repetitions.
#   gridfuse evaluate configs/experiments/extended_framework.yaml --out out/extended-framework
design:
  name: extended-framework
  base_session: ../thesis_lab.yaml
  algorithms: [OR, AND, MOST, AFL]
  measures: [OO, EE, OE, EO]
  repetitions: 7
  alpha: 0.05             # sign test and repetitions check
  comparison_alpha: 0.02  # multiple comparisons as the thesis ran them: k = 4, n = 7 → 14
  beta: 0.2
  delta: 0.2              # the thesis's 20 % of the largest mean
  seed: 1
experiments:
  - name: "1"
    sensors: {US1: empty, LASER1: full, CAM2: {shift: [40, 40]}, CAM3: {shift: [-40, -40]}}
  - name: "2"
    sensors: {US1: full, LASER1: empty, CAM2: {shift: [-40, -40]}, CAM3: empty}
  - name: "3"
    sensors: {US2: empty, LASER2: full}
    environment: {lights_off_from_cycle: 15}
  - name: "4"
    sensors: {US2: full, LASER2: empty, CAM3: full}
  - name: "5"
    sensors: {US2: full, LASER2: empty, CAM1: {shift: [20, -40]}, CAM2: full, CAM3: {shift: [-40, 60]}}
  - name: "6"
    sensors: {US2: empty, LASER2: full, CAM2: {shift: [60, 60]}, CAM3: full}
  - name: "7"
    environment: {lights_off_from_cycle: 15}
