"""A self-contained HTML page of the run: figures, correction tables, solver runs, config."""

from pathlib import Path

from coarsedrag import report

report.write_html(
    Path(snakemake.output[0]),
    snakemake.config,
    figures=[Path(p) for p in snakemake.input.figures],
    tables=[Path(p) for p in snakemake.input.tables],
    runs=[Path(p) for p in snakemake.input.runs],
)
