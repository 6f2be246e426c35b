"""Box filter cost against width: separable moving sums vs the direct O(width^3) sum.

Prints one line per width with both times and their ratio, on a paper-size grid
(80 x 80 x 320 cells) unless --shape is given. Run: .venv/bin/python bench/box_filter.py
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from coarsedrag import filtering


def timed(fn) -> tuple[float, np.ndarray]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--shape", type=int, nargs=3, default=[80, 80, 320])
    ap.add_argument("--widths", type=int, nargs="+", default=[3, 9, 17])
    args = ap.parse_args()
    field = np.random.default_rng(0).random(tuple(args.shape))
    print(f"# {platform.machine()}, grid {tuple(args.shape)}")
    print(f"{'width':>5} {'moving sums [s]':>16} {'direct [s]':>11} {'ratio':>7} {'max diff':>9}")
    for w in args.widths:
        ours, a = timed(lambda w=w: filtering.box_filter(field, w))
        ref, b = timed(lambda w=w: filtering.box_filter_reference(field, w))
        print(f"{w:5d} {ours:16.3f} {ref:11.3f} {ref / ours:7.0f} {np.abs(a - b).max():9.1e}")


if __name__ == "__main__":
    main()
