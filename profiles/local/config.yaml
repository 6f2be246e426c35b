# Workstation profile: snakemake --profile profiles/local
cores: all
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
keep-going: false
latency-wait: 5
set-resources:
  run_solver:
    mpi: mpirun
