# A study a workstation finishes over a weekend: the three particle sizes at <phi> = 0.1,
# in a box a tenth of the paper's length.
scene: workstation
purpose: closure
cases:
  - {d_p: 75.0e-6, phi: 0.1}
  - {d_p: 150.0e-6, phi: 0.1}
  - {d_p: 300.0e-6, phi: 0.1}
domain:
  size_dp: [48, 48, 192]
  cell_dp: 3
schedule:
  warmup_tau: 5
  snapshot_every_tau: 1
  snapshots: 10
solver:
  tasks: 2
analysis:
  filter_cells: [3, 5, 7, 9, 11, 13]
  parcel_sizes: [1, 8, 27, 64, 125]
