# MP-PIC where the suspension does not stay homogeneous: 50 um particles at <phi> = 0.1 in a
# 66 x 66 x 264 d_p box (2.9 x 2.9 x 11.7 v_t^2/g with the Wen & Yu v_t = 0.106 m/s; 22 x 22 x 88
# cells of 3 d_p; 219,631 particles), 42 tau_p of warm-up (a 20 tau_p warm-up was still rising at
# 30 tau_p, a 28 tau_p one at 38 in two runs: clusters-38tau), then a snapshot every tau_p for 10.
# MPPICFoam with a weak particle stress (pSolid 0.1 Pa: at 10 Pa the stress stabilises the
# uniform state outright, Wallis' criterion) and the MPPIC tutorials' collision surrogates
# (relaxation damping, stochastic isotropy). OpenFOAM's adjustable step at maxCo 0.5, capped at
# the step of a Courant number of 0.15 at 2 v_t: the gas speed in the heterogeneous state grows
# (a fixed step at 0.3 stalled at a Courant maximum of 1.3; at 0.15 it reached 1.09), and the
# step shrinks with it (cost.clustered_gas_speed_vt). Restart chunks of at most 1.25 h by the
# cost model, safety factor included (4 here: the last, clustered one is the costliest), so
# that a session can stop between them and resume.
# MP-PIC data carry a particle-stress model, not contacts: explore with it, quote DEM.
scene: clusters
purpose: closure
cases:
  - {d_p: 50.0e-6, phi: 0.1}
domain:
  size_dp: [66, 66, 264]
  cell_dp: 3
schedule:
  warmup_tau: 42  # 28 at first (clusters-38tau): still rising at 38 tau_p, so run on from there
  snapshot_every_tau: 1
  snapshots: 10
backend: mppic
solver:
  tasks: 2
  restart_every: 200  # fresh MP-PIC legs have cost less per step; not established (README)
  sort_parcels: true  # restarts read their parcels in cell order: 0.58x the CPU per step in a bench, not seen over 38-52 tau_p on a slower machine (README)
  cfl: 0.15
  max_courant: 0.5
  mppic: {p_solid: 0.1}
cost:
  max_runtime_h: 1.25
analysis:
  filter_cells: [1, 3, 5, 7]
  parcel_sizes: [1, 8, 27]
