"""A second marker beside phi_f: the dimensionless filtered slip |w~_z| / v_t, or the
filtered phi variance <phi'^2> = <phi^2>_G - phi_f^2.

The paper bins the correction by phi_f alone; the authors' later post-processing
(``aliozel/coarseningFoam``, ``JointH_VelSlip_*``) bins it jointly by phi_f and the filtered
slip, and names the sub-filter phi variance as the other candidate. Here the joint table
is the additive table of :mod:`coarsedrag.binning` with a second key (``m2_lo``,
``m2_hi``): snapshots, cases and jobs still combine by summation, and summed over the
marker's bins it is the one-marker table exactly.

How much of the one-marker correction's scatter the slip explains is measured with the
force-ratio estimator's own residual, from the sums alone: in a bin with correction H,
R = sum (F - H M)^2 = sum F^2 - 2 H sum F M + H^2 sum M^2 (F the resolved force, M the
model force beta_WY w~ of each sample); ``explained = 1 - R_2D / R_1D`` summed over the
phi bins (0: the slip tells nothing beyond phi_f; 1: it accounts for all the scatter).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .binning import KEYS, KEYS2, SUMS, bin_samples
from .coarsening import Samples

#: the default slip bins, in units of v_t (Stokes, tau_p g)
SLIP_EDGES = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, np.inf])
#: the default bins of the filtered phi variance (dimensionless). Counting noise alone gives
#: it a floor: white noise of grid variance s2 = phi_f V_p / V_cell (Poisson) leaves
#: s2 (1 - 1/w^3) inside a box of w cells, ~1.9e-3 at phi_f = 0.1 with 3 d_p cells, w = 3;
#: the marker is the authors' raw one, floor included (see ``noise_floor``)
PHI_VARIANCE_EDGES = np.array([0.0, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, np.inf])
#: the second markers, their default bins and what they are
MARKERS: dict[str, tuple[np.ndarray, str]] = {
    "slip": (SLIP_EDGES, "|w~_z| / v_t (v_t = tau_p g)"),
    "phi_variance": (PHI_VARIANCE_EDGES, "<phi'^2> = <phi^2>_G - phi_f^2 (box filter)"),
}


def phi_variance(phi: np.ndarray, width: int) -> np.ndarray:
    """The filtered phi variance <phi^2>_G - <phi>_G^2 on the grid (box filter of ``width``
    cells, periodic), clipped at 0 against round-off."""
    from .filtering import box_filter

    return np.maximum(box_filter(phi * phi, width) - box_filter(phi, width) ** 2, 0.0)


def noise_floor(phi_f: np.ndarray, particle_volume: float, cell_volume: float, width: int):
    """The filtered phi variance of a random (Poisson) suspension at ``phi_f``: counting noise
    of grid variance phi_f V_p / V_cell, of which a box of ``width`` cells keeps 1 - 1/w^3."""
    return np.asarray(phi_f) * particle_volume / cell_volume * (1.0 - 1.0 / width**3)


def variance_marker(samples: Samples, values: np.ndarray) -> dict[str, np.ndarray]:
    """The same phi-variance value for every direction of ``samples`` (one per sample)."""
    values = np.asarray(values, dtype=float).ravel()
    if values.shape != samples.phi_f.shape:
        raise ValueError(f"{values.size} phi-variance values for {samples.phi_f.size} samples")
    return {d: values for d in samples.slip}


def slip_marker(samples: Samples, v_t: float) -> dict[str, np.ndarray]:
    """|w~_d| / v_t per direction."""
    return {d: np.abs(w) / v_t for d, w in samples.slip.items()}


def joint_table(
    samples: Samples,
    phi_edges: np.ndarray,
    v_t: float,
    cell_dp: float,
    *,
    slip_edges: np.ndarray = SLIP_EDGES,
    min_slip: float = 1e-6,
    marker: dict[str, np.ndarray] | None = None,
) -> pd.DataFrame:
    """The additive (phi_f, |w~|/v_t) table of one method and width; with ``marker`` (per
    direction, e.g. :func:`variance_marker`) binned by ``slip_edges``, that marker's table."""
    return bin_samples(
        samples,
        phi_edges,
        cell_dp,
        min_slip,
        marker=slip_marker(samples, v_t) if marker is None else marker,
        marker_edges=np.asarray(slip_edges, dtype=float),
    )


def combine(tables: list[pd.DataFrame]) -> pd.DataFrame:
    """Add two-marker tables (snapshots, cases) row by row."""
    rows = pd.concat(tables, ignore_index=True)
    return rows.groupby(KEYS2, as_index=False, sort=True)[SUMS].sum()


def collapse(table: pd.DataFrame) -> pd.DataFrame:
    """Sum over the second marker: the one-marker table."""
    return table.groupby(KEYS, as_index=False, sort=True)[SUMS].sum()


def _residual(t: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """Per row: the force ratio H and the residual sum (F - H M)^2."""
    m2 = t["sum_model_force2"].to_numpy(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(m2 > 0, t["sum_force"] / t["sum_model_force"], np.nan)
    r = t["sum_force2"] - 2 * h * t["sum_force_model"] + h**2 * m2
    return h, np.where(np.isfinite(r), r, 0.0)


def corrections(table: pd.DataFrame) -> pd.DataFrame:
    """The correction sum F / sum M (1 - H) per (phi_f, slip) bin, with its count and mean
    phi_f."""
    out = table.copy()
    out["ratio"], _ = _residual(table)
    out.loc[out["n_used"] == 0, "ratio"] = np.nan
    with np.errstate(divide="ignore", invalid="ignore"):
        out["phi_mean"] = np.where(out["count"] > 0, out["sum_phi"] / out["count"], np.nan)
    return out


def explained(table: pd.DataFrame) -> pd.DataFrame:
    """Per (method, form, direction, width, n_p): the share of the one-marker residual
    scatter the second marker explains, 1 - R_2D / R_1D."""
    one = collapse(table)
    _, r1 = _residual(one)
    _, r2 = _residual(table)
    group = ["method", "form", "direction", "filter_cells", "filter_dp", "n_p"]
    a = one.assign(_r=r1).groupby(group)["_r"].sum()
    b = table.assign(_r=r2).groupby(group)["_r"].sum()
    out = pd.DataFrame({"residual_1d": a, "residual_2d": b}).reset_index()
    with np.errstate(divide="ignore", invalid="ignore"):
        out["explained"] = np.where(
            out["residual_1d"] > 0, 1 - out["residual_2d"] / out["residual_1d"], np.nan
        )
    return out
