"""A self-contained HTML page of the run: kappa, figures, corrections, solver runs, config."""

from pathlib import Path

from coarsedrag import report

report.write_html(
    Path(snakemake.output[0]),
    snakemake.config,
    figures=[Path(p) for p in snakemake.input.figures],
    analysis=[Path(p) for p in snakemake.input.analysis],
    summary=Path(snakemake.input.summary),
    runs=[Path(p) for p in snakemake.input.runs],
    checks=[Path(p) for p in snakemake.input.checks],
    beyond=Path(snakemake.input.beyond),
)
