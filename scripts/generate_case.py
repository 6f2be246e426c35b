"""Solver case template of one (d_p, <phi>) from the configuration."""

from pathlib import Path

from coarsedrag import stages

with open(snakemake.log[0], "w") as log:
    stages.generate_case(snakemake.config, snakemake.wildcards.case, Path(snakemake.output[0]), log)
