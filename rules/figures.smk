rule draw_figures:
    input:
        ANALYSIS,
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


rule draw_picture:
    input:
        get_last_snapshot,
    output:
        report(
            f"{RES}/figures/{{case}}_phi.png",
            caption="report/picture.rst",
            category="Solid fraction",
        ),
    log:
        f"{LOGS}/figures/{{case}}_phi.log",
    conda:
        "../envs/analysis.yaml"
    params:
        case=get_case_name,
    script:
        "../scripts/draw_picture.py"


rule check_case:
    input:
        snapshots=get_snapshots,
        run=f"{RES}/simulate/{{case}}.json",
    output:
        json=f"{RES}/checks/{{case}}.json",
        figure=report(
            f"{RES}/figures/{{case}}_checks.png",
            caption="report/checks.rst",
            category="Checks",
        ),
    log:
        f"{LOGS}/checks/{{case}}.log",
    conda:
        "../envs/analysis.yaml"
    params:
        case=get_case_name,
    script:
        "../scripts/check_case.py"


rule figures:
    input:
        get_figures(),
        get_pictures(),


rule write_report:
    input:
        figures=get_figures() + get_pictures() + get_check_figures(),
        analysis=ANALYSIS,
        summary=f"{RES}/summary.json",
        checks=get_checks(),
        runs=get_runs(),
        beyond=BEYOND[0],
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
