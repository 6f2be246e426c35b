$schema: "https://json-schema.org/draft/2020-12/schema"
title: coarsedrag configuration
type: object
additionalProperties: false
required: [scene, material, cases, domain, schedule, backend, solver, analysis]
properties:
  scene:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: name of the scene; results go to results/<scene>/
  purpose:
    enum: [closure, demo, smoke, validation]
    default: demo
    description: "what the scene is for: closure (numbers meant to be quoted) or showing/checking the machinery; warnings follow from it (src/coarsedrag/scene.py)"
  material:
    type: object
    additionalProperties: false
    required: [rho_p, rho_g, mu_g, gravity, young, poisson, restitution, friction]
    properties:
      rho_p: {type: number, exclusiveMinimum: 0}
      rho_g: {type: number, exclusiveMinimum: 0}
      mu_g: {type: number, exclusiveMinimum: 0}
      gravity: {type: number, exclusiveMinimum: 0}
      young: {type: number, exclusiveMinimum: 0}
      poisson: {type: number, minimum: 0, exclusiveMaximum: 0.5}
      restitution: {type: number, exclusiveMinimum: 0, maximum: 1}
      friction: {type: number, minimum: 0}
  cases:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [d_p, phi]
      properties:
        d_p: {type: number, exclusiveMinimum: 0, description: "particle diameter, m"}
        phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: domain-averaged solid fraction}
  domain:
    type: object
    additionalProperties: false
    required: [size_dp, cell_dp]
    properties:
      size_dp:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 100000}
        minItems: 3
        maxItems: 3
      cell_dp: {type: number, exclusiveMinimum: 0, maximum: 1000}
  schedule:
    type: object
    additionalProperties: false
    required: [warmup_tau, snapshot_every_tau, snapshots]
    properties:
      warmup_tau: {type: number, minimum: 0}
      snapshot_every_tau: {type: number, exclusiveMinimum: 0}
      snapshots: {type: integer, minimum: 1}
      baseline_snapshots:
        type: integer
        minimum: 0
        maximum: 10
        default: 3
        description: "early snapshots while the suspension is still homogeneous (t <= baseline_until_tau and before the warm-up ends): the self-induced-velocity baseline of the corrections; 0: none"
      baseline_until_tau: {type: number, exclusiveMinimum: 0, default: 0.3}
  backend:
    enum: [dpmfoam, mppic, cfdem]
  solver:
    type: object
    additionalProperties: false
    properties:
      tasks: {type: integer, minimum: 1, default: 1}
      interpolation: {enum: [cell, cellPoint], default: cell}
      cfl: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.3}
      max_courant:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1
        default: null
        description: "dpmfoam/mppic: OpenFOAM's adjustable step (adjustTimeStep, maxCo = this, maxDeltaT = the plan's step from cfl): the step shrinks where clusters raise the gas speed and the snapshots are still written at their exact times (writeControl adjustableRunTime); null: the plan's fixed step"
      restart_every:
        type: integer
        minimum: 0
        default: 0
        description: "dpmfoam/mppic: restart the solver from its last write after about this many fluid steps (the nearest whole number of write intervals, at least one: 200 is every 2nd write at 109 steps per write, every write at 338; the drive is not corrected at these restarts). On 2 ranks MPPICFoam's cost per step has been seen to rise within a leg and fall back at a restart (5 legs of 132 steps took 0.75x the CPU of one leg of 660 from a clustered state, bench/restart_cost.py), but repeated identical one-leg runs on one machine differ by nearly as much (bench/figures/restart_cost_repeat.txt): the gain is not established. Each restart costs a start-up of a few seconds, so it pays where a step costs a good fraction of a second; 0: restart only where the run must stop anyway"
      sort_parcels:
        type: boolean
        default: false
        description: "dpmfoam/mppic: before each solver start from a written time (a chunk, a restart), rewrite the cloud there with its parcels in cell order (coarsedrag.cloud_order; identities and values unchanged, only their order). The solver walks its parcels in list order, which loses all relation to space as they mix: from a clustered `clusters` state, one leg of 218 steps on 2 ranks took 0.58x the CPU per step from its cloud sorted, in runs alternated A B A B (bench/restart_cost.py --sort, bench/figures/restart_cost_sort.txt); the order decays again within a leg, so it pays with restart_every. A cloud that cannot be reordered (binary, a parcel's long collision-record list) is logged and read as written"
      collision_resolution_steps: {type: integer, minimum: 5, default: 12}
      impact_speed_vt: {type: number, exclusiveMinimum: 0, default: 2.0}
      write_format:
        enum: [ascii, binary]
        default: ascii
        description: "binary: smaller and faster to write; converted to ascii by foamFormatConvert when read (dpmfoam/mppic, reconstructed times)"
      drive_correction:
        type: boolean
        default: true
        description: "dpmfoam/mppic: at each restart (a chunk, a resumed run, and the end of the warm-up, where the run stops once for it), shift the fixedJump when the mixture momentum drifts steadily by more than 0.2 % of the solids' buoyant weight (drive.py; corrections in the run's coarsedrag.drive.json)"
      mppic:
        type: object
        additionalProperties: false
        description: "MPPICFoam's particle-phase models (backend mppic): the packing stress and the collision surrogates that replace contacts"
        properties:
          p_solid: {type: number, minimum: 0, default: 10.0, description: "HarrisCrighton pSolid [Pa]: the particle stress p_s = pSolid phi^beta / max(alpha_packed - phi, eps (1 - phi))"}
          beta: {type: number, minimum: 0, default: 2.0}
          alpha_packed: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.6}
          eps: {type: number, exclusiveMinimum: 0, default: 1.0e-2, description: "keeps the stress finite at packing (OpenFOAM's MPPIC tutorials: 1e-2)"}
          limiting: {type: boolean, description: "the implicit packing model's applyLimiting (unset: on, as in OpenFOAM's MPPIC tutorials; left out of a configuration that does not set it, so runs made before it existed are not invalidated). On, it keeps a face's stress correction only where it opposes the mean particle flux through the face: that changes the cloud's momentum without passing it to the gas, a force on the particles that is neither drag nor gravity and depends on the mesh frame (bench/mppic_momentum.py); off, the stress conserves it"}
          damping: {enum: [none, relaxation], default: relaxation, description: "relaxation: particle velocities relaxed towards the local mean over a collision time (O'Rourke & Snider 2010)"}
          isotropy: {enum: [none, stochastic], default: stochastic, description: "stochastic: collisions randomise velocity directions over a collision time (O'Rourke & Snider 2012)"}
      seed: {type: integer, minimum: 0, default: 1}
      packing:
        enum: [liggghts, random]
        default: liggghts
        description: "initial positions: LIGGGHTS insert/pack (shaken), or numpy random sequential addition"
  analysis:
    type: object
    additionalProperties: false
    required: [filter_cells]
    properties:
      filter_cells:
        type: array
        minItems: 1
        items: {type: integer, minimum: 1}
      parcel_sizes:
        type: array
        items: {type: integer, minimum: 1}
        default: [1]
      mapping: {enum: [kernel, trilinear], default: kernel}
      directions:
        type: array
        minItems: 1
        items: {enum: [x, y, z]}
        default: [z]
      phi_bin_width: {type: number, exclusiveMinimum: 0, default: 0.02}
      phi_bin_max: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.64}
      phi_max: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.587}
      min_bin_count: {type: integer, minimum: 1, default: 30}
      max_interval_width: {type: number, exclusiveMinimum: 0, default: 1.0}
      min_slip: {type: number, minimum: 0, default: 1.0e-6}
      beyond:
        type: object
        additionalProperties: false
        description: "the `beyond` stage (src/coarsedrag/beyond.py): two-marker tables and the a-priori dynamic kappa"
        properties:
          markers:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [slip, phi_variance]}
            default: [slip, phi_variance]
            description: "second markers beside phi_f: slip = |w~_z| / v_t; phi_variance = <phi^2>_G - phi_f^2 (the filtered phi variance)"
          methods:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [eulerian, lagrangian, parcel]}
            default: [eulerian, lagrangian, parcel]
            description: "which filtered corrections get the two-marker tables (the Lagrangian one per particle, parcels of every analysis.parcel_sizes above 1, seeded at every particle)"
          test_extra:
            type: integer
            minimum: 1
            default: 2
            description: "the dynamic procedure's test filter: Delta + this many cells"
      resolved_force:
        enum: [solver, recomputed]
        default: solver
        description: "solver: the drag the solver applied (particles/f_drag, solver phi, cell counts); recomputed: the paper's authors' convention (kernel re-mapping, Wen & Yu model A recomputed with kernel-weighted gas values)"
      filtered_interpolation:
        enum: [consistent, trilinear]
        default: consistent
        description: "filtered values at a particle: gathered as the resolved ones (cell for solver, the kernel for recomputed) or trilinear"
      estimator:
        enum: [force_ratio, coefficient_ratio, mean_ratio]
        default: force_ratio
        description: "bin value: force_ratio = sum F / sum beta_WY w~ (primary); coefficient_ratio = sum(F/w~) / sum beta_WY (the paper's); mean_ratio = mean of per-sample ratios (the authors' code)"
      drag_form:
        enum: [solver, A, B]
        default: solver
        description: "Wen & Yu form of the figures' normalisation: solver = the resolved drag's (the fine solver's under resolved_force solver: B for DPMFoam/MPPICFoam, A for CFDEM; A under recomputed), so a one-cell filter gives 1; both are always in the tables and summary.json"
      parcel_seed_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0
        description: "share of particles that seed a parcel (a speed/accuracy knob)"
      parcel_seed: {type: integer, minimum: 0, default: 0}
  cost:
    type: object
    additionalProperties: false
    description: "cost model (src/coarsedrag/cost.py); figures measured by bench/cost_model.py"
    properties:
      dem_particle_step_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 8.0e-6, description: "core-seconds per particle per DEM step of the coupled solver, backend cfdem (8e-6: the paper's >150 h on 256 cores for 31.7 M particles; LIGGGHTS alone: 6e-8, bench/cost_model.py)"}
      dpmfoam_particle_step_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 7.5e-6, description: "core-seconds per particle per collision sub-cycle DPMFoam takes (its own count, physics.openfoam_subcycles) on 2 ranks (7.5e-6: clusters-dem 10-17 tau_p, clustered; its whole run gives 7.96e-6, bench/cost_calibration.py; serial and homogeneous 4.9e-6, bench/solver_cost.py)"}
      mppic_particle_step_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-5, description: "core-seconds per particle per fluid step of MPPICFoam on 2 ranks (1.0e-5: the geometric mean, 1.03e-5, of what the uncontended clusters-2l, clusters and clusters-fr88 runs give, bench/cost_calibration.py; serial and homogeneous 5.8e-6, bench/solver_cost.py)"}
      cfd_cell_step_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 3.3e-6, description: "core-seconds per fluid cell per fluid step"}
      mem_particle_bytes: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, default: 2000}
      mem_cell_bytes: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, default: 5000}
      mem_base_mb_per_task: {type: number, minimum: 0, maximum: 1.0e+7, default: 300}
      clustered_gas_speed_vt: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 11.6, description: "with solver.max_courant: the largest gas speed in the box once clusters have formed, in units of the Wen & Yu v_t, which sets the adjustable step the cost model counts (cost.fluid_steps; 11.6: the clusters scene's long run, 50 um at <phi> 0.1, the step it took over 20-26 tau_p, printed by bench/clusters_summary.py from its per-step record)"}
      max_runtime_h: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5, default: 48, description: "the queue's wall limit per job: longer runs go in restart chunks"}
      safety: {type: number, minimum: 1, maximum: 100, default: 1.5}
  cluster:
    type: object
    additionalProperties: false
    properties:
      modules:
        type: array
        items: {type: string, pattern: "^[A-Za-z0-9_./+-]+$"}
        default: []
        description: "environment modules for the solver jobs (snakemake --use-envmodules)"
      container:
        type: string
        default: ""
        description: "apptainer image (path or URI) for the solver jobs (--software-deployment-method apptainer); envs/cfdem.def builds one"
  tradeoff:
    type: object
    additionalProperties: false
    description: "the tradeoff target: variants of the scene, one knob each (src/coarsedrag/tradeoff.py)"
    properties:
      knobs:
        type: object
        additionalProperties: false
        description: "knobs derived from whatever scene runs (each scene gets valid variants); null switches one off"
        properties:
          backend: {type: boolean, default: true, description: "DEM <-> MP-PIC"}
          young_factor: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1000, default: 0.1}
          box_factor: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.75}
          cell_factor: {type: [number, "null"], exclusiveMinimum: 1, maximum: 10, default: 1.333}
          snapshots_factor: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.5}
          parcel_seed_fraction: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1, default: 0.25}
          resolved_force: {type: boolean, default: true, description: "the solver's drag <-> the authors' recomputed convention"}
          mppic_surrogates: {type: boolean, default: true, description: "mppic scenes: MPPICFoam's damping and isotropy models on <-> off"}
      variants:
        type: object
        description: "extra variants: name -> config overrides merged onto the scene"
        propertyNames: {pattern: "^[a-z0-9_]+$"}
        additionalProperties: {type: object}
        default: {}
