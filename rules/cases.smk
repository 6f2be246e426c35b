rule generate_case:
    output:
        directory(f"{RES}/cases/{{case}}"),
    log:
        f"{LOGS}/cases/{{case}}.log",
    benchmark:
        f"{RES}/benchmarks/cases/{{case}}.tsv"
    conda:
        "../envs/solver.yaml"
    params:
        setup=case_setup,
    script:
        "../scripts/generate_case.py"


rule cases:
    input:
        get_case_templates(),
