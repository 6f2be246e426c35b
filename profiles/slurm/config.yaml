# Cluster profile: snakemake --profile profiles/slurm  (needs snakemake-executor-plugin-slurm)
# Site settings (account, partition, modules or container) go in a profile of your own that
# extends this one; see profiles/slurm/README.md. Do not edit the rules for them.
executor: slurm
jobs: 200
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
latency-wait: 60
retries: 1
default-resources:
  runtime: 30
  mem_mb_per_cpu: 2000
  cpus_per_task: 1
# run_solver's runtime and mem_mb_per_cpu come from the cost model (coarsedrag cost <scene>),
# runtime doubling on each retry; its MPI launcher here is srun
set-resources:
  # dpmfoam/mppic pack the particles here (serial LIGGGHTS): a generous allowance for the
  # paper's 31.7 M particles, not a measured figure (the largest packing run here is 220 k)
  generate_case:
    mem_mb_per_cpu: 64000
    runtime: 1440
  run_solver:
    mpi: srun
    cpus_per_task: 1
  # one job reads every snapshot again (two-marker table, dynamic kappa): serial, long
  beyond:
    mem_mb_per_cpu: 32000
    runtime: 1440
  convert_snapshot:
    mem_mb_per_cpu: 16000
    runtime: 60
  filter_snapshot:
    mem_mb_per_cpu: 8000
    runtime: 60
# the many short per-snapshot jobs go in groups of 20 (one SLURM job each)
groups:
  - convert_snapshot=post
  - filter_snapshot=post
group-components:
  - post=20
