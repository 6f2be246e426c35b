"""Consecutive windows of one long run's snapshots, each analysed as a run of its own: does a
run's domain-mean slip, and with it its corrections and kappa, still drift after the
scene's warm-up, and do runs from different packings meet once it stops?

The runs (``--group``): ``2l`` (the default), `clusters-2l` seeds 2-6 (slips 2.45-3.01 x Wen
& Yu's over 21-30 tau_p; the case check found none of the five steady) run on from their 30
tau_p write to 50 tau_p (bench/realizations/2l-long-seed*.yaml: 30 snapshots 1 tau_p apart,
the workflow's resume of the same run directory); ``1l``, `clusters-small` seeds 2-6 run
from their packings to 50 tau_p (bench/realizations/long-seed*.yaml, the same 30 snapshots).

    .venv/bin/python bench/window_drift.py --compute results   # window tables from the runs
    .venv/bin/python bench/window_drift.py [--plot bench/figures/window_drift.png]
    .venv/bin/python bench/window_drift.py --group 1l [--compute results] \
        [--plot bench/figures/window_drift_1l.png]

``--compute RESULTS`` takes each run's per-snapshot tables
(``RESULTS/<run>/corrections/d50_phi0.100/NNN.parquet``) in windows of ten
snapshots and passes each window, with the run's baseline snapshots, through the
workflow's own analysis (``stages.analyse``: the same bootstrap, correlation times,
Delta_f -> infinity and kappa as a run of that many snapshots); it keeps the corrections
(model B, n_p = 1) and kappa of each window and the run's case check in
``bench/figures/windows/``. The printout reads only those committed copies.

Per window: t / tau_p, the mean slip over Wen & Yu's and the case check's steadiness test on
that window's slip (its drift), the std of phi after a 5-cell filter over Poisson's, the
structure length across gravity, the Eulerian and Lagrangian corrections in the phi_f bin
holding <phi> = 0.1 at 9, 15, 21 d_p and kappa (raw and baseline-divided), with their 95 %
intervals; the whole run as the workflow analyses it (all its snapshots) and, between the
windows, their sd against their own intervals. Then the runs window by window: the slip,
the 5-cell heterogeneity, the structure size, kappa and the 9 d_p corrections in each, the
sd between the runs in each window beside the sd between one run's windows (pooled): equal
where runs differ only as a run differs from itself later (a fluctuation slower than a
window but faster than the whole run), the former larger where runs settle in distinct
states; and each later window against the first, paired over the runs (a shift common to
the runs, as the end of a start-up would leave, against their independent spread:
bench/startup_transient.py follows the start-up itself). The first window is the run that
was committed as a realization (bench/figures/realizations/clusters-2l-seed*,
clusters-small-seed*): the printout checks it is reproduced.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import realizations  # beside this script: the rows the realizations compare

ROOT = Path(__file__).resolve().parents[1]
CASE = "d50_phi0.100"
# per group: long run -> (its scene, its overlay in bench/realizations/, the realization whose
# snapshots its first window repeats)
GROUPS = {
    "2l": {
        f"clusters-2l-long-seed{s}": (
            "clusters-2l",
            f"2l-long-seed{s}.yaml",
            f"clusters-2l-seed{s}",
        )
        for s in (2, 3, 4, 5, 6)
    },
    "1l": {
        f"clusters-small-long-seed{s}": (
            "clusters-small",
            f"long-seed{s}.yaml",
            f"clusters-small-seed{s}",
        )
        for s in (2, 3, 4, 5, 6)
    },
}
Runs = dict[str, tuple[str, str, str]]
WIDTHS = (9.0, 15.0, 21.0)
METHODS = realizations.METHODS
WINDOW = 10
# the columns of a correction table kept (model B, n_p = 1, every bin and width)
KEEP = ["method", "form", "n_p", "filter_dp", "phi_lo", "phi_hi", "ratio", "ratio_lo",
        "ratio_hi", "n_effective", "reliable", "tau_int", "snapshots"]  # fmt: skip


def _kept(table: Path) -> pd.DataFrame:
    """A correction table's rows and columns kept (model B, n_p = 1, both methods)."""
    corr = pd.read_csv(table)
    return corr[(corr.form == "B") & (corr.n_p == 1) & corr.method.isin(METHODS)][KEEP]


def compute(results: Path, out: Path, group: Runs) -> list[str]:
    from coarsedrag import config, stages

    out.mkdir(parents=True, exist_ok=True)
    done = []
    for run, (scene, overlay, _) in group.items():
        res = results / run
        tables = sorted((res / "corrections" / CASE).glob("[0-9]*.parquet"))
        baseline = sorted((res / "corrections" / CASE).glob("b*.parquet"))
        check = res / "checks" / f"{CASE}.json"
        if not tables or not check.is_file():
            print(f"# {res}: no snapshot tables or case check; skipped", file=sys.stderr)
            continue
        if len(tables) % WINDOW:
            raise SystemExit(f"{res}: {len(tables)} snapshot tables, not whole windows of {WINDOW}")
        cfg = config.load(ROOT / "config" / "scenes" / f"{scene}.yaml")
        cfg = config.validate(
            config.merge(cfg, config.load_yaml(ROOT / "bench" / "realizations" / overlay)),
            source=overlay,
        )
        for k in range(len(tables) // WINDOW):
            with tempfile.TemporaryDirectory() as tmp:
                stages.analyse(
                    {CASE: tables[k * WINDOW : (k + 1) * WINDOW]},
                    cfg,
                    Path(tmp),
                    Path(tmp) / "summary.json",
                    baseline_tables={CASE: baseline},
                )
                _kept(Path(tmp) / "corrections.csv").to_csv(
                    out / f"{run}_w{k + 1}_corrections.csv", index=False
                )
                shutil.copy(Path(tmp) / "kappa.csv", out / f"{run}_w{k + 1}_kappa.csv")
            print(f"# {run}: window {k + 1} analysed", file=sys.stderr)
        # the workflow's own analysis of the whole run (every snapshot)
        _kept(res / "analysis" / "corrections.csv").to_csv(
            out / f"{run}_all_corrections.csv", index=False
        )
        shutil.copy(res / "analysis" / "kappa.csv", out / f"{run}_all_kappa.csv")
        shutil.copy(check, out / f"{run}_{CASE}.json")
        done.append(run)
    return done


def corrections_at(table: Path) -> dict[str, tuple[float, float, float]]:
    """method + width -> (ratio, lo, hi) in the phi_f bin holding 0.1 (model B, n_p = 1),
    the rows bench/realizations.py compares."""
    return {
        f"{r.method} {r.filter_dp:g} d_p": (float(r.ratio), float(r.ratio_lo), float(r.ratio_hi))
        for r in realizations.bin_rows(table, WIDTHS).itertuples()
    }


def kappas(table: Path) -> dict[str, tuple[float, float, float]]:
    return {
        f"kappa {r.method}" + (" divided" if r.baseline_divided else ""): (
            float(r.kappa),
            float(r.kappa_lo),
            float(r.kappa_hi),
        )
        for r in realizations.kappa_rows(table).itertuples()
    }


def _entry(part: list[dict], tables: tuple[Path, Path], tau_p: float) -> dict[str, object]:
    """Snapshots ``part`` of a run's heterogeneity series with their analysis ``tables``
    (corrections, kappa): times, slip and its steadiness, heterogeneity, values."""
    from coarsedrag import checks

    slips = [h["slip_over_wen_yu"] for h in part]
    steady, drift = checks.steady_state(slips)
    return {
        "t": (part[0]["time"] / tau_p, part[-1]["time"] / tau_p),
        "n": len(part),
        "slip": float(np.mean(slips)),
        "steady": steady,
        "drift": drift,
        "std5": float(
            np.mean([f["ratio"] for h in part for f in h["filtered"] if f["width"] == 5])
        ),
        "structure": float(np.mean([h["structure_lateral_cells"] for h in part])),
        "values": {**corrections_at(tables[0]), **kappas(tables[1])},
    }


def windows_of(
    run: str, figures: Path, group: Runs
) -> tuple[list[dict[str, object]], dict[str, object]]:
    """Each committed window of ``run`` and the whole run (the workflow's own analysis)."""
    d = figures / "windows"
    het = json.loads((d / f"{run}_{CASE}.json").read_text())["heterogeneity"]
    tau_p = _tau_p(group)
    out = []
    k = 1
    while (d / f"{run}_w{k}_corrections.csv").is_file():
        part = het[(k - 1) * WINDOW : k * WINDOW]
        tables = (d / f"{run}_w{k}_corrections.csv", d / f"{run}_w{k}_kappa.csv")
        out.append(_entry(part, tables, tau_p))
        k += 1
    whole = _entry(het, (d / f"{run}_all_corrections.csv", d / f"{run}_all_kappa.csv"), tau_p)
    return out, whole


def _tau_p(group: Runs) -> float:
    """tau_p of the runs' one case, as the workflow computes it from their scene."""
    from coarsedrag import config

    (scene,) = {s for s, _, _ in group.values()}
    cfg = config.load(ROOT / "config" / "scenes" / f"{scene}.yaml")
    return float(config.case_by_name(cfg, CASE).tau_p)


def fmt_value(v: tuple[float, float, float]) -> str:
    x, lo, hi = v
    return (
        f"{x:.3f} [{lo:.3f}, {hi:.3f}]" if np.isfinite([lo, hi]).all() else f"{x:.3f} [no interval]"
    )


def reproduced(run: str, figures: Path, first: dict[str, object], group: Runs) -> str:
    """The first window against the committed realization it repeats: the same snapshots,
    so the same numbers (the analysis's bootstrap has a fixed seed)."""
    realization = group[run][2]
    d = figures / "realizations"
    ref = {
        **corrections_at(d / f"{realization}_corrections.csv"),
        **kappas(d / f"{realization}_kappa.csv"),
    }
    mine = first["values"]
    assert isinstance(mine, dict)
    keys = sorted(set(ref) & set(mine))
    worst = max(abs(ref[k][0] - mine[k][0]) for k in keys)
    # the interval bounds too: the same where both have one, and missing in both or neither
    bounds = [(ref[k][i], mine[k][i]) for k in keys for i in (1, 2)]
    same_gaps = all(np.isfinite(a) == np.isfinite(b) for a, b in bounds)
    worst_bound = max((abs(a - b) for a, b in bounds if np.isfinite([a, b]).all()), default=0.0)
    return (
        f"   window 1 against the committed {realization} (the same 10 snapshots): "
        f"{len(keys)} values, largest difference {worst:.1e}; their interval bounds "
        f"{worst_bound:.1e}" + ("" if same_gaps else ", and a bound missing in one only")
    )


def _print_entry(head: str, w: dict[str, object]) -> None:
    t0, t1 = w["t"]  # type: ignore[misc]
    print(
        f"   {head} (t = {t0:.1f}-{t1:.1f} tau_p): slip / Wen & Yu {w['slip']:.2f} "
        f"({'steady' if w['steady'] else 'not steady'}, drift "
        f"{100 * float(w['drift']):.1f} %), std/Poisson 5 cells {w['std5']:.2f}, "  # type: ignore[arg-type]
        f"structure across {w['structure']:.2f} cells"
    )
    values = w["values"]
    assert isinstance(values, dict)
    for q in sorted(values, key=_order):
        print(f"      {q}: {fmt_value(values[q])}")


def _spread(wins: list[dict[str, object]], whole: dict[str, object], q: str) -> str | None:
    """The windows' spread in ``q`` against their own intervals, and how many of the
    windows' values the whole run's interval holds."""
    vals = [w["values"][q] for w in wins if q in w["values"]]  # type: ignore[operator,index]
    if len(vals) < 2:
        return None
    x = np.array([v[0] for v in vals])
    halves = np.array([(v[2] - v[1]) / 2 for v in vals if np.isfinite(v[1:]).all()])
    line = f"      {q}: windows' sd {x.std(ddof=1):.3f}"
    if halves.size:
        half, ratio, _ = realizations.interval_ratio(float(x.std(ddof=1)), halves, x.size)
        line += f", their rms 95 % half-width {half:.3f} (ratio {ratio:.2f})"
        if halves.size < x.size:  # the sd over every window, the half-widths over fewer
            line += f" ({x.size - halves.size} window(s) without an interval)"
    x0, lo, hi = whole["values"][q]  # type: ignore[index]
    if np.isfinite([lo, hi]).all():
        held = int(np.sum((lo <= x) & (x <= hi)))
        line += (
            f"; the whole run's interval (half-width {(hi - lo) / 2:.3f}) holds {held} of {len(x)}"
        )
    return line


def describe(
    figures: Path, group: Runs
) -> dict[str, tuple[list[dict[str, object]], dict[str, object]]]:
    print(f"# corrections: model B, n_p = 1, phi_f bin holding <phi> = 0.1; windows of {WINDOW}")
    print("# snapshots (1 tau_p apart), each analysed as a run of its own (stages.analyse)")
    runs = {}
    for run in group:
        if not (figures / "windows" / f"{run}_{CASE}.json").is_file():
            print(f"== {run}: not committed")
            continue
        wins, whole = windows_of(run, figures, group)
        runs[run] = (wins, whole)
        print(f"== {run}: {len(wins)} windows")
        for k, w in enumerate(wins, 1):
            _print_entry(f"window {k}", w)
        _print_entry(f"all {whole['n']} snapshots (the workflow's analysis)", whole)
        print("   between the windows:")
        for q in sorted(whole["values"], key=_order):  # type: ignore[arg-type]
            if (line := _spread(wins, whole, q)) is not None:
                print(line)
        print(reproduced(run, figures, wins[0], group))
    if len(runs) >= 2:
        across(runs)
        whole_runs(runs)
    return runs


def across(runs: dict[str, tuple[list[dict[str, object]], dict[str, object]]]) -> None:
    """Each quantity window by window in every run (rows: runs), then the sd between the runs
    in each window beside the sd between one run's windows (pooled over the runs, each about
    its own mean): about equal where the runs differ only as a run differs from itself
    later, a slow fluctuation; between-runs the larger where they settle in distinct states."""
    n_win = min(len(w) for w, _ in runs.values())
    print(f"== the {len(runs)} runs window by window ({n_win} windows of {WINDOW} snapshots)")
    first = next(iter(runs.values()))[0][0]["values"]
    assert isinstance(first, dict)
    keys = [
        *HET,
        *(q for q in sorted(first, key=_order) if q.startswith("kappa") or "9 d_p" in q),
    ]
    for q in keys:
        table = np.array([[_value(w, q) for w in wins[:n_win]] for wins, _ in runs.values()])
        means = ", ".join(f"{v:.3f}" for v in np.nanmean(table, axis=0))
        rows = "; ".join(
            f"{run.rsplit('-', 1)[-1]} " + " ".join(f"{v:.3f}" for v in row)
            for run, row in zip(runs, table, strict=True)
        )
        between_runs = np.nanstd(table, axis=0, ddof=1)  # per window
        resid = table - np.nanmean(table, axis=1, keepdims=True)
        dof = np.sum(np.isfinite(table), axis=1) - 1
        within = math.sqrt(float(np.nansum(resid**2)) / float(dof.sum()))
        print(
            f"   {q}: {rows} | mean per window {means}; sd between runs per window "
            + ", ".join(f"{v:.3f}" for v in between_runs)
            + f"; sd between one run's windows (pooled) {within:.3f}"
            + paired_against_first(table)
        )


def paired_against_first(table: np.ndarray) -> str:
    """Each later window against the first (rows: runs, columns: windows), paired over the
    runs: the mean difference, its standard error sd / sqrt(n) (the runs are independent)
    and the two-sided p-value of Student's t with n - 1 degrees of freedom; runs missing
    either value are left out."""
    from scipy.stats import t as student

    parts = []
    for k in range(1, table.shape[1]):
        d = table[:, k] - table[:, 0]
        d = d[np.isfinite(d)]
        if d.size < 2:
            continue
        se = float(d.std(ddof=1) / math.sqrt(d.size))
        p = float(2 * student.sf(abs(d.mean()) / se, d.size - 1)) if se > 0 else math.nan
        parts.append(f"window {k + 1} {d.mean():+.3f} +- {se:.3f} (p = {p:.2f})")
    return "; against window 1, paired over the runs: " + ", ".join(parts) if parts else ""


def whole_runs(runs: dict[str, tuple[list[dict[str, object]], dict[str, object]]]) -> None:
    """The whole runs (every snapshot, the workflow's analysis) side by side: the sd between
    them against the root-mean-square of their 95 % half-widths / 1.96, with the ratio's
    chi-square 95 % range (as bench/realizations.py): about 1 where one run's interval
    holds the spread between runs."""
    wholes = [whole for _, whole in runs.values()]
    print(f"== the {len(runs)} whole runs: the spread between them against a run's interval")
    first = wholes[0]["values"]
    assert isinstance(first, dict)
    for q in ["slip", *sorted(first, key=_order)]:
        x = np.array([_value(w, q) for w in wholes])
        if not np.isfinite(x).all():
            continue
        sd = float(x.std(ddof=1))
        line = f"   {q}: " + " ".join(f"{v:.3f}" for v in x) + f" | sd between runs {sd:.3f}"
        if q != "slip":
            bounds = [w["values"][q][1:] for w in wholes]  # type: ignore[index]
            halves = np.array([(hi - lo) / 2 for lo, hi in bounds if np.isfinite([lo, hi]).all()])
            if halves.size:
                half, ratio, (lo_r, hi_r) = realizations.interval_ratio(sd, halves, x.size)
                line += (
                    f", rms 95 % half-width {half:.3f}, ratio {ratio:.2f} "
                    f"(95 %: {lo_r:.2f}-{hi_r:.2f})"
                )
        print(line)


# a window's heterogeneity, by the name the printout gives it
HET = {"slip": "slip", "std/Poisson 5 cells": "std5", "structure across": "structure"}


def _value(w: dict[str, object], q: str) -> float:
    if q in HET:
        return float(w[HET[q]])  # type: ignore[arg-type]
    values = w["values"]
    assert isinstance(values, dict)
    return float(values[q][0]) if q in values else math.nan


def _order(q: str) -> tuple[bool, str, float]:
    """Corrections before kappa, Eulerian before Lagrangian, narrow widths first."""
    if q.startswith("kappa"):
        return (True, q, 0.0)
    method, width, _ = q.split()
    return (False, method, float(width))


def _slip_series(het: list[dict[str, float]], tau_p: float) -> tuple[list[float], list[float]]:
    return [h["time"] / tau_p for h in het], [h["slip_over_wen_yu"] for h in het]


def plot(
    runs: dict[str, tuple[list[dict[str, object]], dict[str, object]]],
    figures: Path,
    out: Path,
    group: Runs,
) -> None:
    """Left: each long run's slip over Wen & Yu's per snapshot against t / tau_p; right:
    kappa (Eulerian, Lagrangian; raw) per window with its 95 % interval."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tau_p = _tau_p(group)
    (scene,) = {s for s, _, _ in group.values()}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
    colours = ("tab:green", "tab:red", "tab:orange", "tab:blue", "tab:purple")
    for k_run, (run, (wins, whole)) in enumerate(runs.items()):
        c = colours[list(group).index(run) % len(colours)]  # one colour per seed
        name = run.rsplit("-", 1)[-1]
        het = json.loads((figures / "windows" / f"{run}_{CASE}.json").read_text())
        ax.plot(*_slip_series(het["heterogeneity"], tau_p), color=c, lw=1.4, marker=".", label=name)
        for w in wins[1:]:  # where each window starts
            ax.axvline(w["t"][0] - 0.5, color="0.8", lw=0.6, ls=":")  # type: ignore[index]
        for m, (method, style) in enumerate((("eulerian", "o-"), ("lagrangian", "s--"))):
            q = f"kappa {method}"
            mids = [0.5 * sum(w["t"]) + 0.3 * m for w in wins]  # type: ignore[arg-type]
            # a window without a kappa (its bins too few for Delta_f -> infinity): no point
            vals = [w["values"].get(q, (np.nan,) * 3) for w in wins]  # type: ignore[attr-defined]
            y = np.array([v[0] for v in vals])
            lo = np.array([v[1] for v in vals])
            hi = np.array([v[2] for v in vals])
            err = [np.nan_to_num(y - lo), np.nan_to_num(hi - y)]  # no interval: no bar
            bx.errorbar(mids, y, yerr=err, fmt=style, color=c, capsize=3, label=f"{name} {method}")
            # the whole run (every snapshot), hollow, right of the windows
            x0, lo0, hi0 = whole["values"].get(q, (np.nan,) * 3)  # type: ignore[attr-defined]
            t_end = float(whole["t"][1])  # type: ignore[index]
            bx.errorbar([t_end + 2.0 + 0.6 * k_run + 0.3 * m], [x0],
                        yerr=[[np.nan_to_num(x0 - lo0)], [np.nan_to_num(hi0 - x0)]],
                        fmt=style[0], mfc="none", color=c, capsize=3)  # fmt: skip
    ax.set_xlabel("t / tau_p")
    ax.set_ylabel("domain-mean slip / Wen & Yu at <phi>")
    ax.set_title(f"{scene}: the slip over the snapshots")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    bx.set_xlabel("window centre, t / tau_p (10 snapshots each)")
    bx.set_ylabel("kappa (form B, raw)")
    bx.set_title("kappa per window; hollow, right: whole run (95 % intervals)", fontsize=10)
    bx.grid(alpha=0.3)
    bx.set_ylim(bottom=min(bx.get_ylim()[0], 2.5) - 0.3)  # room for the legend below
    bx.legend(fontsize=7, ncol=3, loc="lower center")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    ap.add_argument("--compute", type=Path, default=None, metavar="RESULTS")
    ap.add_argument("--plot", type=Path, default=None, metavar="PNG")
    ap.add_argument("--group", choices=sorted(GROUPS), default="2l", help="which long runs")
    args = ap.parse_args(argv)
    group = GROUPS[args.group]
    if args.compute is not None:
        done = compute(args.compute, args.figures / "windows", group)
        print(f"# computed {', '.join(done) or 'nothing'}", file=sys.stderr)
    runs = describe(args.figures, group)
    if args.plot is not None and runs:
        plot(runs, args.figures, args.plot, group)
    return 0


if __name__ == "__main__":
    sys.exit(main())
