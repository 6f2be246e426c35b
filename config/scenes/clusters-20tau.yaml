# The first run of the `clusters` scene, kept as its own scene because its committed results
# (bench/figures/clusters-20tau_*, made under the scene name `clusters`, which their files
# still carry inside) are the ones the Froude comparison with `clusters-fr88` uses: the same
# schedule (20 tau_p of warm-up, 10 snapshots) and a fixed step, as that run. Its
# heterogeneity had not saturated at 30 tau_p; `clusters` now runs 28 + 10 tau_p with the
# adjustable step.
# MP-PIC where the suspension does not stay homogeneous: 50 um particles at <phi> = 0.1 in a
# 66 x 66 x 264 d_p box (2.9 x 2.9 x 11.7 v_t^2/g with the Wen & Yu v_t = 0.106 m/s; 22 x 22 x 88
# cells of 3 d_p; 219,631 particles), 20 tau_p of warm-up, then a snapshot every tau_p for 10.
# MPPICFoam with a weak particle stress (pSolid 0.1 Pa: at 10 Pa the stress stabilises the
# uniform state outright, Wallis' criterion) and the MPPIC tutorials' collision surrogates
# (relaxation damping, stochastic isotropy); a Courant number of 0.15 at 2 v_t, because the
# slip in the heterogeneous state grows (at 0.3 the solver stalled at a Courant maximum of 1.3).
# MP-PIC data carry a particle-stress model, not contacts: explore with it, quote DEM.
scene: clusters-20tau
purpose: closure
cases:
  - {d_p: 50.0e-6, phi: 0.1}
domain:
  size_dp: [66, 66, 264]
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
