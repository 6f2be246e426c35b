"""The paper's Figs. 3-5 and 7-9 for every particle size, from the analysis tables."""

from pathlib import Path

from coarsedrag import stages

stages.figures(Path(snakemake.input[0]).parent, snakemake.config, Path(snakemake.output[0]).parent)
