"""From per-snapshot binned sums to answers, with uncertainties (method.md section 6).

* **Uncertainty.** Whole snapshots are resampled (a bootstrap over snapshots, each case
  on its own) and every derived number (bin ratios, intercepts, kappa) is recomputed on
  each replicate; the replicates' standard deviation is then inflated by
  ``sqrt(2 tau_int)``, tau_int being the integrated autocorrelation time of the run's
  global force-ratio series (snapshots are correlated in time), and the interval is
  ``estimate +- t_nu sd`` with the Student quantile for the ``n / (2 tau_int) - 1``
  effectively independent snapshots. (A plain or moving-block percentile bootstrap
  covers far less often than it claims with the 10-20 correlated snapshots of a run:
  the coverage test in tests/test_fitting.py measures this.)
* **Extrapolation.** Per phi_f bin, a straight line through the three largest filter
  widths against ``1 / (Delta_f/d_p - 3)``; its intercept is the Delta_f -> infinity value.
* **kappa.** Least squares of ``1 - kappa h(phi_f)`` (Parmentier et al. 2012) to the
  intercepts of the reliable bins: ``kappa = sum h (1 - I) / sum h^2``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import correlations
from .binning import KEYS

EXTRAPOLATION_COLUMNS = [
    "method",
    "direction",
    "n_p",
    "phi_lo",
    "phi_hi",
    "phi_mean",
    "intercept",
    "slope",
    "intercept_lo",
    "intercept_hi",
    "fit_se",
    "widths_dp",
    "reliable",
    "_rows",
]
KAPPA_COLUMNS = [
    "method",
    "direction",
    "n_p",
    "kappa",
    "kappa_lo",
    "kappa_hi",
    "n_bins",
    "phi_max",
    "rms_residual",
]
RATIO_SUMS = ("sum_num", "sum_den", "n_used", "count", "sum_phi", "sum_force", "sum_model_force")


@dataclass
class Stack:
    """Per-snapshot sums of one case (or group): ``values[name]`` has shape (rows, snapshots)."""

    keys: pd.DataFrame
    values: dict[str, np.ndarray]
    case_of_snapshot: np.ndarray  # which case each snapshot column belongs to

    @property
    def n_snapshots(self) -> int:
        return int(self.case_of_snapshot.size)


def stack(tables: Mapping[str, Sequence[pd.DataFrame]]) -> Stack:
    """Align the per-snapshot tables of several cases on their keys (rows) x snapshots (columns)."""
    frames, case_ids = [], []
    for ci, (_, snaps) in enumerate(sorted(tables.items())):
        for t in snaps:
            frames.append(t.set_index(KEYS)[list(RATIO_SUMS)])
            case_ids.append(ci)
    if not frames:
        raise ValueError("no tables to stack")
    index = frames[0].index
    for f in frames[1:]:
        index = index.union(f.index)
    values = {
        name: np.stack([f[name].reindex(index, fill_value=0).to_numpy(float) for f in frames], 1)
        for name in RATIO_SUMS
    }
    keys = index.to_frame(index=False)
    return Stack(keys, values, np.asarray(case_ids))


def integrated_autocorrelation_time(series: np.ndarray) -> float:
    """tau_int = 1/2 + sum of the autocorrelation up to its first non-positive value."""
    x = np.asarray(series, dtype=float)
    n = x.size
    if n < 4 or np.allclose(x, x[0]):
        return 0.5
    x = x - x.mean()
    var = float(np.dot(x, x)) / n
    tau = 0.5
    for lag in range(1, n // 2):
        rho = float(np.dot(x[:-lag], x[lag:])) / (n * var)
        if rho <= 0:
            break
        tau += rho
    return tau


def correlation_time(st: Stack) -> float:
    """Largest integrated autocorrelation time (in snapshots) of the cases' global
    force-ratio series."""
    longest = 0.5
    for c in np.unique(st.case_of_snapshot):
        cols = st.case_of_snapshot == c
        f = st.values["sum_force"][:, cols].sum(0)
        m = st.values["sum_model_force"][:, cols].sum(0)
        with np.errstate(divide="ignore", invalid="ignore"):
            series = np.where(m != 0, f / m, 0.0)
        longest = max(longest, integrated_autocorrelation_time(series))
    return longest


@dataclass(frozen=True)
class Interval:
    """How replicate spreads become intervals: est +- t sd sqrt(2 tau)."""

    tau: float
    n_snapshots: int
    level: float = 0.95

    @property
    def inflation(self) -> float:
        return float(np.sqrt(2.0 * self.tau))

    @property
    def dof(self) -> float:
        return max(1.0, self.n_snapshots / (2.0 * self.tau) - 1.0)

    @property
    def t(self) -> float:
        from scipy import stats

        return float(stats.t.ppf(0.5 + self.level / 2.0, self.dof))

    def bounds(self, estimate: np.ndarray, replicates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) from the estimate and replicates along the last axis."""
        with np.errstate(all="ignore"):
            sd = np.nanstd(replicates, axis=-1, ddof=1)
        half = self.t * self.inflation * sd
        return estimate - half, estimate + half


def bootstrap_weights(st: Stack, n_boot: int, seed: int = 0) -> np.ndarray:
    """(n_boot, snapshots) counts: each replicate resamples each case's snapshots with
    replacement (the time correlation is accounted for by :class:`Interval`)."""
    rng = np.random.default_rng(seed)
    w = np.zeros((n_boot, st.n_snapshots))
    for c in np.unique(st.case_of_snapshot):
        cols = np.flatnonzero(st.case_of_snapshot == c)
        picks = rng.integers(0, cols.size, size=(n_boot, cols.size))
        for r in range(n_boot):
            np.add.at(w[r], cols[picks[r]], 1.0)
    return w


def ratios(st: Stack, weights: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Bin ratio and force ratio for the full data (weights None: shape (rows,)) or for each
    replicate (weights (B, S): shape (rows, B))."""
    w = np.ones(st.n_snapshots) if weights is None else weights.T

    def tot(name: str) -> np.ndarray:
        return st.values[name] @ w

    num, den = tot("sum_num"), tot("sum_den")
    f, m = tot("sum_force"), tot("sum_model_force")
    with np.errstate(divide="ignore", invalid="ignore"):
        return {
            "ratio": np.where(den > 0, num / np.where(den > 0, den, 1), np.nan),
            "force_ratio": np.where(m != 0, f / np.where(m != 0, m, 1), np.nan),
            "n_used": tot("n_used"),
            "phi_mean": np.where(
                tot("count") > 0, tot("sum_phi") / np.maximum(tot("count"), 1), np.nan
            ),
        }


def correction_table(
    st: Stack, *, n_boot: int = 400, level: float = 0.95, min_count: int = 30, seed: int = 0
) -> tuple[pd.DataFrame, np.ndarray]:
    """Per-bin corrections with intervals; also returns the replicate ratios (rows x replicates),
    which the extrapolation and kappa reuse so that all intervals share the replicates."""
    interval = Interval(correlation_time(st), st.n_snapshots, level)
    w = bootstrap_weights(st, n_boot, seed)
    full = ratios(st)
    reps = ratios(st, w)
    ci_lo, ci_hi = interval.bounds(full["ratio"], reps["ratio"])
    out = st.keys.copy()
    out["ratio"] = full["ratio"]
    out["ratio_lo"] = ci_lo
    out["ratio_hi"] = ci_hi
    out["force_ratio"] = full["force_ratio"]
    out["phi_mean"] = full["phi_mean"]
    out["n_used"] = full["n_used"].astype(np.int64)
    out["reliable"] = out["n_used"] >= min_count
    out["tau_int"] = interval.tau
    out["snapshots"] = st.n_snapshots
    return out, reps["ratio"]


def inverse_width(filter_dp: np.ndarray) -> np.ndarray:
    """The paper's abscissa 1 / (Delta_f / d_p - 3)."""
    return 1.0 / (np.asarray(filter_dp, dtype=float) - 3.0)


def interval_of(corr: pd.DataFrame, level: float) -> Interval:
    return Interval(float(corr["tau_int"].iloc[0]), int(corr["snapshots"].iloc[0]), level)


def extrapolate(corr: pd.DataFrame, reps: np.ndarray, level: float = 0.95) -> pd.DataFrame:
    """Delta_f -> infinity intercept per (method, direction, n_p, bin) from the three largest
    widths, with the interval of the intercept (replicates ``reps`` row-aligned with corr)."""
    interval = interval_of(corr, level)
    rows = []
    group_keys = ["method", "direction", "n_p", "phi_lo", "phi_hi"]
    for key, g in corr.groupby(group_keys, sort=True):
        g = g.sort_values("filter_dp")
        if len(g) < 3:
            continue
        g = g.iloc[-3:]
        x = inverse_width(g["filter_dp"].to_numpy())
        y = g["ratio"].to_numpy()
        ok = bool(g["reliable"].all() and np.all(np.isfinite(y)))
        a = np.vstack([np.ones(3), x]).T
        pinv = np.linalg.pinv(a)  # (2, 3)
        coef = pinv @ y if ok else np.array([np.nan, np.nan])
        yb = reps[g.index.to_numpy()]  # (3, B)
        cb = pinv @ yb
        ilo, ihi = interval.bounds(np.asarray(coef[0]), cb[0]) if ok else (np.nan, np.nan)
        resid = y - a @ coef if ok else np.full(3, np.nan)
        dof = 3 - 2  # three widths, two line parameters
        se = float(np.sqrt(np.sum(resid**2) / dof * np.linalg.inv(a.T @ a)[0, 0])) if ok else np.nan
        rows.append(
            dict(zip(group_keys, key, strict=True))
            | {
                "phi_mean": float(g["phi_mean"].mean()),
                "intercept": float(coef[0]),
                "slope": float(coef[1]),
                "intercept_lo": float(ilo),
                "intercept_hi": float(ihi),
                "fit_se": se,
                "widths_dp": ",".join(f"{v:g}" for v in g["filter_dp"]),
                "reliable": ok,
                "_rows": tuple(g.index.to_numpy()),
            }
        )
    return pd.DataFrame(rows, columns=EXTRAPOLATION_COLUMNS)


def fit_kappa(
    ext: pd.DataFrame,
    reps: np.ndarray,
    interval: Interval,
    *,
    phi_max: float = correlations.PHI_MAX_PARMENTIER,
) -> pd.DataFrame:
    """kappa of 1 - kappa h(phi) per (method, direction, n_p) with its interval."""
    rows = []
    if ext.empty:
        return pd.DataFrame(columns=KAPPA_COLUMNS)
    for key, g in ext.groupby(["method", "direction", "n_p"], sort=True):
        g = g[g["reliable"] & (g["phi_mean"] > 0) & (g["phi_mean"] < phi_max)]
        if g.empty:
            continue
        h = correlations.parmentier_h(g["phi_mean"].to_numpy(), phi_max)
        if not np.any(h > 0):
            continue
        kappa = float(np.sum(h * (1 - g["intercept"].to_numpy())) / np.sum(h**2))
        # replicate intercepts: the same pseudo-inverse applied to each replicate
        boots = []
        for _, r in g.iterrows():
            rows_idx = np.asarray(r["_rows"])
            x = inverse_width(np.array([float(v) for v in r["widths_dp"].split(",")]))
            pinv = np.linalg.pinv(np.vstack([np.ones(3), x]).T)
            boots.append((pinv @ reps[rows_idx])[0])
        ib = np.vstack(boots)  # (bins, B)
        good = np.all(np.isfinite(ib), axis=0)
        kb = (h @ (1 - ib[:, good])) / np.sum(h**2)
        klo, khi = interval.bounds(np.asarray(kappa), kb) if kb.size > 1 else (np.nan, np.nan)
        rows.append(
            dict(zip(["method", "direction", "n_p"], key, strict=True))
            | {
                "kappa": kappa,
                "kappa_lo": float(klo),
                "kappa_hi": float(khi),
                "n_bins": int(len(g)),
                "phi_max": phi_max,
                "rms_residual": float(
                    np.sqrt(np.mean((g["intercept"].to_numpy() - (1 - kappa * h)) ** 2))
                ),
            }
        )
    return pd.DataFrame(rows, columns=KAPPA_COLUMNS)
