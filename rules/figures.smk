rule draw_figures:
    input:
        get_case_tables(),
    output:
        report(
            get_figures(),
            caption="report/correction.rst",
            category="Drag corrections",
        ),
    conda:
        "../envs/analysis.yaml"
    log:
        f"{LOGS}/figures.log",
    script:
        "../scripts/draw_figures.py"


rule figures:
    input:
        get_figures(),


rule write_report:
    input:
        figures=get_figures(),
        tables=get_case_tables(),
        runs=get_runs(),
    output:
        f"{RES}/report.html",
    conda:
        "../envs/analysis.yaml"
    log:
        f"{LOGS}/report.log",
    script:
        "../scripts/write_report.py"


rule report:
    input:
        f"{RES}/report.html",
