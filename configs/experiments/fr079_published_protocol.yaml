# The held-out protocol of Berlenko & Krinkin (2026, arXiv 2602.18872) on the Freiburg building 079 log:
# the first 80 % of the scans in time order map, the last 20 % form the reference (a cell is
# occupied when hits / (hits + pass-throughs) > 0.5; only cells seen at least 3 times are
# scored), 10 cm cells, readings at or beyond 8 m dropped, no-return readings clearing up to 8 m.
# Experiments K1, K2, K4 cut the training scans into that many contiguous chunks, one logical
# sensor each, all in the same corrected poses; LogOdds (2.0 / -0.5, clamped at +-10), Dempster
# and Yager (masses matched to the same log-odds through the pignistic probability) fuse them as
# the protocol does: each chunk is mapped on its own, then the K maps are fused (`maps:
# per_sensor`; the base session's instances with `maps: joint` put every scan into one map, which
# makes K irrelevant).
#   gridfuse evaluate configs/experiments/fr079_published_protocol.yaml --out out/fr079-protocol --jobs 2
design:
  name: fr079-published-protocol
  base_session: logs/fr079_protocol.yaml
  algorithms: [LogOdds, Dempster, Yager]
  measures: [cell_accuracy, boundary_sharpness, brier, log_loss, auc]
  repetitions: 2            # nothing is random here: the two repetitions are equal
  heldout: {split: 0.8, min_observations: 3, max_range_cm: 800}
  split: {sensor: LASER, parts: 1, by: chunks}
  equivalence_margins: {cell_accuracy: 0.02, boundary_sharpness: 0.03, brier: 0.01}
  sign_test_pair: [LogOdds, Dempster]   # the comparison the paper reports
  seed: 1
experiments:
  - name: K1
  - name: K2
    split: {parts: 2}
  - name: K4
    split: {parts: 4}
