"""How long does the start-up transient last in each box? The ensemble of realizations.

A single run cannot tell a slow stationary fluctuation of its slip from a transient that has
not ended (the case check's steadiness test flags both): its window is one stretch of one
trajectory. Realizations of one scene started from different packings can: each is a copy of
the same start-up, so their mean at a given time is the start-up's own course, and once it
has ended that mean stays within its noise (the spread between runs / sqrt(n)) of one level.
This reads every time directory a run kept with its particles (the restart chunks of the
warm-up, about one per tau_p, and the snapshots; results/<run>/runs/<case>/<t>/) and
computes, per time, the domain-mean slip over Wen & Yu's at <phi> and the std of phi after a
5-cell box filter over its Poisson value (structure.heterogeneity, the case check's own
measures), then per group and time the mean over the runs and its standard error.

Whether a window (the scene's 10 snapshots, and each later 10 tau_p a longer run covers)
is still inside the start-up is then a test over the runs, not within one: each run's
straight-line change over the window (relative to the ensemble's level), their mean and its
standard error sd / sqrt(n) -- the runs are independent, so this error holds however slowly
each run fluctuates -- and Student's t with n - 1 degrees of freedom. A mean change that
differs from zero at p < 0.05: the ensemble drifts there, the start-up has not ended.

    .venv/bin/python bench/startup_transient.py --copy results  # read the runs (minutes)
    .venv/bin/python bench/startup_transient.py --plot bench/figures/startup_transient.png \
        > bench/figures/startup_transient.txt

``--copy RESULTS`` writes one small table per run, ``<figures>/startup/<run>.csv``; the
printout and the figure read only those, so both are reproducible from the repository. No
solver runs.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
CASE = "d50_phi0.100"
WINDOW = 10  # tau_p: the scenes' snapshot window (10 snapshots 1 tau_p apart)
LEVEL = 0.05  # a drift whose two-sided p-value is below this: the ensemble drifts
BAND = 2.0  # the figure's band: standard errors of the ensemble mean
QUANTITIES = {"slip": "slip / Wen & Yu", "std5": "std phi 5 cells / Poisson"}


@dataclass(frozen=True)
class Group:
    name: str
    scene: str  # the scene whose warm-up and box these runs share
    runs: tuple[str, ...]


GROUPS = (
    Group(
        "1 L (clusters-small), both surrogates",
        "clusters-small",
        tuple(f"clusters-small-seed{k}" for k in range(2, 10)),
    ),
    Group(
        "1 L (clusters-small), isotropy only",
        "clusters-small",
        ("clusters-small-isotropyonly",)
        + tuple(f"clusters-small-isotropyonly-seed{k}" for k in range(2, 6)),
    ),
    Group(
        "2 L (clusters-2l), both surrogates, run on to 50 tau_p",
        "clusters-2l",
        tuple(f"clusters-2l-long-seed{k}" for k in range(2, 7)),
    ),
    Group(
        "2 L (clusters-2l), isotropy only",
        "clusters-2l",
        tuple(f"clusters-2l-isotropyonly-seed{k}" for k in range(3, 7)),
    ),
    Group("3 L (clusters), one run", "clusters", ("clusters",)),
)


def _tau_p(scene: str) -> float:
    from coarsedrag import config

    cfg = config.load(ROOT / "config" / "scenes" / f"{scene}.yaml")
    return float(config.case_by_name(cfg, CASE).tau_p)


def warmup_tau(scene: str) -> float:
    import yaml

    raw = yaml.safe_load((ROOT / "config" / "scenes" / f"{scene}.yaml").read_text())
    return float(raw["schedule"]["warmup_tau"])


def read_run(rundir: Path, tau_p: float) -> pd.DataFrame:
    """One row per kept time directory with particles (t = 0 left out: the packing)."""
    from coarsedrag import structure
    from coarsedrag.readers import openfoam

    rows = []
    for t, d in openfoam.time_directories(rundir):
        if t <= 0 or not (d / "lagrangian").is_dir():
            continue
        h = structure.heterogeneity(openfoam.read_snapshot(rundir, t, check_mesh=False))
        std5 = next(f["ratio"] for f in h["filtered"] if f["width"] == 5)
        rows.append({"t_over_tau": t / tau_p, "slip": h["slip_over_wen_yu"], "std5": std5})
    return pd.DataFrame(rows)


def copy(results: Path, figures: Path) -> list[str]:
    out = figures / "startup"
    out.mkdir(parents=True, exist_ok=True)
    done = []
    for g in GROUPS:
        tau_p = _tau_p(g.scene)
        for run in g.runs:
            rundir = results / run / "runs" / CASE
            if not rundir.is_dir():
                print(f"# {run}: no {rundir}, skipped", file=sys.stderr)
                continue
            read_run(rundir, tau_p).to_csv(out / f"{run}.csv", index=False, float_format="%.6g")
            print(f"# {run}: read", file=sys.stderr, flush=True)
            done.append(run)
    return done


def pct(x: float) -> float:
    """x in per cent, round-off's -0.0 printed as +0.0."""
    return round(100.0 * x, 6) + 0.0


def run_tables(group: Group, figures: Path) -> dict[str, pd.DataFrame]:
    """Each copied run's table indexed by whole tau_p (its time directories rounded to the
    nearest tau_p; the first ones, a fraction of a tau_p apart, are left out)."""
    tables = {}
    for run in group.runs:
        f = figures / "startup" / f"{run}.csv"
        if f.exists():
            t = pd.read_csv(f)
            t["t"] = np.round(t["t_over_tau"]).astype(int)
            tables[run] = t[np.abs(t["t_over_tau"] - t["t"]) < 0.05].groupby("t").last()
    return tables


def ensemble(group: Group, figures: Path) -> pd.DataFrame:
    """Per whole tau_p up to the shortest run's end: the mean over the runs, its standard
    error (sd / sqrt(n); NaN for one run) and n."""
    tables = run_tables(group, figures)
    if not tables:
        return pd.DataFrame()
    last = min(int(t.index.max()) for t in tables.values())
    rows = []
    for t in range(1, last + 1):
        for q in QUANTITIES:
            vals = np.array([tb.loc[t, q] for tb in tables.values() if t in tb.index])
            if vals.size == 0:
                continue
            sd = float(np.std(vals, ddof=1)) if vals.size > 1 else np.nan
            rows.append(
                {"t": t, "q": q, "mean": float(vals.mean()), "se": sd / np.sqrt(vals.size),
                 "sd": sd, "n": int(vals.size)}
            )  # fmt: skip
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class Drift:
    """One window's drift of a quantity over an ensemble: each run's straight-line change
    over the window, relative to the ensemble's mean level there."""

    t0: int
    t1: int
    level: float
    drift: float  # mean over runs of (slope x window length) / level
    se: float  # its standard error over the runs (runs are independent: sd / sqrt(n))
    n: int

    @property
    def t_stat(self) -> float:
        return self.drift / self.se if self.se > 1e-12 else float("nan")

    @property
    def p_value(self) -> float:
        from scipy.stats import t as student

        return float(2 * student.sf(abs(self.t_stat), self.n - 1))


def window_drift(tables: dict[str, pd.DataFrame], q: str, t0: int, t1: int) -> Drift | None:
    """The ensemble's drift of ``q`` over t0..t1 tau_p (every run must cover it)."""
    slopes, levels = [], []
    for tb in tables.values():
        w = tb.loc[(tb.index >= t0) & (tb.index <= t1), q]
        if len(w) < 3 or w.index.min() != t0 or w.index.max() != t1:
            return None
        slopes.append(np.polyfit(w.index.to_numpy(float), w.to_numpy(float), 1)[0])
        levels.append(float(w.mean()))
    level = float(np.mean(levels))
    changes = np.asarray(slopes) * (t1 - t0) / level
    se = float(np.std(changes, ddof=1) / np.sqrt(changes.size)) if changes.size > 1 else np.nan
    return Drift(t0, t1, level, float(changes.mean()), se, int(changes.size))


def windows(group: Group, tables: dict[str, pd.DataFrame]) -> list[tuple[int, int]]:
    """The scene's snapshot window (the 10 tau_p after its warm-up) and every later one of
    the same length that all runs cover."""
    start = int(round(warmup_tau(group.scene))) + 1
    last = min(int(t.index.max()) for t in tables.values())
    return [(a, a + WINDOW - 1) for a in range(start, last - WINDOW + 2, WINDOW)]


def describe(group: Group, figures: Path) -> list[str]:
    tables = run_tables(group, figures)
    e = ensemble(group, figures)
    if e.empty:
        return [f"== {group.name}: no runs copied"]
    n = int(e["n"].max())
    warm = warmup_tau(group.scene)
    lines = [
        f"== {group.name}: {n} run(s), to {int(e['t'].max())} tau_p; the scene's warm-up "
        f"{warm:g} tau_p, snapshots from {warm + 1:g}"
    ]
    for q, label in QUANTITIES.items():
        s = e[e["q"] == q].reset_index(drop=True)
        every = s[(s["t"] % 5 == 0) | (s["t"] == s["t"].max())]
        cells = ", ".join(
            f"{int(r.t)}: {r.mean:.2f}" + (f"+-{r.se:.2f}" if np.isfinite(r.se) else "")
            for r in every.itertuples()
        )
        lines.append(f"   {label} (mean over runs +- its standard error), t / tau_p: {cells}")
        peak = s.loc[s["mean"].idxmax()]
        lines.append(
            f"      largest mean {peak['mean']:.3f} at {int(peak['t'])} tau_p"
            + (f" (+-{peak['se']:.3f})" if np.isfinite(peak["se"]) else "")
        )
        spans = windows(group, tables)
        for t0, t1 in spans:
            d = window_drift(tables, q, t0, t1)
            if d is None:
                continue
            if d.n < 2:
                lines.append(
                    f"      {t0}-{t1} tau_p: level {d.level:.3f}, change over the window "
                    f"{pct(d.drift):+.1f} % (one run: no ensemble test)"
                )
                continue
            verdict = (
                "no spread between the runs: no test"
                if not np.isfinite(d.p_value)
                else "the ensemble drifts: the start-up has not ended"
                if d.p_value < LEVEL
                else "no drift shown"
            )
            lines.append(
                f"      {t0}-{t1} tau_p: level {d.level:.3f}, change over the window "
                f"{pct(d.drift):+.1f} +- {100 * d.se:.1f} % (mean over runs +- its standard "
                f"error; t = {d.t_stat:+.2f}, p = {d.p_value:.3f}): {verdict}"
            )
        for (a0, a1), (b0, b1) in zip(spans, spans[1:], strict=False):
            diff = level_change(tables, q, (a0, a1), (b0, b1))
            if diff is not None:
                lines.append(
                    f"      {b0}-{b1} against {a0}-{a1} tau_p: level {pct(diff[0]):+.1f} +- "
                    f"{100 * diff[1]:.1f} % (paired over the runs; p = {diff[2]:.3f})"
                )
    return lines


def level_change(
    tables: dict[str, pd.DataFrame], q: str, a: tuple[int, int], b: tuple[int, int]
) -> tuple[float, float, float] | None:
    """(mean over runs of each run's level in ``b`` over its level in ``a``, minus 1; its
    standard error; the two-sided p-value of Student's t, n - 1 degrees of freedom)."""
    from scipy.stats import t as student

    ratios = []
    for tb in tables.values():
        la = tb.loc[(tb.index >= a[0]) & (tb.index <= a[1]), q].mean()
        lb = tb.loc[(tb.index >= b[0]) & (tb.index <= b[1]), q].mean()
        ratios.append(lb / la - 1.0)
    r = np.asarray(ratios)
    if r.size < 2:
        return None
    se = float(np.std(r, ddof=1) / np.sqrt(r.size))
    # no spread (identical runs, round-off only): no test
    p = float(2 * student.sf(abs(r.mean() / se), r.size - 1)) if se > 1e-12 else float("nan")
    return float(r.mean()), se, p


def plot(figures: Path, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for k, g in enumerate(GROUPS):
        e = ensemble(g, figures)
        if e.empty:
            continue
        for ax, q in zip(axes, QUANTITIES, strict=True):
            s = e[e["q"] == q]
            ax.plot(s["t"], s["mean"], "-", color=f"C{k}", label=f"{g.name} (n = {s['n'].max()})")
            if s["n"].max() > 1:
                ax.fill_between(s["t"], s["mean"] - BAND * s["se"], s["mean"] + BAND * s["se"],
                                color=f"C{k}", alpha=0.2, lw=0)  # fmt: skip
            ax.axvline(warmup_tau(g.scene), color=f"C{k}", ls=":", lw=1)
    for ax, label in zip(axes, QUANTITIES.values(), strict=True):
        ax.set_xlabel(r"$t / \tau_p$")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_title(f"realizations' mean +- {BAND:g} standard errors", fontsize=9)
    axes[1].legend(fontsize=7, loc="lower right", title="dotted: each scene's warm-up end",
                   title_fontsize=7)  # fmt: skip
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(f"# wrote {out}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    ap.add_argument("--copy", type=Path, help="read the runs under this results folder first")
    ap.add_argument("--plot", type=Path, help="draw the ensemble means to this PNG")
    args = ap.parse_args(argv)
    if args.copy:
        copy(args.copy, args.figures)
    print("# start-up transients: per time, the mean over realizations (different packings)")
    print("# of the domain-mean slip over Wen & Yu's and of the 5-cell filtered phi std over")
    print("# Poisson; per 10-tau_p window, each run's straight-line change over it and their mean")
    for g in GROUPS:
        for line in describe(g, args.figures):
            print(line)
    if args.plot:
        plot(args.figures, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
