rule filter_snapshot:
    input:
        f"{RES}/snapshots/{{case}}/{{k}}.h5",
    output:
        f"{RES}/corrections/{{case}}/{{k}}.parquet",
    log:
        f"{LOGS}/corrections/{{case}}/{{k}}.log",
    benchmark:
        f"{RES}/benchmarks/corrections/{{case}}/{{k}}.tsv"
    conda:
        "../envs/analysis.yaml"
    params:
        analysis=FILTER_ANALYSIS,
    script:
        "../scripts/filter_snapshot.py"


rule aggregate_case:
    input:
        get_snapshot_tables,
    output:
        f"{RES}/corrections/{{case}}.parquet",
    log:
        f"{LOGS}/corrections/{{case}}.log",
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/aggregate_case.py"


rule corrections:
    input:
        get_case_tables(),


rule analyse:
    input:
        tables=get_all_snapshot_tables(),
        baseline=get_baseline_tables(),
        beyond=BEYOND[0],
    output:
        ANALYSIS,
        summary=f"{RES}/summary.json",
    log:
        f"{LOGS}/analysis.log",
    benchmark:
        f"{RES}/benchmarks/analysis.tsv"
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/analyse.py"


rule closure:
    input:
        ANALYSIS,
        summary=f"{RES}/summary.json",
    output:
        CLOSURE,
    log:
        f"{LOGS}/closure.log",
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/closure.py"


rule beyond:
    input:
        snapshots=get_snapshots(),
    output:
        BEYOND,
    log:
        f"{LOGS}/beyond.log",
    benchmark:
        f"{RES}/benchmarks/beyond.tsv"
    conda:
        "../envs/analysis.yaml"
    params:
        # what beyond.run reads of the config: a change reruns it (and the analysis after it)
        analysis=config["analysis"],
        domain=config["domain"],
    script:
        "../scripts/beyond.py"
