"""Beyond the paper: the two-marker correction and the a-priori dynamic kappa."""

from collections import defaultdict
from pathlib import Path

from coarsedrag import beyond

snapshots = defaultdict(list)
for path in map(Path, snakemake.input.snapshots):
    snapshots[path.parent.name].append(path)
beyond.run(
    snapshots,
    snakemake.config,
    Path(snakemake.input.summary),
    Path(snakemake.output[0]).parent,
)
