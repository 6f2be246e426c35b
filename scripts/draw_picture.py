"""The Fig. 2-style solid-fraction picture of a case's last snapshot."""

from pathlib import Path

from coarsedrag import stages

stages.picture(
    Path(snakemake.input[0]), Path(snakemake.output[0]), snakemake.config, snakemake.params.case
)
