"""Binned tables of one tradeoff variant: its own snapshots (run), the reference's snapshots
filtered with its settings (filter), or the reference's first tables (subset)."""

from collections import defaultdict
from pathlib import Path

from coarsedrag import atomic, stages, tradeoff

vcfg = tradeoff.variant_config(snakemake.config, snakemake.params.variant)
kind = snakemake.params.kind
workdir = Path(snakemake.params.workdir)
failed = None
if kind == "run":
    run = tradeoff.read_run(Path(snakemake.input[0]))
    snapshots, failed = [Path(p) for p in run["snapshots"]], run["failed"]
else:
    snapshots = [Path(p) for p in snakemake.input]
tables: dict = defaultdict(list)
for path in snapshots:
    case = path.parent.name
    if kind == "subset":
        tables[case].append(str(path))
        continue
    out = workdir / "corrections" / case / f"{path.stem}.parquet"
    stages.filter_snapshot(path, vcfg, out)
    tables[case].append(str(out))
atomic.write_json(Path(snakemake.output[0]), {"failed": failed} if failed else dict(tables))
