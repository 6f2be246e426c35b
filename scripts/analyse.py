"""Corrections with intervals, Delta_f -> infinity limits and kappa from every snapshot table."""

from collections import defaultdict
from pathlib import Path

from coarsedrag import stages

tables = defaultdict(list)
for path in map(Path, snakemake.input):
    tables[path.parent.name].append(path)
stages.analyse(
    {case: sorted(paths) for case, paths in tables.items()},
    snakemake.config,
    Path(snakemake.output[0]).parent,
    Path(snakemake.output.summary),
)
