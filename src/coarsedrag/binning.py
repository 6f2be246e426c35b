"""Binning filtered samples by filtered solid fraction into the additive table.

One row per (method, direction, filter width, n_p, phi bin). Every column but the
keys is a sum, so tables of snapshots, cases and cluster jobs combine by
:func:`combine` (group and add). The rule for awkward samples, stated once:

* ``phi_f < phi_empty`` (no solids under the filter): counted in ``n_empty``, in no
  other sum (the drag law is zero there and the coefficient undefined);
* ``|slip| < min_slip``: counted in ``count`` and ``n_small_slip``, kept in the
  force sums (where it is well defined), left out of ``sum_num``/``sum_den``
  (the coefficient ``force/slip`` is not);
* a sample with ``phi_f`` at or above the last edge goes to the last bin.

Every sample is normalised by Wen & Yu in both forms (key ``form``: ``A``, the paper's
eps^-1.65; ``B``, OpenFOAM's eps^-2.65): one set of rows each, the numerator sums equal.
``sum_ratio`` is the sum of the per-sample ratios (the authors' mean-of-ratios estimator).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pandas as pd

from .coarsening import Samples

KEYS = ["method", "form", "direction", "filter_cells", "filter_dp", "n_p", "phi_lo", "phi_hi"]
SUMS = [
    "count",
    "n_used",
    "n_small_slip",
    "n_empty",
    "sum_phi",
    "sum_num",
    "sum_den",
    "sum_num2",
    "sum_den2",
    "sum_numden",
    "sum_force",
    "sum_model_force",
    "sum_force2",
    "sum_model_force2",
    "sum_force_model",
    "sum_ratio",
]
PHI_EMPTY = 1e-10


def bin_edges(width: float, top: float) -> np.ndarray:
    n = int(round(top / width))
    return np.linspace(0.0, n * width, n + 1)


#: the keys of a two-marker table: the second marker's bin besides phi's
KEYS2 = [*KEYS, "m2_lo", "m2_hi"]


def bin_samples(
    samples: Samples,
    edges: np.ndarray,
    cell_dp: float,
    min_slip: float = 1e-6,
    *,
    marker: dict[str, np.ndarray] | None = None,
    marker_edges: np.ndarray | None = None,
) -> pd.DataFrame:
    """The additive table of one method and width (all directions in ``samples``).

    With ``marker`` (per direction, one value per sample) and ``marker_edges``, a two-marker
    table: every phi bin split by the marker's bins (keys ``m2_lo``, ``m2_hi``; values at or
    above the last edge go to the last bin, below the first to the first). Summed over the
    marker bins it is the one-marker table (tested)."""
    nb = len(edges) - 1
    phi = samples.phi_f
    empty = phi < PHI_EMPTY
    b_phi = np.clip(np.searchsorted(edges, phi, side="right") - 1, 0, nb - 1)
    nm = 1 if marker is None else len(marker_edges) - 1  # type: ignore[arg-type]
    rows = []
    for form, beta_model in samples.beta_model.items():
        for d, force in samples.force.items():
            slip = samples.slip[d]
            b = b_phi
            if marker is not None:
                bm = np.searchsorted(marker_edges, marker[d], side="right") - 1  # type: ignore[arg-type]
                b = b_phi * nm + np.clip(bm, 0, nm - 1)
            model_force = beta_model * slip
            small = (np.abs(slip) < min_slip) & ~empty
            used = ~empty & ~small
            with np.errstate(divide="ignore", invalid="ignore"):
                num = np.where(used, force / np.where(used, slip, 1.0), 0.0)
                ratio = np.where(used, num / np.where(used, beta_model, 1.0), 0.0)
            den = np.where(used, beta_model, 0.0)
            live = ~empty
            f = np.where(live, force, 0.0)
            mf = np.where(live, model_force, 0.0)

            def s(values: np.ndarray, bins: np.ndarray = b) -> np.ndarray:
                return np.bincount(bins, weights=values, minlength=nb * nm)

            table = {
                "count": s(live.astype(float)),
                "n_used": s(used.astype(float)),
                "n_small_slip": s(small.astype(float)),
                "n_empty": s(empty.astype(float)),
                "sum_phi": s(np.where(live, phi, 0.0)),
                "sum_num": s(num),
                "sum_den": s(den),
                "sum_num2": s(num * num),
                "sum_den2": s(den * den),
                "sum_numden": s(num * den),
                "sum_force": s(f),
                "sum_model_force": s(mf),
                "sum_force2": s(f * f),
                "sum_model_force2": s(mf * mf),
                "sum_force_model": s(f * mf),
                "sum_ratio": s(ratio),
            }
            frame = _with_keys(
                pd.DataFrame(table),
                method=samples.method,
                form=form,
                direction=d,
                filter_cells=samples.filter_cells,
                cell_dp=cell_dp,
                n_p=samples.n_p,
                edges=edges,
                repeat=nm,
            )
            if marker is not None:
                frame.insert(len(KEYS), "m2_lo", np.tile(marker_edges[:-1], nb))  # type: ignore[index]
                frame.insert(len(KEYS) + 1, "m2_hi", np.tile(marker_edges[1:], nb))  # type: ignore[index]
            rows.append(frame)
    out = pd.concat(rows, ignore_index=True)
    for c in ("count", "n_used", "n_small_slip", "n_empty"):
        out[c] = out[c].round().astype(np.int64)
    return out


def combine(tables: Iterable[pd.DataFrame]) -> pd.DataFrame:
    """Add binned tables (snapshots, cases, jobs) row by row."""
    frames = [t for t in tables]
    if not frames:
        raise ValueError("no tables to combine")
    all_rows = pd.concat(frames, ignore_index=True)
    return all_rows.groupby(KEYS, as_index=False, sort=True)[SUMS].sum()


def corrections(table: pd.DataFrame, min_count: int = 1) -> pd.DataFrame:
    """Normalised corrections of each bin without intervals (``fitting`` adds those):
    ``ratio`` = ``force_ratio`` = sum_force / sum_model_force (the primary estimator),
    ``coefficient_ratio`` = sum_num / sum_den (the paper's), ``mean_ratio`` = sum_ratio /
    n_used (the authors'); none where no sample's slip is above ``min_slip`` (the force ratio
    of such a bin divides by ~0 too). ``reliable`` here is the raw count rule (``n_used >=
    min_count``, for a quick look at one table); the analysis uses the effective count of
    independent filter volumes instead (``fitting.effective_count``)."""
    out = table.copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        out["coefficient_ratio"] = np.where(
            out["sum_den"] > 0, out["sum_num"] / out["sum_den"], np.nan
        )
        out["force_ratio"] = np.where(
            (out["sum_model_force"] != 0) & (out["n_used"] > 0),
            out["sum_force"] / out["sum_model_force"],
            np.nan,
        )
        out["mean_ratio"] = np.where(out["n_used"] > 0, out["sum_ratio"] / out["n_used"], np.nan)
        out["ratio"] = out["force_ratio"]
        out["phi_mean"] = np.where(out["count"] > 0, out["sum_phi"] / out["count"], np.nan)
    out["reliable"] = out["n_used"] >= min_count
    return out


def _with_keys(
    frame: pd.DataFrame,
    *,
    method: str,
    form: str,
    direction: str,
    filter_cells: int,
    cell_dp: float,
    n_p: int,
    edges: np.ndarray,
    repeat: int = 1,
) -> pd.DataFrame:
    keys = pd.DataFrame(
        {
            "method": method,
            "form": form,
            "direction": direction,
            "filter_cells": filter_cells,
            "filter_dp": filter_cells * cell_dp,
            "n_p": n_p,
            "phi_lo": np.repeat(edges[:-1], repeat),
            "phi_hi": np.repeat(edges[1:], repeat),
        }
    )
    return pd.concat([keys, frame.reset_index(drop=True)], axis=1)


def table_from_sums(
    sums: np.ndarray,
    *,
    method: str,
    direction: str,
    filter_cells: int,
    cell_dp: float,
    n_p: int,
    edges: np.ndarray,
    form: str,
) -> pd.DataFrame:
    """The additive table from per-bin sums (nb, len(SUMS)) in the order of ``SUMS``."""
    frame = pd.DataFrame(np.asarray(sums, dtype=np.float64), columns=SUMS)
    for c in ("count", "n_used", "n_small_slip", "n_empty"):
        frame[c] = frame[c].round().astype(np.int64)
    return _with_keys(
        frame,
        method=method,
        form=form,
        direction=direction,
        filter_cells=filter_cells,
        cell_dp=cell_dp,
        n_p=n_p,
        edges=edges,
    )
