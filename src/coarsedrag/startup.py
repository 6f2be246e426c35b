"""When does the start-up transient end? Told over realizations, not within one run.

A single run cannot tell a slow stationary fluctuation of its slip from a start-up that has
not ended (the case check's steadiness test flags both): its window is one stretch of one
trajectory. Realizations of one case started from different packings (``solver.seed``) can:
each is a copy of the same start-up, so their mean at a given time follows the start-up's
own course, and once it has ended that mean stays within its noise (the spread between runs
/ sqrt(n)) of one level.

* **Per time.** Every time directory a run kept with its particles (the warm-up's restart
  chunks and the snapshots) gives the domain-mean slip over Wen & Yu's at <phi> and the std
  of phi after a 5-cell box filter over its Poisson value (:func:`structure.heterogeneity`,
  the case check's own measures). Times are put on a grid of the snapshot spacing (those
  further than ``GRID_TOLERANCE`` of a spacing from it are left out) and averaged over the
  runs that have them, with the standard error sd / sqrt(n).
* **Per window.** Each run's straight-line change over the window, relative to the
  ensemble's level there; their mean, its standard error over the runs (independent, so it
  holds however slowly each run fluctuates) and Student's t with n - 1 degrees of freedom.
  p < ``LEVEL``: the ensemble drifts there, the start-up has not ended. Consecutive windows'
  levels are compared paired over the runs.

``coarsedrag startup RUNDIR...`` prints both for the user's own runs; ``bench/startup_transient.py``
uses the same functions on the committed realizations.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

LEVEL = 0.05  # a drift whose two-sided p-value is below this: the ensemble drifts
GRID_TOLERANCE = 0.05  # a time this far (in spacings) from the grid is left out
QUANTITIES = {"slip": "slip / Wen & Yu", "std5": "std phi 5 cells / Poisson"}
# what must agree for runs to be realizations of one case (the packing may differ)
SAME_CASE_KEYS = (
    "application",
    "d_p",
    "phi",
    "shape",
    "lengths",
    "material",
    "dt",
    "snapshot_times",
    "interpolation",
    "drive_correction",
    "max_courant",
)
# ... and the solver's own dictionaries (the particle-phase models; the packing, in
# kinematicCloudPositions, is what differs)
SAME_CASE_FILES = (
    "constant/kinematicCloudProperties",
    "constant/transportProperties",
    "constant/g",
)


def read_run(
    rundir: Path, tau_p: float, progress: Callable[[str], None] | None = None
) -> pd.DataFrame:
    """One row per kept time directory with particles (t = 0 left out: the packing):
    t_over_tau, slip (over Wen & Yu's at <phi>), std5 (5-cell filtered phi std / Poisson)."""
    from . import structure
    from .readers import openfoam

    rows = []
    times = [
        t for t, d in openfoam.time_directories(rundir) if t > 0 and (d / "lagrangian").is_dir()
    ]
    for i, t in enumerate(times, 1):
        h = structure.heterogeneity(openfoam.read_snapshot(rundir, t, check_mesh=False))
        # NaN where the box is narrower than 5 cells
        std5 = next((f["ratio"] for f in h["filtered"] if f["width"] == 5), float("nan"))
        rows.append({"t_over_tau": t / tau_p, "slip": h["slip_over_wen_yu"], "std5": std5})
        if progress is not None:
            progress(f"{rundir}: {i} of {len(times)} time directories read (t = {t:.6g} s)")
    return pd.DataFrame(rows, columns=["t_over_tau", "slip", "std5"])


def on_grid(table: pd.DataFrame, spacing: float, origin: float = 0.0) -> pd.DataFrame:
    """``table`` indexed by the grid point k of t = origin + k spacing (in tau_p) nearest
    each row; rows further than ``GRID_TOLERANCE`` spacings from it are left out, and of
    several at one point the last is kept."""
    if table.empty:
        return table.set_index(pd.Index([], dtype=int, name="k"))
    x = (table["t_over_tau"].to_numpy(float) - origin) / spacing
    k = np.round(x).astype(int)
    keep = np.abs(x - k) < GRID_TOLERANCE
    t = table[keep].assign(k=k[keep])
    return t.groupby("k").last()


def ensemble(tables: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per grid point from the first any run has to the shortest run's last: the mean over
    the runs that have it, its standard error (sd / sqrt(n); NaN for one run), sd and n."""
    if not tables:
        return pd.DataFrame(columns=["k", "q", "mean", "se", "sd", "n"])
    first = min(int(t.index.min()) for t in tables.values())
    last = min(int(t.index.max()) for t in tables.values())
    rows = []
    for k in range(first, last + 1):
        for q in QUANTITIES:
            vals = np.array([tb.loc[k, q] for tb in tables.values() if k in tb.index])
            if vals.size == 0:
                continue
            sd = float(np.std(vals, ddof=1)) if vals.size > 1 else np.nan
            rows.append(
                {"k": k, "q": q, "mean": float(vals.mean()), "se": sd / np.sqrt(vals.size),
                 "sd": sd, "n": int(vals.size)}
            )  # fmt: skip
    return pd.DataFrame(rows)


def _student_p(t_stat: float, n: int) -> float:
    from scipy.stats import t as student

    return float(2 * student.sf(abs(t_stat), n - 1))


@dataclass(frozen=True)
class Drift:
    """One window's drift of a quantity over an ensemble: each run's straight-line change
    over the window, relative to the ensemble's mean level there."""

    k0: int
    k1: int
    level: float
    drift: float  # mean over runs of (slope x window length) / level
    se: float  # its standard error over the runs (runs are independent: sd / sqrt(n))
    n: int

    @property
    def t_stat(self) -> float:
        return self.drift / self.se if self.se > 1e-12 else float("nan")

    @property
    def p_value(self) -> float:
        return _student_p(self.t_stat, self.n)


def window_drift(tables: Mapping[str, pd.DataFrame], q: str, k0: int, k1: int) -> Drift | None:
    """The ensemble's drift of ``q`` over grid points k0..k1 (every run must have both ends
    and at least three points with a value; None otherwise)."""
    slopes, levels = [], []
    for tb in tables.values():
        w = tb.loc[(tb.index >= k0) & (tb.index <= k1), q].dropna()
        if len(w) < 3 or w.index.min() != k0 or w.index.max() != k1:
            return None
        slopes.append(np.polyfit(w.index.to_numpy(float), w.to_numpy(float), 1)[0])
        levels.append(float(w.mean()))
    level = float(np.mean(levels))
    changes = np.asarray(slopes) * (k1 - k0) / level
    se = float(np.std(changes, ddof=1) / np.sqrt(changes.size)) if changes.size > 1 else np.nan
    return Drift(k0, k1, level, float(changes.mean()), se, int(changes.size))


def level_change(
    tables: Mapping[str, pd.DataFrame], q: str, a: tuple[int, int], b: tuple[int, int]
) -> tuple[float, float, float] | None:
    """(mean over runs of each run's level in ``b`` over its level in ``a``, minus 1; its
    standard error; the two-sided p-value of Student's t, n - 1 degrees of freedom); None
    unless every run has both ends of both windows."""
    ratios = []
    for tb in tables.values():
        levels = []
        for k0, k1 in (a, b):
            w = tb.loc[(tb.index >= k0) & (tb.index <= k1), q].dropna()
            if w.empty or w.index.min() != k0 or w.index.max() != k1:
                return None
            levels.append(float(w.mean()))
        ratios.append(levels[1] / levels[0] - 1.0)
    r = np.asarray(ratios)
    if r.size < 2:
        return None
    se = float(np.std(r, ddof=1) / np.sqrt(r.size))
    # no spread (identical runs, round-off only): no test
    p = _student_p(float(r.mean() / se), int(r.size)) if se > 1e-12 else float("nan")
    return float(r.mean()), se, p


def pct(x: float) -> float:
    """x in per cent, round-off's -0.0 printed as +0.0."""
    return round(100.0 * x, 6) + 0.0


def window_lines(
    tables: Mapping[str, pd.DataFrame],
    q: str,
    spans: Sequence[tuple[int, int]],
    label: Callable[[int], str] = str,
) -> list[str]:
    """Each window's drift test and each window's level against the one before, one line
    each; ``label`` writes a grid point as the reader counts time."""
    lines = []
    for k0, k1 in spans:
        d = window_drift(tables, q, k0, k1)
        if d is None:
            short = [r for r, tb in tables.items() if tb[q].dropna().index.max() < k1]
            if short:
                lines.append(
                    f"      {label(k0)}-{label(k1)} tau_p: not covered by every run (ending "
                    f"earlier: {', '.join(short)}): no test"
                )
            continue
        if not np.isfinite(d.level):
            continue
        head = f"      {label(k0)}-{label(k1)} tau_p: level {d.level:.3f}, change over the window "
        if d.n < 2:
            lines.append(head + f"{pct(d.drift):+.1f} % (one run: no ensemble test)")
            continue
        verdict = (
            "no spread between the runs: no test"
            if not np.isfinite(d.p_value)
            else "the ensemble drifts: the start-up has not ended"
            if d.p_value < LEVEL
            else "no drift shown"
        )
        lines.append(
            head + f"{pct(d.drift):+.1f} +- {100 * d.se:.1f} % (mean over runs +- its standard "
            f"error; t = {d.t_stat:+.2f}, p = {d.p_value:.3f}): {verdict}"
        )
    for (a0, a1), (b0, b1) in zip(spans, spans[1:], strict=False):
        diff = level_change(tables, q, (a0, a1), (b0, b1))
        if diff is not None:
            lines.append(
                f"      {label(b0)}-{label(b1)} against {label(a0)}-{label(a1)} tau_p: level "
                f"{pct(diff[0]):+.1f} +- {100 * diff[1]:.1f} % (paired over the runs; p = "
                f"{diff[2]:.3f})"
            )
    return lines


# -- the user's own runs: ``coarsedrag startup RUNDIR...`` ---------------------------------


@dataclass(frozen=True)
class Realizations:
    """Runs of one case (results/<scene>/runs/<case>), read and put on the snapshot grid."""

    rundirs: tuple[Path, ...]
    tau_p: float
    warmup_end_tau: float
    snapshots_tau: tuple[float, ...]
    spacing_tau: float
    tables: dict[str, pd.DataFrame]
    left_out: dict[str, int]  # per run: time directories off the grid

    def time(self, k: int) -> float:
        """Grid point k in tau_p."""
        return self.snapshots_tau[0] + k * self.spacing_tau

    def label(self, k: int) -> str:
        return f"{self.time(k):.4g}"

    def windows(self, snapshots: int | None = None) -> list[tuple[int, int]]:
        """The snapshot window split into consecutive windows of ``snapshots`` snapshots
        (default: one window, all of them); a shorter remainder is left out."""
        count = len(self.snapshots_tau)
        per = count if snapshots is None else snapshots
        check_window(per, count)
        return [(a, a + per - 1) for a in range(0, count - per + 1, per)]


def check_window(snapshots: int, count: int | None = None) -> None:
    """A window of ``snapshots`` snapshots, of ``count`` in the plan where known."""
    if snapshots < 3:
        raise ValueError(f"a window needs at least 3 snapshots (a straight line), not {snapshots}")
    if count is not None and snapshots > count:
        raise ValueError(f"a window of {snapshots} snapshots: the runs' plan has only {count}")


def _metadata(rundir: Path) -> dict[str, object]:
    from .readers import openfoam

    if not Path(rundir).is_dir():
        raise FileNotFoundError(f"{rundir}: no such run directory (results/<scene>/runs/<case>)")
    return openfoam.case_metadata(Path(rundir))


def _text(path: Path) -> str | None:
    return path.read_text() if path.is_file() else None


def realizations(
    rundirs: Sequence[Path],
    progress: Callable[[str], None] | None = None,
    snapshots: int | None = None,
) -> Realizations:
    """Read every kept time of each run; the runs must be realizations of one case (and,
    with ``snapshots``, their plan must hold a window of that many: checked before reading)."""
    from . import physics

    if not rundirs:
        raise ValueError("no run directories given")
    seen: dict[Path, Path] = {}
    for r in rundirs:
        here = Path(r).resolve()
        if here in seen:
            raise ValueError(
                f"{r}: the same run as {seen[here]}: realizations must be different runs"
            )
        seen[here] = Path(r)
    metas = [_metadata(Path(r)) for r in rundirs]
    first = metas[0]
    why = (
        "not a realization of the same case (runs of one case from other packings, "
        "solver.seed, are)"
    )
    for r, m in zip(rundirs[1:], metas[1:], strict=True):
        for key in SAME_CASE_KEYS:
            if m.get(key) != first.get(key):
                raise ValueError(
                    f"{r}: its {key} ({m.get(key)}) differs from {rundirs[0]}'s "
                    f"({first.get(key)}): {why}"
                )
        for name in SAME_CASE_FILES:
            if _text(Path(r) / name) != _text(Path(rundirs[0]) / name):
                raise ValueError(f"{r}: its {name} differs from {rundirs[0]}'s: {why}")
    mat = first["material"]
    assert isinstance(mat, dict)
    tau_p = physics.stokes_relaxation_time(
        float(first["d_p"]),  # type: ignore[arg-type]
        float(mat["rho_p"]),
        float(mat["mu_g"]),
    )
    snaps = tuple(float(t) / tau_p for t in first["snapshot_times"])  # type: ignore[attr-defined]
    if len(snaps) < 3:
        raise ValueError(
            f"{rundirs[0]}: {len(snaps)} snapshot time(s) in its plan: a window needs at least 3"
        )
    spacing = snaps[1] - snaps[0]
    if np.abs(np.diff(snaps) - spacing).max() > GRID_TOLERANCE * spacing:
        raise ValueError(
            f"{rundirs[0]}: its snapshots are not evenly spaced: the windows need one spacing"
        )
    if snapshots is not None:
        check_window(snapshots, len(snaps))
    tables, left_out = {}, {}
    for r in rundirs:
        raw = read_run(Path(r), tau_p, progress)
        grid = on_grid(raw, spacing, snaps[0])
        if grid.empty:
            raise ValueError(
                f"{r}: no time directory with particles on the grid of its snapshot times "
                f"({len(raw)} kept with particles): has it run?"
            )
        tables[str(r)] = grid
        left_out[str(r)] = len(raw) - len(grid)
    return Realizations(
        tuple(Path(r) for r in rundirs),
        tau_p,
        float(first["warmup_end"]) / tau_p,  # type: ignore[arg-type]
        snaps,
        spacing,
        tables,
        left_out,
    )


def describe(rs: Realizations, snapshots: int | None = None) -> list[str]:
    """The printout of ``coarsedrag startup``: the ensemble per time, then each window."""
    n = len(rs.tables)
    e = ensemble(rs.tables)
    lines = [
        f"{n} realization(s) of one case, tau_p = {rs.tau_p:.4g} s; warm-up to "
        f"{rs.warmup_end_tau:.4g} tau_p, {len(rs.snapshots_tau)} snapshots "
        f"{rs.snapshots_tau[0]:.4g}-{rs.snapshots_tau[-1]:.4g} tau_p"
    ]
    skipped = {r: k for r, k in rs.left_out.items() if k}
    if skipped:
        lines.append(
            "time directories off the grid of the snapshot spacing, left out: "
            + ", ".join(f"{r} {k}" for r, k in skipped.items())
        )
    if e.empty:
        return [*lines, "no time that the runs have in common on the snapshot grid"]
    lines.append("per time, the mean over the runs +- its standard error (n: runs with it):")
    head = "   t/tau_p  n"
    for label in QUANTITIES.values():
        head += f"  {label:>26}"
    lines.append(head)
    for k, g in e.groupby("k"):
        row = f"   {rs.time(int(k)):7.3f} {int(g['n'].max()):2d}"
        for q in QUANTITIES:
            r = g[g["q"] == q].iloc[0]
            cell = (
                "n/a"
                if not np.isfinite(r["mean"])
                else f"{r['mean']:.3f}" + (f" +- {r['se']:.3f}" if np.isfinite(r["se"]) else "")
            )
            row += f"  {cell:>26}"
        lines.append(row)
    spans = rs.windows(snapshots)
    for q, label in QUANTITIES.items():
        lines.append(f"   {label}, over the snapshot window(s):")
        if not np.isfinite(e.loc[e["q"] == q, "mean"]).any():
            lines.append("      not measured: the box is narrower than 5 cells")
            continue
        lines += window_lines(rs.tables, q, spans, rs.label) or [
            "      no window that every run covers"
        ]
    if n < 2:
        lines.append(
            "one run: no ensemble test (its own steadiness is the case check's); runs of the "
            "same case from other packings (solver.seed) can tell a start-up from a slow "
            "fluctuation"
        )
    return lines


def progress_to_stderr(msg: str) -> None:
    print(f"# {msg}", file=sys.stderr, flush=True)
