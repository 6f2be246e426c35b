# The `clusters-small` set-up in a box twice as wide: 45 x 45 x 180 d_p (2 x 2 x 8 v_t^2/g at
# 50 um; 15 x 15 x 60 cells, 69,614 particles), 20 tau_p of warm-up and 10 snapshots. Wide
# enough for filters of 9, 15 and 21 d_p and so for a Delta_f -> infinity value, but the widest
# is half the box: purpose demo (a closure scene would refuse it; the `clusters` scene is the
# one sized for that).
scene: clusters-2l
purpose: demo
cases:
  - {d_p: 50.0e-6, phi: 0.1}
domain:
  size_dp: [45, 45, 180]
  cell_dp: 3
schedule:
  # short for this box: over five packings the heterogeneity still rises through 21-30
  # tau_p and stops at about 30 (bench/startup_transient.py); kept at 20 for its committed runs
  warmup_tau: 20
  snapshot_every_tau: 1
  snapshots: 10
backend: mppic
solver:
  tasks: 2
  restart_every: 200  # fresh MP-PIC legs have cost less per step; not established (README)
  sort_parcels: true  # each restart reads its parcels in cell order: 0.58x the CPU per step (README)
  cfl: 0.15
  mppic: {p_solid: 0.1}
analysis:
  filter_cells: [1, 3, 5, 7]
  parcel_sizes: [1, 8, 27]
