rule run_solver:
    input:
        f"{RES}/cases/{{case}}",
    output:
        f"{RES}/simulate/{{case}}.json",
    log:
        f"{LOGS}/simulate/{{case}}.log",
    benchmark:
        f"{RES}/benchmarks/simulate/{{case}}.tsv"
    conda:
        "../envs/solver.yaml"
    threads: solver_tasks
    resources:
        mpi="mpirun",
        tasks=solver_tasks,
        cpus_per_task=1,
    params:
        rundir=get_rundir,
    script:
        "../scripts/run_solver.py"


rule simulate:
    input:
        get_runs(),
