# What CI runs for real: one tiny DPMFoam case for a few steps, through every stage.
scene: smoke
purpose: smoke
cases:
  - {d_p: 75.0e-6, phi: 0.1}
domain:
  size_dp: [12, 12, 24]
  cell_dp: 3
schedule:
  warmup_tau: 0.004
  snapshot_every_tau: 0.004
  snapshots: 2
analysis:
  filter_cells: [1, 3]
  parcel_sizes: [1, 8]
