"""Correction against filtered solid fraction, per case and method."""

from pathlib import Path

from coarsedrag import stages

tables = {Path(p).stem: Path(p) for p in snakemake.input}
stages.figures(tables, snakemake.config, Path(snakemake.output[0]).parent)
