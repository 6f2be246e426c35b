"""The closure file (correction table + metadata) from the analysis tables and summary."""

from pathlib import Path

from coarsedrag import closure

closure.build(
    Path(snakemake.input[0]).parent,
    Path(snakemake.input.summary),
    Path(snakemake.output[0]).parent,
    snakemake.config,
)
