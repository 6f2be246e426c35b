# Speed against accuracy (the `tradeoff` target): every variant of tradeoff.variants against
# the scene itself. Outputs under results/<scene>/tradeoff/; see src/coarsedrag/tradeoff.py.
rule tradeoff_run:
    output:
        f"{TRADE}/{{variant}}/snapshots.json",
    log:
        f"{TRADE}/{{variant}}/logs/run.log",
    benchmark:
        f"{TRADE}/{{variant}}/benchmarks/run.tsv"
    conda:
        "../envs/solver.yaml"
    threads: solver_tasks
    resources:
        mpi="mpirun",
        tasks=solver_tasks,
        cpus_per_task=1,
    params:
        variant=get_variant,
        workdir=get_variant_dir,
    script:
        "../scripts/tradeoff_run.py"


rule tradeoff_filter:
    input:
        get_tradeoff_filter_input,
    output:
        f"{TRADE}/{{variant}}/tables.json",
    log:
        f"{TRADE}/{{variant}}/logs/filter.log",
    benchmark:
        f"{TRADE}/{{variant}}/benchmarks/filter.tsv"
    conda:
        "../envs/analysis.yaml"
    params:
        variant=get_variant,
        kind=get_variant_kind,
        workdir=get_variant_dir,
    script:
        "../scripts/tradeoff_filter.py"


rule tradeoff_analyse:
    input:
        f"{TRADE}/{{variant}}/tables.json",
    output:
        expand(
            f"{TRADE}/{{{{variant}}}}/analysis/{{name}}.csv",
            name=["corrections", "extrapolation", "kappa"],
        ),
        summary=f"{TRADE}/{{variant}}/summary.json",
    log:
        f"{TRADE}/{{variant}}/logs/analysis.log",
    conda:
        "../envs/analysis.yaml"
    params:
        variant=get_variant,
    script:
        "../scripts/tradeoff_analyse.py"


rule tradeoff_compare:
    input:
        unpack(get_tradeoff_compare_input),
    output:
        table=f"{TRADE}/tradeoff.csv",
        figure=report(
            f"{TRADE}/tradeoff.png",
            caption="report/tradeoff.rst",
            category="Speed against accuracy",
        ),
        html=f"{TRADE}/tradeoff.html",
    log:
        f"{TRADE}/logs/compare.log",
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/tradeoff_compare.py"


rule tradeoff:
    input:
        f"{TRADE}/tradeoff.html",
