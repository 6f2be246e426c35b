# CFD-DEM where MP-PIC clusters: the `clusters-small` box (50 um at <phi> = 0.1, 24 x 24 x 96 d_p
# = 1.06 x 1.06 x 4.2 v_t^2/g, 8 x 8 x 32 cells of 3 d_p, 10,561 particles) with DPMFoam's Hertz
# contacts instead of MP-PIC's particle stress, 10 tau_p of warm-up and 10 snapshots, so that
# the DEM-against-MP-PIC trade is measured where clusters exist (`snakemake tradeoff` on it: the
# backend knob runs its MP-PIC twin). Not run yet: `coarsedrag cost clusters-dem` gives 2.7
# wall-hours on 2 ranks with the cost model's 1.5 safety factor, 1.8 h without it (DPMFoam's
# 6.0e-6 CPU-s per particle per collision step from bench/solver_cost.py; ~94 collision steps
# per fluid step at 50 um). It runs in restart chunks of under half an hour (cost.max_runtime_h),
# so that a stopped session loses at most one chunk's progress since its last written time.
scene: clusters-dem
purpose: demo
cases:
  - {d_p: 50.0e-6, phi: 0.1}
domain:
  size_dp: [24, 24, 96]
  cell_dp: 3
schedule:
  warmup_tau: 10
  snapshot_every_tau: 1
  snapshots: 10
backend: dpmfoam
solver:
  tasks: 2
  cfl: 0.15
analysis:
  filter_cells: [1, 3, 5, 7]
  parcel_sizes: [1, 8, 27]
cost:
  max_runtime_h: 0.5
