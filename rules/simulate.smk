# The solver runs in restart chunks (one job each; one chunk unless the cost model says the
# run exceeds the queue's wall limit, cost.max_runtime_h). The run directory
# results/<scene>/runs/<case> lives outside the declared outputs, so a killed or timed-out
# job resumes from its latest complete time.
rule run_solver:
    input:
        get_chunk_inputs,
    output:
        f"{RES}/simulate/{{case}}.chunk{{chunk}}.json",
    log:
        f"{LOGS}/simulate/{{case}}.chunk{{chunk}}.log",
    benchmark:
        f"{RES}/benchmarks/simulate/{{case}}.chunk{{chunk}}.tsv"
    conda:
        "../envs/solver.yaml"
    container:
        CONTAINER
    envmodules:
        *MODULES,
    threads: solver_tasks
    resources:
        mpi="mpirun",
        tasks=solver_tasks,
        cpus_per_task=1,
        runtime=solver_runtime,
        mem_mb_per_cpu=solver_mem,
    params:
        rundir=get_rundir,
        until=get_chunk_end,
    script:
        "../scripts/run_solver.py"


localrules:
    finish_run,
    costs,


rule finish_run:
    input:
        get_chunks,
    output:
        f"{RES}/simulate/{{case}}.json",
    log:
        f"{LOGS}/simulate/{{case}}.log",
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/finish_run.py"


rule costs:
    output:
        f"{RES}/cost.tsv",
    log:
        f"{LOGS}/cost.log",
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/write_costs.py"


rule simulate:
    input:
        get_runs(),
