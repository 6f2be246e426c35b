# The paper's smallest Froude number, Fr_p = 88.4: 75 um particles at <phi> = 0.1 in the
# smallest box the closure criteria allow (1 x 1 x 4 v_t^2/g with the Wen & Yu v_t = 0.218 m/s:
# 66 x 66 x 264 d_p, 22 x 22 x 88 cells of 3 d_p, 219,631 particles), the `clusters` scene's
# particle-phase models and Courant number, 25 tau_p of warm-up and 10 snapshots, so that a
# kappa can be set beside the paper's 3.1 at the same Fr_p (the `clusters` scene was still
# growing after 30 tau_p: a short warm-up would measure a transient). `coarsedrag cost
# clusters-fr88` gives its wall time on 2 ranks (the fluid step is 1.4x shorter and tau_p 2.25x
# longer than at 50 um, so it costs ~3.1x the `clusters` scene per tau_p). It runs in restart
# chunks of under an hour (cost.max_runtime_h), so that the drive is corrected at every restart
# (a clustered suspension's mixture rate is rarely steady at the end of the warm-up alone) and a
# killed session loses at most one chunk's progress since its last written time.
scene: clusters-fr88
purpose: closure
cases:
  - {d_p: 75.0e-6, phi: 0.1}
domain:
  size_dp: [66, 66, 264]
  cell_dp: 3
schedule:
  warmup_tau: 25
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
cost:
  max_runtime_h: 0.75
