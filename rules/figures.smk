rule draw_figures:
    input:
        get_case_tables(),
    output:
        report(
            get_figures(),
            caption="report/correction.rst",
            category="Drag corrections",
        ),
    log:
        f"{LOGS}/figures.log",
    conda:
        "../envs/analysis.yaml"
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
    log:
        f"{LOGS}/report.log",
    conda:
        "../envs/analysis.yaml"
    script:
        "../scripts/write_report.py"


rule report:
    input:
        f"{RES}/report.html",
