"""Steady state and momentum budget of one case, from its snapshots and its run summary."""

from pathlib import Path

from coarsedrag import stages

stages.check_case(
    [Path(p) for p in snakemake.input.snapshots],
    snakemake.config,
    snakemake.params.case,
    Path(snakemake.output.json),
    Path(snakemake.output.figure),
    run_summary=Path(snakemake.input.run),
)
