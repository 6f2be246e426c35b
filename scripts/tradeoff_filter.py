"""Binned tables of one tradeoff variant: its own snapshots (run), the reference's snapshots
filtered with its settings (filter), or the reference's first tables (subset)."""

import json
from collections import defaultdict
from pathlib import Path

from coarsedrag import atomic, stages, tradeoff

vcfg = tradeoff.variant_config(snakemake.config, snakemake.params.variant)
kind = snakemake.params.kind
workdir = Path(snakemake.params.workdir)
if kind == "run":
    snapshots = [Path(p) for p in json.loads(Path(snakemake.input[0]).read_text())]
else:
    snapshots = [Path(p) for p in snakemake.input]
tables = defaultdict(list)
for path in snapshots:
    case = path.parent.name
    if kind == "subset":
        tables[case].append(str(path))
        continue
    out = workdir / "corrections" / case / f"{path.stem}.parquet"
    stages.filter_snapshot(path, vcfg, out)
    tables[case].append(str(out))
atomic.write_json(Path(snakemake.output[0]), dict(tables))
