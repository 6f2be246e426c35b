rule convert_snapshot:
    input:
        f"{RES}/simulate/{{case}}.json",
    output:
        f"{RES}/snapshots/{{case}}/{{k}}.h5",
    log:
        f"{LOGS}/snapshots/{{case}}/{{k}}.log",
    benchmark:
        f"{RES}/benchmarks/snapshots/{{case}}/{{k}}.tsv"
    conda:
        "../envs/analysis.yaml"
    params:
        rundir=get_rundir,
        scene=SCENE,
    script:
        "../scripts/convert_snapshot.py"


rule snapshots:
    input:
        get_snapshots(),
