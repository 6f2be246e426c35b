# CFD-DEM where MP-PIC clusters: the `clusters-small` box (50 um at <phi> = 0.1, 24 x 24 x 96 d_p
# = 1.06 x 1.06 x 4.2 v_t^2/g, 8 x 8 x 32 cells of 3 d_p, 10,561 particles) with DPMFoam's Hertz
# contacts instead of MP-PIC's particle stress, so that the DEM-against-MP-PIC trade is measured
# where clusters exist (`snakemake tradeoff` on it: the backend knob runs its MP-PIC twin).
# 10 tau_p of warm-up and 7 snapshots 1 tau_p apart (17 tau_p in all), fewer than the paper's
# 10 + 20: DEM costs 12-15 min of wall time per tau_p here once it clusters. It first ran as
# 7 + 3 (10 tau_p, 7928 s wall on 2 ranks in one sitting) and was then extended to 10 + 7 by
# raising the schedule: the run resumed from 10 tau_p (README). Its cost
# (`coarsedrag cost clusters-dem`) counts DPMFoam's own collision sub-cycles at the plan's
# impact speed, which its fastest particle reaches once clustered (175 planned; 179-191 seen,
# medians per tau_p).
# It runs in restart chunks planned at under half an hour (cost.max_runtime_h), so that a
# stopped session loses at most one chunk's progress since its last written time.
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
  snapshots: 7
backend: dpmfoam
solver:
  tasks: 2
  cfl: 0.15
  mppic: {p_solid: 0.1}  # the MP-PIC twin (tradeoff backend knob) = clusters-small's models
analysis:
  filter_cells: [1, 3, 5, 7]
  parcel_sizes: [1, 8, 27]
cost:
  max_runtime_h: 0.5
