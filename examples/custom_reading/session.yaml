# A reading type the core has never seen: example_ring_scanner publishes example.PointCloud2D,
# example_cloud_grid maps it; both are plugins built against the installed GridFuse.
#   <prefix>/bin/gridfuse run examples/custom_reading/session.yaml --plugin-path build-cr
session: {name: custom-reading, seed: 1}
local_grid: {size_x_cm: 160, size_y_cm: 160, cell_cm: 5}
global_grid: {size_x_cm: 400, size_y_cm: 160}
drivers:
  - {name: scanner, plugin: example_ring_scanner, params: {count: 10}}
logical_sensors:
  - {name: CLOUD, plugin: example_cloud_grid, input: scanner/cloud}
fusion:
  - {name: OR, plugin: vote, params: {min_votes: 1}}
