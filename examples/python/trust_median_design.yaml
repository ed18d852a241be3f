# Ranks the Python rule of trust_median.py against AdpWA1 and the log-odds map under the thesis
# lab's faults (rank_rule.py runs it; so does `gridfuse evaluate`).
#   gridfuse evaluate examples/python/trust_median_design.yaml --out out/trust-median
design:
  name: trust-median
  base_session: lab_with_rule.yaml
  algorithms: [TrustMedian, AdpWA1, LogOdds]
  measures: [OO, EE, OE, EO]
  repetitions: 6
  alpha: 0.05
  comparison_alpha: 0.05
  sign_test_pair: [TrustMedian, AdpWA1]
  beta: 0.2
  delta: 0.2
  seed: 1
experiments:
  - name: fault-free
    sensors: {}
  - name: empty-and-full
    sensors: {US1: empty, LASER1: full, CAM2: {shift: [40, -60]}}
  - name: dark
    sensors: {US1: empty, LASER2: empty}
    environment: {lights_off_from_cycle: 0}
