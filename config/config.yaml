# coarsedrag configuration. The values here are the embedded default scene, `demo`;
# the files in scenes/ override them (snakemake --configfile config/scenes/<name>.yaml).
# Physical parameters are those of Table 1 of Ozel et al. (2016).
scene: demo
purpose: demo             # closure | demo | smoke | validation: what the warnings check for

material:
  rho_p: 1500.0        # particle density [kg/m3]
  rho_g: 1.3           # gas density [kg/m3]
  mu_g: 1.8e-5         # gas dynamic viscosity [Pa s]
  gravity: 9.81        # |g| [m/s2], pointing along -z
  young: 1.0e+6         # Young's modulus [Pa]
  poisson: 0.42        # Poisson's ratio
  restitution: 0.9     # normal coefficient of restitution
  friction: 0.5        # Coulomb friction coefficient

# every (particle diameter [m], domain-averaged solid fraction) pair to simulate
cases:
  - {d_p: 75.0e-6, phi: 0.1}

domain:
  size_dp: [24, 24, 48]   # box edges (x, y, z) in particle diameters; fully periodic
  cell_dp: 3              # fluid cell edge in particle diameters

schedule:               # times in units of tau_p^St of each case
  warmup_tau: 0.2         # to statistical steady state (the paper: 10)
  snapshot_every_tau: 0.1 # (the paper: 1)
  snapshots: 3            # (the paper: 20)

backend: dpmfoam        # dpmfoam | mppic | cfdem

solver:
  tasks: 2                  # MPI ranks per case (split along x and y only)
  interpolation: cell       # gas velocity at particles: cell | cellPoint
  cfl: 0.3                  # fluid Courant number at the expected gas speed
  collision_resolution_steps: 12
  impact_speed_vt: 2.0      # expected impact speed, in terminal velocities
  write_format: ascii
  seed: 1                   # initial particle positions
  packing: liggghts         # liggghts (insert/pack, shaken) | random (numpy fallback)

analysis:
  filter_cells: [3, 5, 7]   # box filter widths in cells (odd); Delta_f = n * cell
  parcel_sizes: [1, 8, 27]  # particles per parcel, n_p
  resolved_force: solver    # solver: the drag the solver applied | recomputed: the authors' convention
  mapping: kernel           # particles to cells for `recomputed`: kernel | trilinear
  filtered_interpolation: consistent  # filtered values at particles: consistent | trilinear
  estimator: force_ratio    # bin value: force_ratio | coefficient_ratio (paper) | mean_ratio (authors)
  drag_form: solver         # Wen & Yu form of the figures: solver (the resolved drag's) | A (paper) | B (OpenFOAM)
  directions: [z]
  phi_bin_width: 0.02
  phi_bin_max: 0.64
  phi_max: 0.587            # Parmentier phi_max
  min_bin_count: 30         # bins with fewer independent filter volumes are flagged
  max_interval_width: 1.0   # bins whose interval is wider than this x |value| are flagged
  min_slip: 1.0e-6          # |filtered slip| below this [m/s]: sample counted, excluded from sum_num
  parcel_seed_fraction: 1.0 # share of particles seeding a parcel (speed/accuracy knob)
  parcel_seed: 0

tradeoff:               # `snakemake tradeoff`: one knob at a time against the running scene
  knobs:                # each becomes a variant derived from the scene (valid for any scene)
    backend: true           # DEM <-> MP-PIC (parcels + particle stress, no collisions)
    young_factor: 0.1       # softer contacts: a longer collision step
    box_factor: 0.75        # a smaller periodic box (whole cells; filters wider than it dropped)
    cell_factor: 1.333      # a coarser grid (the nearest cell that divides the box)
    snapshots_factor: 0.5   # fewer snapshots: a shorter run
    parcel_seed_fraction: 0.25  # parcels seeded from a quarter of the particles
    resolved_force: true    # the solver's drag <-> the authors' recomputed convention
    mppic_surrogates: true  # mppic scenes: MPPICFoam's damping + isotropy models on <-> off
  variants: {}          # extra ones: name -> overrides, e.g. {long_warmup: {schedule: {warmup_tau: 1}}}
