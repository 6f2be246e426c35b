"""One written time of a finished run -> the snapshot HDF5 of the data contract."""

from pathlib import Path

from coarsedrag import stages

stages.convert(
    Path(snakemake.params.rundir),
    snakemake.wildcards.k,
    Path(snakemake.output[0]),
    scene=snakemake.params.scene,
)
