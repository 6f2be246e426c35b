"""Run (or resume) one restart chunk of the solver; the run directory is kept outside the
outputs."""

from pathlib import Path

from coarsedrag import stages

stages.simulate(
    Path(snakemake.input[0]),
    Path(snakemake.params.rundir),
    Path(snakemake.log[0]),
    Path(snakemake.output[0]),
    tasks=int(snakemake.resources.tasks),
    mpi=str(snakemake.resources.mpi),
    until=float(snakemake.params.until),
)
