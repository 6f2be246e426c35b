"""Close a run: its summary from the summaries of its restart chunks."""

from pathlib import Path

from coarsedrag import stages

stages.finish_run([Path(p) for p in snakemake.input], Path(snakemake.output[0]))
