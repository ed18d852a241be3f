# Real data, no ground truth: the UT Austin ACES log scored against scans it did not map.
# Every 5th scan is withheld; the others are dealt at random (seeded per repetition) to four
# logical sensors, all in the corrected poses, and the experiments make 0, 1 or 2 of them faulty:
# range noise with beam dropout, then a mount 3 degrees off plus a sensor that sees 200 phantom
# obstacles. Readings at or beyond 8 m are dropped, as in the published protocol.
#   gridfuse evaluate configs/experiments/intel_heldout.yaml --out out/aces-heldout --jobs 2
design:
  name: aces-heldout
  base_session: logs/aces.yaml
  algorithms: [OR, MOST, AFL, AdpWA1, LogOdds, Dempster, Yager]
  measures: [cell_accuracy, brier, log_loss, auc, boundary_sharpness, OE, EO]
  repetitions: 16          # what the repetitions check asks for (EO: up to 11)
  heldout: {every: 5, min_observations: 3, max_range_cm: 800}
  split: {sensor: LASER, parts: 4, by: random}
  seed: 1
experiments:
  - name: clean
  - name: one_faulty
    sensors: {LASER_2: {noise_cm: 15, dropout_beams: 0.3}}
  - name: two_faulty
    sensors: {LASER_2: {mount: [0, 0, 3]}, LASER_4: {phantom: {count: 200, radius_cm: 20}}}
