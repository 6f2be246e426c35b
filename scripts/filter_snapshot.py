"""Filtered drag coefficients of one snapshot, binned by filtered solid fraction."""

from pathlib import Path

from coarsedrag import stages

stages.filter_snapshot(
    Path(snakemake.input[0]),
    {"analysis": snakemake.params.analysis},
    Path(snakemake.output[0]),
)
