"""From per-snapshot binned sums to answers, with uncertainties (method.md section 6).

* **Uncertainty.** Whole snapshots are resampled (a bootstrap over snapshots, each case
  on its own) and every derived number (bin ratios, intercepts, kappa) is recomputed on
  each replicate; the replicates' standard deviation is then inflated by
  ``sqrt(2 tau_int)``, tau_int being the integrated autocorrelation time of the run's
  global force-ratio series (snapshots are correlated in time), and the interval is
  ``estimate +- t_nu sd`` with the Student quantile for the ``n / (2 tau_int) - 1``
  effectively independent snapshots. tau_int is measured per bin (never below the
  global one); with fewer than 4 snapshots a case has no measurable correlation time,
  which ``tau_measured`` says; below 2 degrees of freedom no interval is quoted.
* **Extrapolation.** Per phi_f bin, a straight line through the three largest filter
  widths against ``1 / (Delta_f/d_p - 3)``; its intercept is the Delta_f -> infinity value.
* **kappa.** Weighted least squares of ``1 - kappa h(phi_f)`` (Parmentier et al. 2012) to
  the intercepts of the reliable bins, each weighted by its inverse variance:
  ``kappa = sum w h (1 - I) / sum w h^2``; the unweighted fit is kept as a sensitivity.
* **Estimators.** ``force_ratio`` (sum F / sum beta_WY w~, primary: defined where a
  sample's filtered slip changes sign), ``coefficient_ratio`` (sum (F/w~) / sum beta_WY,
  the paper's) and ``mean_ratio`` (mean of per-sample ratios, the authors' code).
* **Reliability.** A bin is reliable when its samples fill at least ``min_count``
  independent filter volumes (:func:`effective_count`), not by its raw sample count:
  neighbouring cells of one filter are the same filter box shifted by a cell; and when its
  value is determined: an interval no wider than ``max_width`` times the value (a bin with
  no interval, too few independent snapshots for one, is judged by its count alone). A
  force ratio whose model force sums to about zero (packed cells whose slip changes sign, a
  parcel filter at one cell) has a hundred samples or more and an interval across the axis.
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
    "form",
    "direction",
    "n_p",
    "phi_lo",
    "phi_hi",
    "phi_mean",
    "intercept",
    "slope",
    "intercept_lo",
    "intercept_hi",
    "intercept_sd",
    "tau_int",
    "widths_dp",
    "reliable",
    "_rows",
]
KAPPA_COLUMNS = [
    "method",
    "form",
    "direction",
    "n_p",
    "kappa",
    "kappa_lo",
    "kappa_hi",
    "kappa_unweighted",
    "weighting",
    "n_bins",
    "phi_max",
    "rms_residual",
]
RATIO_SUMS = (
    "sum_num",
    "sum_den",
    "n_used",
    "count",
    "sum_phi",
    "sum_force",
    "sum_model_force",
    "sum_ratio",
)
ESTIMATORS = ("force_ratio", "coefficient_ratio", "mean_ratio")
MIN_SNAPSHOTS_FOR_TAU = 4  # fewer: no correlation time can be measured (said so, not hidden)
MIN_DOF = 2.0  # no interval is quoted with fewer effective degrees of freedom


@dataclass
class Stack:
    """Per-snapshot sums of one case (or group): ``values[name]`` has shape (rows, snapshots)."""

    keys: pd.DataFrame
    values: dict[str, np.ndarray]
    case_of_snapshot: np.ndarray  # which case each snapshot column belongs to

    @property
    def n_snapshots(self) -> int:
        return int(self.case_of_snapshot.size)


def stack(tables: Mapping[str, Sequence[pd.DataFrame]], keys: Sequence[str] = KEYS) -> Stack:
    """Align the per-snapshot tables of several cases on their keys (rows) x snapshots
    (columns); ``keys``: ``binning.KEYS2`` for two-marker tables."""
    frames, case_ids = [], []
    for ci, (_, snaps) in enumerate(sorted(tables.items())):
        for t in snaps:
            t = t.copy()
            if "form" not in t:
                t["form"] = "A"
            for name in RATIO_SUMS:
                if name not in t:
                    t[name] = 0.0
            frames.append(t.set_index(list(keys))[list(RATIO_SUMS)])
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
    """Largest integrated autocorrelation time (in snapshots) of the cases' box-wide force-ratio
    series, one series per (method, form) (their forces have different units: N/m^3 per cell,
    N per particle, so they are never summed together)."""
    longest = 0.5
    groups = (
        st.keys.groupby(["method", "form"]).indices
        if "form" in st.keys
        else {"all": np.arange(len(st.keys))}
    )
    for rows in groups.values():
        for c in np.unique(st.case_of_snapshot):
            cols = st.case_of_snapshot == c
            f = st.values["sum_force"][rows][:, cols].sum(0)
            m = st.values["sum_model_force"][rows][:, cols].sum(0)
            with np.errstate(divide="ignore", invalid="ignore"):
                series = np.where(m != 0, f / m, 0.0)
            longest = max(longest, integrated_autocorrelation_time(series))
    return longest


def row_correlation_times(st: Stack, estimator: str = "force_ratio") -> np.ndarray:
    """Per row (bin), the largest over cases of the integrated autocorrelation time of the
    row's per-snapshot estimator series, never below the global one (:func:`correlation_time`):
    a bin inside clusters can stay correlated longer than the box-wide force balance."""
    floor = correlation_time(st)
    per = ratios_per_snapshot(st, estimator)  # (rows, snapshots)
    tau = np.full(per.shape[0], floor)
    for c in np.unique(st.case_of_snapshot):
        cols = np.flatnonzero(st.case_of_snapshot == c)
        if cols.size < MIN_SNAPSHOTS_FOR_TAU:
            continue
        for r in range(per.shape[0]):
            series = per[r, cols]
            series = series[np.isfinite(series)]
            if series.size >= MIN_SNAPSHOTS_FOR_TAU:
                tau[r] = max(tau[r], integrated_autocorrelation_time(series))
    return tau


def tau_measured(st: Stack) -> bool:
    """Whether every case has enough snapshots for a correlation time to be measured."""
    counts = np.bincount(st.case_of_snapshot)
    return bool(np.all(counts[counts > 0] >= MIN_SNAPSHOTS_FOR_TAU))


@dataclass(frozen=True)
class Interval:
    """How replicate spreads become intervals: est +- t sd sqrt(2 tau), Student t with
    n / (2 tau) - 1 effective degrees of freedom; below ``MIN_DOF`` no interval (NaN).
    ``tau`` may be one value or one per row."""

    tau: float | np.ndarray
    n_snapshots: int
    level: float = 0.95

    @property
    def inflation(self) -> np.ndarray:
        return np.sqrt(2.0 * np.asarray(self.tau, dtype=float))

    @property
    def dof(self) -> np.ndarray:
        return self.n_snapshots / (2.0 * np.asarray(self.tau, dtype=float)) - 1.0

    @property
    def t(self) -> np.ndarray:
        from scipy import stats

        dof = self.dof
        return np.where(
            dof >= MIN_DOF, stats.t.ppf(0.5 + self.level / 2.0, np.maximum(dof, MIN_DOF)), np.nan
        )

    def sd(self, replicates: np.ndarray) -> np.ndarray:
        """The inflated standard deviation of the replicates along the last axis (NaN where
        fewer than two replicates are finite: no spread, no interval)."""
        import warnings

        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # "Degrees of freedom <= 0"
            return self.inflation * np.nanstd(replicates, axis=-1, ddof=1)

    def bounds(self, estimate: np.ndarray, replicates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) from the estimate and replicates along the last axis."""
        half = self.t * self.sd(replicates)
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
    used = tot("n_used")
    with np.errstate(divide="ignore", invalid="ignore"):
        return {
            "coefficient_ratio": np.where(den > 0, num / np.where(den > 0, den, 1), np.nan),
            "force_ratio": np.where((m != 0) & (used > 0), f / np.where(m != 0, m, 1), np.nan),
            "mean_ratio": np.where(used > 0, tot("sum_ratio") / np.maximum(used, 1), np.nan),
            "n_used": used,
            "count": tot("count"),
            "phi_mean": np.where(
                tot("count") > 0, tot("sum_phi") / np.maximum(tot("count"), 1), np.nan
            ),
        }


def ratios_per_snapshot(st: Stack, estimator: str = "force_ratio") -> np.ndarray:
    """(rows, snapshots): each snapshot's own bin value."""
    return ratios(st, np.eye(st.n_snapshots))[estimator]


def effective_count(keys: pd.DataFrame, count: np.ndarray, phi_mean: np.ndarray) -> np.ndarray:
    """A bin's samples as a number of independent filter volumes: cells / width^3 for the
    Eulerian method; for particle samples the cells their solids fill, count V_p /
    (phi_f V_cell), / width^3."""
    w3 = keys["filter_cells"].to_numpy(float) ** 3
    cell_dp = keys["filter_dp"].to_numpy(float) / keys["filter_cells"].to_numpy(float)
    cells = np.asarray(count, dtype=float)
    particles = keys["method"].to_numpy() != "eulerian"
    with np.errstate(divide="ignore", invalid="ignore"):
        per_cell = np.where(phi_mean > 0, phi_mean * cell_dp**3 / (np.pi / 6.0), np.inf)
    cells = np.where(particles, cells / per_cell, cells)
    return cells / w3


def determined(ratio, lo, hi, max_width: float = 1.0) -> np.ndarray:
    """Whether a bin's value is pinned down by its samples: an interval no wider than
    ``max_width`` times |value|. A bin without an interval (too few independent snapshots
    for one: :class:`Interval`) is not judged by this (True): its count alone decides, and
    its figures draw it without a bar."""
    r, lo, hi = (np.asarray(v, dtype=float) for v in (ratio, lo, hi))
    none = ~(np.isfinite(lo) & np.isfinite(hi))
    with np.errstate(invalid="ignore"):
        return none | (hi - lo <= max_width * np.abs(r))


def correction_table(
    st: Stack,
    *,
    n_boot: int = 400,
    level: float = 0.95,
    min_count: int = 30,
    seed: int = 0,
    estimator: str = "force_ratio",
    max_width: float = 1.0,
) -> tuple[pd.DataFrame, np.ndarray]:
    """Per-bin corrections with intervals; ``ratio`` is the ``estimator``'s value (the others
    are kept as columns for the sensitivity); ``reliable``: an effective count (independent
    filter volumes, :func:`effective_count`) of at least ``min_count`` and a ``determined``
    value (an interval no wider than ``max_width`` times |ratio|). Also returns the
    replicate ratios (rows x replicates), which the extrapolation and kappa reuse so that
    all intervals share the replicates."""
    if estimator not in ESTIMATORS:
        raise ValueError(f"estimator {estimator!r}: one of {', '.join(ESTIMATORS)}")
    tau = row_correlation_times(st, estimator)
    interval = Interval(tau, st.n_snapshots, level)
    w = bootstrap_weights(st, n_boot, seed)
    full = ratios(st)
    reps = ratios(st, w)
    ci_lo, ci_hi = interval.bounds(full[estimator], reps[estimator])
    out = st.keys.copy()
    out["ratio"] = full[estimator]
    out["ratio_lo"] = ci_lo
    out["ratio_hi"] = ci_hi
    for name in ESTIMATORS:
        out[name] = full[name]
    out["phi_mean"] = full["phi_mean"]
    out["n_used"] = full["n_used"].astype(np.int64)
    out["n_effective"] = effective_count(st.keys, full["count"], full["phi_mean"])
    out["determined"] = determined(out["ratio"], out["ratio_lo"], out["ratio_hi"], max_width)
    out["reliable"] = (out["n_effective"] >= min_count) & out["determined"]
    out["tau_int"] = tau
    out["tau_measured"] = tau_measured(st)
    out["snapshots"] = st.n_snapshots
    out["estimator"] = estimator
    return out, reps[estimator]


def inverse_width(filter_dp: np.ndarray) -> np.ndarray:
    """The paper's abscissa 1 / (Delta_f / d_p - 3)."""
    return 1.0 / (np.asarray(filter_dp, dtype=float) - 3.0)


def coarsening(g: pd.DataFrame) -> pd.DataFrame:
    """The rows of a correction table that coarsen: wider than 3 d_p (the abscissa
    1/(Delta_f/d_p - 3) is infinite at 3 d_p) and wider than one cell (a one-cell filter is the
    grid itself, its correction 1 by construction: on a grid coarser than 3 d_p it is wider
    than 3 d_p, but it is no coarsening and must not enter the Delta_f -> infinity line)."""
    keep = g["filter_dp"] > 3.0 + 1e-9
    if "filter_cells" in g:
        keep &= g["filter_cells"] > 1
    return g[keep]


def interval_of(corr: pd.DataFrame, level: float, rows=None) -> Interval:
    """The interval rule of ``rows`` of ``corr`` (all rows: the largest correlation time)."""
    tau = corr["tau_int"] if rows is None else corr.loc[list(rows), "tau_int"]
    return Interval(float(np.max(tau)), int(corr["snapshots"].iloc[0]), level)


def extrapolate(corr: pd.DataFrame, reps: np.ndarray, level: float = 0.95) -> pd.DataFrame:
    """Delta_f -> infinity intercept per (method, form, direction, n_p, bin) from the three
    largest widths, with the interval of the intercept (replicates ``reps`` row-aligned with
    corr; the correlation time the largest of the three rows'). No standard error of the
    line itself is quoted: three points and two parameters leave one degree of freedom."""
    rows = []
    group_keys = ["method", "form", "direction", "n_p", "phi_lo", "phi_hi"]
    if "form" not in corr:
        corr = corr.assign(form="A")
    for key, g in corr.groupby(group_keys, sort=True):
        g = coarsening(g).sort_values("filter_dp")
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
        interval = interval_of(corr, level, g.index)
        ilo, ihi = interval.bounds(np.asarray(coef[0]), cb[0]) if ok else (np.nan, np.nan)
        sd = float(interval.sd(cb[0])) if ok else np.nan
        rows.append(
            dict(zip(group_keys, key, strict=True))
            | {
                "phi_mean": float(g["phi_mean"].mean()),
                "intercept": float(coef[0]),
                "slope": float(coef[1]),
                "intercept_lo": float(ilo),
                "intercept_hi": float(ihi),
                "intercept_sd": sd,
                "tau_int": float(interval.tau),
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
    """kappa of 1 - kappa h(phi) per (method, form, direction, n_p) with its interval.

    The primary ``kappa`` weights each bin's intercept by its inverse variance (the
    replicate intercepts' inflated spread): kappa = sum w h (1 - I) / sum w h^2;
    ``kappa_unweighted`` (w = 1) is the sensitivity. Both replicate sets use the same
    weights, so the interval is that of the weighted estimator."""
    rows = []
    if ext.empty:
        return pd.DataFrame(columns=KAPPA_COLUMNS)
    if "form" not in ext:
        ext = ext.assign(form="A")
    for key, g in ext.groupby(["method", "form", "direction", "n_p"], sort=True):
        g = g[g["reliable"] & (g["phi_mean"] > 0) & (g["phi_mean"] < phi_max)]
        if g.empty:
            continue
        h = correlations.parmentier_h(g["phi_mean"].to_numpy(), phi_max)
        if not np.any(h > 0):
            continue
        intercepts = g["intercept"].to_numpy()
        # replicate intercepts: the same pseudo-inverse applied to each replicate
        boots = []
        for _, r in g.iterrows():
            rows_idx = np.asarray(r["_rows"])
            x = inverse_width(np.array([float(v) for v in r["widths_dp"].split(",")]))
            pinv = np.linalg.pinv(np.vstack([np.ones(3), x]).T)
            boots.append((pinv @ reps[rows_idx])[0])
        ib = np.vstack(boots)  # (bins, B)
        good = np.all(np.isfinite(ib), axis=0)
        var = g["intercept_sd"].to_numpy(float) ** 2 if "intercept_sd" in g else np.ones(len(g))
        weighted = bool(np.all(np.isfinite(var)) and np.all(var > 0))
        w = 1.0 / var if weighted else np.ones(len(g))
        kappa = float(np.sum(w * h * (1 - intercepts)) / np.sum(w * h**2))
        kappa_plain = float(np.sum(h * (1 - intercepts)) / np.sum(h**2))
        kb = ((w * h) @ (1 - ib[:, good])) / np.sum(w * h**2)
        if "tau_int" in g:  # the correlation time of the bins in this fit, not of every row
            interval = Interval(float(g["tau_int"].max()), interval.n_snapshots, interval.level)
        klo, khi = interval.bounds(np.asarray(kappa), kb) if kb.size > 1 else (np.nan, np.nan)
        rows.append(
            dict(zip(["method", "form", "direction", "n_p"], key, strict=True))
            | {
                "kappa": kappa,
                "kappa_lo": float(klo),
                "kappa_hi": float(khi),
                "kappa_unweighted": kappa_plain,
                "weighting": "inverse variance" if weighted else "none (no variance)",
                "n_bins": int(len(g)),
                "phi_max": phi_max,
                "rms_residual": float(np.sqrt(np.mean((intercepts - (1 - kappa * h)) ** 2))),
            }
        )
    return pd.DataFrame(rows, columns=KAPPA_COLUMNS)
