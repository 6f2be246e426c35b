# Exactly the study of Ozel et al. (2016), Table 1: nine (d_p, <phi>) pairs in
# 240 x 240 x 960 d_p periodic boxes on a 3 d_p grid, 10 tau warm-up, then a snapshot
# every tau for 20 tau. Cluster scale: run it with --profile profiles/slurm.
# Backend DPMFoam (CFD-DEM, Wen & Yu model B): the one this project has run end to end, MPI
# included (whole-plane x/y decomposition: 256 ranks = 16 x 16 columns of 5 x 5 x 320 cells).
# `backend: cfdem` (CFDEMcoupling, the paper's code, model A) is generated and its parts tested,
# but its coupled run has never executed here: see the README before choosing it.
scene: paper
purpose: closure
cases:
  - {d_p: 75.0e-6, phi: 0.02}
  - {d_p: 75.0e-6, phi: 0.1}
  - {d_p: 75.0e-6, phi: 0.3}
  - {d_p: 150.0e-6, phi: 0.02}
  - {d_p: 150.0e-6, phi: 0.1}
  - {d_p: 150.0e-6, phi: 0.2}
  - {d_p: 300.0e-6, phi: 0.02}
  - {d_p: 300.0e-6, phi: 0.1}
  - {d_p: 300.0e-6, phi: 0.2}
domain:
  size_dp: [240, 240, 960]
  cell_dp: 3
schedule:
  warmup_tau: 10
  snapshot_every_tau: 1
  snapshots: 20
backend: dpmfoam
solver:
  tasks: 256
analysis:
  filter_cells: [3, 5, 7, 9, 11, 13, 15, 17]
  parcel_sizes: [1, 8, 27, 64, 125]
