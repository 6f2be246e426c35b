rule generate_case:
    output:
        directory(f"{RES}/cases/{{case}}"),
    conda:
        "../envs/solver.yaml"
    log:
        f"{LOGS}/cases/{{case}}.log",
    script:
        "../scripts/generate_case.py"


rule cases:
    input:
        get_case_templates(),
