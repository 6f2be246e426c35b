"""Synthetic binned tables with a known answer: a prescribed H(Delta_f, phi) whose
Delta_f -> infinity limit is 1 - KAPPA h(phi), AR(1)-correlated in time. Used by the
tests of :mod:`coarsedrag.fitting` and by ``bench/interval_coverage.py``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import correlations

KAPPA = 3.1
WIDTHS_DP = [9.0, 15.0, 21.0, 27.0, 33.0, 39.0]
EDGES = np.linspace(0.0, 0.56, 29)


def true_ratio(width_dp, phi):
    """A prescribed H(Delta_f, phi) whose Delta_f -> infinity limit is 1 - KAPPA h(phi)."""
    h = correlations.parmentier_h(phi)
    return 1.0 - KAPPA * h + 0.8 * h / (width_dp - 3.0) * 6.0


def synthetic_tables(seed, snapshots=20, rho=0.5, sigma=0.03):
    rng = np.random.default_rng(seed)
    centres = 0.5 * (EDGES[1:] + EDGES[:-1])
    nb = len(centres)
    noise = np.zeros((snapshots, nb))
    e = rng.standard_normal(nb)
    for s in range(snapshots):  # AR(1) in time: snapshots are correlated
        e = rho * e + np.sqrt(1 - rho**2) * rng.standard_normal(nb)
        noise[s] = sigma * e
    tables = []
    for s in range(snapshots):
        rows = []
        for w in WIDTHS_DP:
            # 200 independent filter volumes per bin (fitting.effective_count)
            n = np.full(nb, 200.0 * (w // 3) ** 3)
            den = n * 1.0
            r = true_ratio(w, centres) + noise[s] + 0.005 * rng.standard_normal(nb)
            rows.append(
                pd.DataFrame(
                    {
                        "method": "eulerian",
                        "direction": "z",
                        "filter_cells": int(w // 3),
                        "filter_dp": w,
                        "n_p": 1,
                        "phi_lo": EDGES[:-1],
                        "phi_hi": EDGES[1:],
                        "count": n.astype(int),
                        "n_used": n.astype(int),
                        "sum_phi": n * centres,
                        "sum_num": den * r,
                        "sum_den": den,
                        "sum_force": den * r,
                        "sum_model_force": den,
                        "sum_ratio": n * r,
                    }
                )
            )
        tables.append(pd.concat(rows, ignore_index=True))
    return {"case": tables}


def write_tables(tables, directory: Path, form: str = "B") -> list[Path]:
    """Write per-snapshot tables as ``directory/000.parquet, ...`` (one Wen & Yu form)."""
    paths = []
    for k, t in enumerate(tables):
        path = Path(directory) / f"{k:03d}.parquet"
        path.parent.mkdir(parents=True, exist_ok=True)
        t.assign(form=form).to_parquet(path)
        paths.append(path)
    return paths
