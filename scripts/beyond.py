"""Beyond the paper: the two-marker corrections and the a-priori dynamic kappa."""

import sys
from collections import defaultdict
from pathlib import Path

from coarsedrag import beyond

snapshots = defaultdict(list)
for path in map(Path, snakemake.input.snapshots):
    snapshots[path.parent.name].append(path)
beyond.run(
    snapshots,
    snakemake.config,
    Path(snakemake.output[0]).parent,
    progress=lambda text: print(f"[beyond] {text}", file=sys.stderr, flush=True),
)
