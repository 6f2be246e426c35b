"""Steady state and momentum budget of one case, from its snapshots."""

from pathlib import Path

from coarsedrag import stages

stages.check_case(
    [Path(p) for p in snakemake.input],
    snakemake.config,
    snakemake.params.case,
    Path(snakemake.output.json),
    Path(snakemake.output.figure),
)
