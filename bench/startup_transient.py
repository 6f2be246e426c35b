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
The measures and tests are ``coarsedrag.startup``'s, which ``coarsedrag startup RUNDIR...``
applies to a user's own realizations; this script keeps the committed groups and figure.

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

from coarsedrag import startup

ROOT = Path(__file__).resolve().parents[1]
CASE = "d50_phi0.100"
WINDOW = 10  # tau_p: the scenes' snapshot window (10 snapshots 1 tau_p apart)
BAND = 2.0  # the figure's band: standard errors of the ensemble mean
QUANTITIES = startup.QUANTITIES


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
        "1 L (clusters-small), both surrogates, run on to 50 tau_p",
        "clusters-small",
        tuple(f"clusters-small-long-seed{k}" for k in range(2, 7)),
    ),
    Group(
        "1 L (clusters-small), isotropy only",
        "clusters-small",
        ("clusters-small-isotropyonly",)
        + tuple(f"clusters-small-isotropyonly-seed{k}" for k in range(2, 6)),
    ),
    Group(
        "1.6 L (clusters-small in 36 x 36 x 144 d_p), both surrogates, to 40 tau_p",
        "clusters-small",
        tuple(f"clusters-1p5l-seed{k}" for k in range(2, 5)),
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
            startup.read_run(rundir, tau_p).to_csv(
                out / f"{run}.csv", index=False, float_format="%.6g"
            )
            print(f"# {run}: read", file=sys.stderr, flush=True)
            done.append(run)
    return done


def run_tables(group: Group, figures: Path) -> dict[str, pd.DataFrame]:
    """Each copied run's table indexed by whole tau_p (its time directories on the grid of
    whole tau_p; the first ones, a fraction of a tau_p apart, are left out)."""
    tables = {}
    for run in group.runs:
        f = figures / "startup" / f"{run}.csv"
        if f.exists():
            tables[run] = startup.on_grid(pd.read_csv(f), 1.0)
    return tables


def ensemble(group: Group, figures: Path) -> pd.DataFrame:
    """Per whole tau_p up to the shortest run's end: the mean over the runs, its standard
    error and n (``startup.ensemble``)."""
    return startup.ensemble(run_tables(group, figures)).rename(columns={"k": "t"})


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
        lines += startup.window_lines(tables, q, windows(group, tables))
    return lines


def plot(figures: Path, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.9))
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
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="lower center", ncol=3, frameon=False,
               title="dotted: each scene's warm-up end", title_fontsize=7)  # fmt: skip
    fig.tight_layout(rect=(0, 0.14, 1, 1))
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
