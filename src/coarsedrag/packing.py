"""Initial particle positions in a fully periodic box, without overlaps.

:func:`random_packing` is random sequential addition in batches, checked with a
periodic k-d tree: uniform up to the faces (the periodic images are checked, so there
is no thinner outer layer), exact count, reproducible from a seed. It is fast up to
<phi> ~ 0.3 (the random sequential addition limit is ~0.38).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree


class PackingError(RuntimeError):
    pass


def random_packing(
    n: int,
    lengths: tuple[float, float, float],
    d_p: float,
    seed: int = 0,
    *,
    gap: float = 1e-3,
    max_rounds: int = 2000,
) -> NDArray[np.float64]:
    """``n`` non-overlapping spheres of diameter ``d_p`` in the periodic box ``lengths``.

    Centres are at least ``d_p (1 + gap)`` apart under periodic distances.
    """
    box = np.asarray(lengths, dtype=np.float64)
    rng = np.random.default_rng(seed)
    dmin = d_p * (1.0 + gap)
    placed = np.empty((0, 3))
    for _ in range(max_rounds):
        need = n - len(placed)
        if need == 0:
            return placed
        cand = rng.random((max(2 * need, 64), 3)) * box
        if len(placed):
            tree = cKDTree(placed, boxsize=box)
            dist, _ = tree.query(cand, k=1, distance_upper_bound=dmin)
            cand = cand[~np.isfinite(dist)]
        if len(cand) == 0:
            continue
        # resolve overlaps among the candidates: keep greedily in order
        ctree = cKDTree(cand, boxsize=box)
        pairs = ctree.query_pairs(dmin, output_type="ndarray")
        keep = np.ones(len(cand), dtype=bool)
        if len(pairs):
            pairs = pairs[np.argsort(pairs[:, 1], kind="stable")]
            for i, j in pairs:
                if keep[i] and keep[j]:
                    keep[j] = False
        cand = cand[keep][:need]
        placed = np.vstack([placed, cand])
    raise PackingError(
        f"could place only {len(placed)} of {n} particles of {d_p} m in {tuple(box)} m "
        f"after {max_rounds} rounds; <phi> is too close to the random packing limit"
    )


def min_periodic_distance(x: NDArray[np.float64], lengths: tuple[float, float, float]) -> float:
    """Smallest centre-to-centre distance under periodic wrap."""
    tree = cKDTree(np.mod(x, lengths), boxsize=np.asarray(lengths, dtype=np.float64))
    dist, _ = tree.query(np.mod(x, lengths), k=2)
    return float(dist[:, 1].min())
