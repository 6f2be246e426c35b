"""Sum the binned tables of a case's snapshots."""

from pathlib import Path

from coarsedrag import stages

stages.aggregate([Path(p) for p in snakemake.input], Path(snakemake.output[0]))
