# The smallest box in which this project's MP-PIC set-up leaves the homogeneous state: 50 um
# particles at <phi> = 0.1 in 24 x 24 x 96 d_p (1.06 x 1.06 x 4.2 v_t^2/g; 8 x 8 x 32 cells of
# 3 d_p; 10,561 particles), the `clusters` scene's particle-phase models and Courant number,
# 20 tau_p of warm-up and 10 snapshots. One v_t^2/g across limits the structures (they become
# bands spanning the box) and the widest filter is most of the box: a demonstration of the
# heterogeneous state and of the analysis on it, not a closure (purpose: demo).
scene: clusters-small
purpose: demo
cases:
  - {d_p: 50.0e-6, phi: 0.1}
domain:
  size_dp: [24, 24, 96]
  cell_dp: 3
schedule:
  warmup_tau: 20
  snapshot_every_tau: 1
  snapshots: 10
backend: mppic
solver:
  tasks: 2
  cfl: 0.15
  mppic: {p_solid: 0.1}
analysis:
  filter_cells: [1, 3, 5, 7]
  parcel_sizes: [1, 8, 27]
