"""Corrections with intervals, Delta_f -> infinity limits and kappa from every snapshot table
(and the self-induced-velocity baseline from the early snapshots' tables)."""

from collections import defaultdict
from pathlib import Path

from coarsedrag import stages


def by_case(paths):
    tables = defaultdict(list)
    for path in map(Path, paths):
        tables[path.parent.name].append(path)
    return {case: sorted(p) for case, p in tables.items()}


stages.analyse(
    by_case(snakemake.input.tables),
    snakemake.config,
    Path(snakemake.output[0]).parent,
    Path(snakemake.output.summary),
    baseline_tables=by_case(snakemake.input.baseline),
    beyond_path=Path(snakemake.input.beyond),
)
