# The three particle sizes at <phi> = 0.1 in a box a fifth of the paper's edge (48 d_p:
# 0.74 v_t^2/g across at 75 um, far less at 150 and 300 um, so the clusters are box-limited).
# DPMFoam on 2 cores: about 620 wall-hours with the 1.5 safety factor, 415 without
# (`coarsedrag cost workstation`), not a weekend.
# Filters up to a third of the lateral box (5 cells), as a closure scene must keep.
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
  filter_cells: [1, 3, 5]
  parcel_sizes: [1, 8, 27, 64, 125]
