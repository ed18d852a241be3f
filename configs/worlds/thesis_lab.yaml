# The thesis lab (algorithms.md §7 and 10): a 574 x 240 cm black path with five red cylinders and flat
# light-brown decoys. Y positions are given from the right edge of the path, as in algorithms.md §7.
floor: {length_cm: 574, width_cm: 240, colour: [35, 35, 35], texture_sigma: 6}
cylinders:   # red corrugated cardboard, Ø 25 cm, 50 cm high
  - {x_cm: 105, y_from_right_cm: 200, diameter_cm: 25, height_cm: 50, colour: [230, 70, 50]}
  - {x_cm: 225, y_from_right_cm: 195, diameter_cm: 25, height_cm: 50, colour: [230, 70, 50]}
  - {x_cm: 100, y_from_right_cm: 55, diameter_cm: 25, height_cm: 50, colour: [230, 70, 50]}
  - {x_cm: 215, y_from_right_cm: 35, diameter_cm: 25, height_cm: 50, colour: [230, 70, 50]}
  - {x_cm: 395, y_from_right_cm: 110, diameter_cm: 25, height_cm: 50, colour: [230, 70, 50]}
decoys:      # rug pieces, re-drawn from the seed for every repetition
  - {name: small, count: 8, size_cm: [3, 6], colour: [215, 175, 125],
     region: {x_cm: [40, 540], y_from_right_cm: [10, 230]}}
  - {name: large, count: 4, size_cm: [22, 28], colour: [215, 175, 125],
     region: {x_cm: [40, 540], y_from_right_cm: [20, 220]}}
truth: {rows: 107, cols: 48, cell_cm: 5, radius_cm: 15, radius_step_cm: 1, angle_step_deg: 20}
lighting: {ambient: 0.75, spot: 0.6, falloff_cm: 150, lights_off_gain: 0.2, lights_off_from_cycle: -1}
