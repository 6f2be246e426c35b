# CFD-DEM where MP-PIC clusters: the `clusters-small` box (50 um at <phi> = 0.1, 24 x 24 x 96 d_p
# = 1.06 x 1.06 x 4.2 v_t^2/g, 8 x 8 x 32 cells of 3 d_p, 10,561 particles) with DPMFoam's Hertz
# contacts instead of MP-PIC's particle stress, so that the DEM-against-MP-PIC trade is measured
# where clusters exist (`snakemake tradeoff` on it: the backend knob runs its MP-PIC twin).
# 7 tau_p of warm-up and 3 snapshots 1 tau_p apart (10 tau_p in all), fewer than the paper's
# 10 + 20, so that it fits one 3 h sitting: it took 7928 s wall on 2 ranks, 9.9 min per tau_p
# over the first 3 tau_p and ~15 once clustering (E = 1 MPa, 12 steps per contact; DPMFoam's
# collision sub-cycles rise with its fastest particle). Its slip saturates by ~7 tau_p, its
# filtered heterogeneity had not by 10 (README). `coarsedrag cost clusters-dem` says 1.35 h
# (linear in particles: it knows nothing of the rise with clustering). It runs in
# restart chunks planned at under half an hour (cost.max_runtime_h), so that a stopped session loses at
# most one chunk's progress since its last written time.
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
