"""Realizations of `clusters-small` side by side: the scene's own run (solver.seed 1) and the
same scene from other LIGGGHTS packings (bench/realizations/seed*.yaml), each through the whole
workflow; likewise the limiter control (bench/mppic-nolimit.yaml) and the pSolid 0.6 Pa control
(bench/mppic-psolid0p6.yaml, the stress that meets DEM's 9 d_p correction in this box), each
with realizations of its own (bench/realizations/nolimit-seed*.yaml, psolid0p6-seed*.yaml);
and the two collision surrogates one at a time (bench/mppic-damping-only.yaml,
bench/mppic-isotropy-only.yaml and their bench/realizations/*only-seed*.yaml): with both off
this box stalls, so which of them makes the structures and the spread between runs?
Beside them `clusters-2l`'s seeds (bench/realizations/2l-seed*.yaml), with the MPPIC collision
surrogates off on the same packings as a group of their own (the tradeoff's `no_surrogates`
variant of each seed, bench/tradeoff-surrogates-knob.yaml) and with one of the two on
(bench/realizations/2l-dampingonly-seed*.yaml, 2l-isotropyonly-seed*.yaml; each group set
against both the seeds' and the surrogates-off runs), and `clusters` (3 L
across) with a rerun of its committed run: the scene as it stands, run again from the same
packing (results/clusters, copied as `clusters-rerun`). Two questions: does one run's 95 %
interval hold the spread between runs, and are the controls' shifts (the limiter, pSolid, DEM
in the same box) larger than that spread?

    .venv/bin/python bench/realizations.py [--figures bench/figures]
    .venv/bin/python bench/realizations.py --copy results   # first copy the runs' files
    .venv/bin/python bench/realizations.py --plot bench/figures/realizations.png

``--copy RESULTS`` copies each realization's case check, correction table and solver
benchmarks (every chunk's, one row each) from ``RESULTS/<scene>/`` to
``<figures>/realizations/<scene>_*`` (a tradeoff variant's from
``RESULTS/<scene>-seed<N>/tradeoff/<variant>/``, its case check made there first); the printout
always reads the committed copies (the seed-1 runs and the controls from ``<figures>``
itself), so it is reproducible from the repository alone. No solver runs.

Per run: the heterogeneity over its snapshots (means over them of the std of phi after 3- and
5-cell filters over the Poisson value, the noise-removed structure length across gravity, the
slip over Wen & Yu's), the drag over the buoyant weight, the Eulerian and Lagrangian
corrections (model B, n_p = 1) in the phi_f bin holding <phi> = 0.1 at the box's widths with
their 95 % intervals, and for a box with one, its kappa (form B; raw and divided by the
self-induced baseline, the one set beside the paper's). Per group: the mean over its runs,
the sample sd between them, the root-mean-square 95 % half-width within a run and their ratio
sd / (half-width / 1.96) with its chi-square 95 % range: about 1 where a run's interval is as
wide as the spread between runs, above 1 where it understates it; and how many runs'
intervals hold the mean of the other runs (for honest intervals about 93 % of them at n = 9,
91 % at n = 4: the others' mean is uncertain too). Each control group against the scene's:
the difference of the means with Welch's standard error (the groups share packing seeds, so
this takes the runs to have decorrelated from their start by the snapshots, 21 tau_p on). A
single run (a control, DEM) against a group: (value - mean) / (sd sqrt(1 + 1/n)), in
prediction sds, Student's t with n - 1 degrees of freedom.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import chi2 as stats_chi2
from scipy.stats import t as stats_t

ROOT = Path(__file__).resolve().parents[1]
CASE = "d50_phi0.100"
METHODS = ("eulerian", "lagrangian")
SLIP = "slip / Wen & Yu"


@dataclass(frozen=True)
class Box:
    """One box's realizations: its groups (name -> base scene), the filter widths [d_p]
    whose corrections are compared, whether its kappa is, its single-run controls and judge."""

    groups: dict[str, str]
    widths: tuple[float, ...]
    kappa: bool = False
    controls: tuple[str, ...] = ()
    judge: str | None = None
    base_run: bool = True  # the scene's own committed run (seed 1) is one of its group
    # results/<scene> of a scene whose run is committed is a rerun of it (seed 1 again),
    # copied as <scene>-rerun and counted in the group
    rerun: bool = False
    # the groups every other group is set against, in turn (default: the first group)
    references: tuple[str, ...] = ()


BOXES = (
    Box(
        {
            "scene": "clusters-small",
            "limiter off": "clusters-small-nolimit",
            "pSolid 0.6 Pa": "clusters-small-psolid0p6",
            "restarts": "clusters-small-restart",
            "damping only": "clusters-small-dampingonly",
            "isotropy only": "clusters-small-isotropyonly",
        },
        (9.0, 15.0),
        controls=("clusters-small-psolid0p3", "clusters-small-psolid1"),
        judge="clusters-dem",
    ),
    # clusters-2l's own run (2026-12-15) was made in one leg by the code of then; its seeds
    # 2-6 restart every 200 steps from sorted parcels (the scene's settings since 2026-12-21):
    # it is set beside them, not among them
    Box(
        {
            "seeds 2-6": "clusters-2l",
            "surrogates off": "clusters-2l-nosurrogates",
            "damping only": "clusters-2l-dampingonly",
            "isotropy only": "clusters-2l-isotropyonly",
        },
        (9.0, 15.0, 21.0),
        kappa=True,
        controls=("clusters-2l",),
        base_run=False,
        references=("seeds 2-6", "surrogates off"),
    ),
    # clusters (3 L across): its committed run went to 38 tau_p unsorted, then was extended
    # from that write to 52 with sorted restarts (2026-12-21); its rerun (2026-12-24) is
    # the scene as it stands in one invocation, from the same packing: the same seed, but the
    # parcels' order differs from the first restart on, and round-off grows in a chaotic flow
    Box({"scene": "clusters"}, (9.0, 15.0, 21.0), kappa=True, rerun=True),
)


# Groups whose runs are another scene's tradeoff variant, one per realization of it: group
# base -> (scene, variant, the realizations' overlay in bench/realizations/).
# results/<scene>-seed<N>/tradeoff/<variant> is copied as <base>-seed<N>; the tradeoff makes
# no case check for a variant, so --copy makes it there first (stages.check_case on the
# variant's snapshots, as the scene's check_case rule would).
VARIANT_GROUPS = {
    "clusters-2l-nosurrogates": ("clusters-2l", "no_surrogates", "2l-seed{seed}.yaml"),
}


@dataclass
class Run:
    scene: str
    seed: int
    label: str = ""  # how the printout names it: the seed, or "1 (rerun)"
    values: dict[str, float] = field(default_factory=dict)
    intervals: dict[str, tuple[float, float]] = field(default_factory=dict)
    reliable: dict[str, bool] = field(default_factory=dict)
    # the case check's verdict on the slip over the snapshots: steady?, its relative drift
    steady: bool = False
    drift: float = math.nan


def quantities(box: Box) -> list[str]:
    het = ["std/Poisson 3 cells", "std/Poisson 5 cells", "structure across", SLIP]
    corr = [f"{m} {w:g} d_p" for m in METHODS for w in box.widths]
    kappa = [f"kappa {m}{d}" for d in ("", " divided") for m in METHODS] if box.kappa else []
    return [*het, "drag / weight", *corr, *kappa]


def bin_rows(table: Path, widths: tuple[float, ...]) -> pd.DataFrame:
    """A correction table's rows compared here: model B, n_p = 1, the Eulerian and
    Lagrangian corrections in the phi_f bin holding <phi> = 0.1 at ``widths`` [d_p]."""
    corr = pd.read_csv(table)
    corr["filter_dp"] = corr.filter_dp.round(6)  # 3 x 3.0000000000000004 d_p is 9 d_p
    return corr[
        (corr.form == "B")
        & (corr.n_p == 1)
        & (corr.phi_lo <= 0.1)
        & (corr.phi_hi > 0.1)
        & corr.filter_dp.isin(widths)
        & corr.method.isin(METHODS)
    ]


def kappa_rows(table: Path) -> pd.DataFrame:
    """A kappa table's rows compared here: form B, n_p = 1, Eulerian and Lagrangian (raw
    and baseline-divided)."""
    kap = pd.read_csv(table)
    return kap[(kap.form == "B") & (kap.n_p == 1) & kap.method.isin(METHODS)]


def read_run(check_file: Path, table_file: Path, scene: str, seed: int, box: Box) -> Run:
    check = json.loads(check_file.read_text())
    het = check["heterogeneity"]
    run = Run(scene, seed, steady=bool(check["steady"]), drift=float(check["drift"]))
    for w in (3, 5):
        run.values[f"std/Poisson {w} cells"] = float(
            np.mean([f["ratio"] for h in het for f in h["filtered"] if f["width"] == w])
        )
    run.values["structure across"] = float(np.mean([h["structure_lateral_cells"] for h in het]))
    run.values[SLIP] = float(np.mean([h["slip_over_wen_yu"] for h in het]))
    run.values["drag / weight"] = float(np.mean(check["drag_over_weight"]))
    for r in bin_rows(table_file, box.widths).itertuples():
        key = f"{r.method} {r.filter_dp:g} d_p"
        if key in run.values:
            raise SystemExit(f"{table_file}: more than one row for {key} at phi_f 0.1")
        run.values[key] = float(r.ratio)
        run.intervals[key] = (float(r.ratio_lo), float(r.ratio_hi))
        run.reliable[key] = bool(r.reliable)
    if box.kappa:  # kappa (form B, n_p = 1; raw and baseline-divided) beside the table
        kappa_file = table_file.with_name(table_file.name.replace("_corrections", "_kappa"))
        for r in kappa_rows(kappa_file).itertuples():
            key = f"kappa {r.method}" + (" divided" if r.baseline_divided else "")
            if key in run.values:
                raise SystemExit(f"{table_file}: more than one kappa row for {key}")
            run.values[key] = float(r.kappa)
            run.intervals[key] = (float(r.kappa_lo), float(r.kappa_hi))
            run.reliable[key] = True
    # a tradeoff variant's analysis has no baseline snapshots: no baseline-divided kappa
    missing = [q for q in quantities(box) if q not in run.values and not q.endswith("divided")]
    if missing:
        raise SystemExit(f"{table_file}: no row for {', '.join(missing)}")
    return run


def files(figures: Path, scene: str) -> tuple[Path, Path] | None:
    """A committed run's case check and correction table: the realizations' copies first,
    then the scene's own committed copies."""
    for d in (figures / "realizations", figures):
        check, table = d / f"{scene}_{CASE}.json", d / f"{scene}_corrections.csv"
        if check.is_file() and table.is_file():
            return check, table
    return None


def seed_of(scene: str, base: str) -> int | None:
    if scene in (base, f"{base}-rerun"):
        return 1
    m = re.fullmatch(re.escape(base) + r"-seed(\d+)", scene)
    return int(m.group(1)) if m else None


def group_runs(figures: Path, base: str, box: Box) -> list[Run]:
    scenes = {base} if box.base_run else set()
    for d in (figures / "realizations", figures):
        scenes |= {
            p.name.removesuffix(f"_{CASE}.json")
            for pattern in (f"{base}-seed*_{CASE}.json", f"{base}-rerun_{CASE}.json")
            for p in d.glob(pattern)
        }
    runs = []
    for scene in scenes:
        seed = seed_of(scene, base)
        found = files(figures, scene)
        if seed is not None and found:
            run = read_run(*found, scene, seed, box)
            run.label = f"{seed} (rerun)" if scene.endswith("-rerun") else str(seed)
            runs.append(run)
    return sorted(runs, key=lambda r: (r.seed, r.label))


def copy(results: Path, figures: Path) -> list[str]:
    out = figures / "realizations"
    out.mkdir(parents=True, exist_ok=True)
    copied = []
    for box in BOXES:
        for base in box.groups.values():
            if base in VARIANT_GROUPS:
                copied += _copy_variant_group(results, figures, base)
            else:
                copied += _copy_group(results, figures, base, box.rerun)
    return copied


def _copy_variant_group(results: Path, figures: Path, base: str) -> list[str]:
    scene, variant, _ = VARIANT_GROUPS[base]
    out = figures / "realizations"
    copied = []
    for res in sorted(results.glob(f"{scene}-seed*/tradeoff/{variant}")):
        seed = seed_of(res.parents[1].name, scene)
        table = res / "analysis" / "corrections.csv"
        listing = res / "snapshots.json"
        if seed is None or not (table.is_file() and listing.is_file()):
            continue
        name = f"{base}-seed{seed}"
        check = res / "checks" / f"{CASE}.json"
        if not check.is_file():
            variant_check(res, base, seed, check)
        shutil.copy(check, out / f"{name}_{CASE}.json")
        shutil.copy(table, out / f"{name}_corrections.csv")
        if (kappa := res / "analysis" / "kappa.csv").is_file():
            shutil.copy(kappa, out / f"{name}_kappa.csv")
        if (bench := res / "benchmarks" / "run.tsv").is_file():  # the variant's solver job
            shutil.copy(bench, out / f"{name}_benchmark.tsv")
        copied.append(name)
    return copied


def variant_check(res: Path, base: str, seed: int, out: Path) -> None:
    """The case check of the tradeoff variant's run ``res`` of realization ``seed`` of
    group ``base`` (its configuration: the scene, the realization's overlay, the variant's
    overrides), written to ``out`` with its figure beside the variant's other outputs."""
    from coarsedrag import config, stages, tradeoff

    scene, variant, overlay = VARIANT_GROUPS[base]
    cfg = config.load(ROOT / "config" / "scenes" / f"{scene}.yaml")
    extra = ROOT / "bench" / "realizations" / overlay.format(seed=seed)
    cfg = config.merge(cfg, config.load_yaml(extra))
    vcfg = tradeoff.variant_config(config.validate(cfg), variant)
    listed = json.loads((res / "snapshots.json").read_text())["snapshots"]
    snaps = [res / "snapshots" / CASE / Path(p).name for p in listed]
    print(f"# {res}: case check of {len(snaps)} snapshots", file=sys.stderr)
    stages.check_case(
        snaps, vcfg, CASE, out, res / "figures" / f"{CASE}_checks.png",
        run_summary=res / "simulate" / f"{CASE}.json",
    )  # fmt: skip


def _copy_group(results: Path, figures: Path, base: str, rerun: bool) -> list[str]:
    out = figures / "realizations"
    copied = []
    runs = [(r, r.name) for r in sorted(results.glob(f"{base}-seed*"))]
    if (results / base).is_dir():
        if not (figures / f"{base}_{CASE}.json").is_file():
            runs.insert(0, (results / base, base))  # a group's own seed-1 run, not committed
        elif rerun:
            runs.insert(0, (results / base, f"{base}-rerun"))  # the committed scene, rerun
    for res, name in runs:
        check = res / "checks" / f"{CASE}.json"
        table = res / "analysis" / "corrections.csv"
        if seed_of(name, base) is None or not (check.is_file() and table.is_file()):
            continue
        shutil.copy(check, out / f"{name}_{CASE}.json")
        shutil.copy(table, out / f"{name}_corrections.csv")
        if (kappa := res / "analysis" / "kappa.csv").is_file():
            shutil.copy(kappa, out / f"{name}_kappa.csv")
        # the solver jobs' wall times (Snakemake's benchmarks), every chunk one row
        benches = sorted((res / "benchmarks" / "simulate").glob(f"{CASE}.chunk*.tsv"))
        if len(benches) == 1:
            shutil.copy(benches[0], out / f"{name}_benchmark.tsv")
        elif benches:
            rows = pd.concat([pd.read_csv(b, sep="\t") for b in benches], ignore_index=True)
            rows.to_csv(out / f"{name}_benchmark.tsv", sep="\t", index=False)
        copied.append(name)
    return copied


def fmt(q: str, v: float) -> str:
    return f"{v:.3f}" if q.startswith((*METHODS, "kappa")) or q == "drag / weight" else f"{v:.2f}"


def interval_ratio(
    sd: float, halves: np.ndarray, n: int
) -> tuple[float, float, tuple[float, float]]:
    """The spread ``sd`` between ``n`` values against their 95 % half-widths ``halves``:
    the root-mean-square half-width, the ratio sd / (half-width / 1.96) (the within-run sd
    each interval implies, pooled: about 1 where an interval is honest) and the ratio's
    95 % range from chi-square, (n - 1) sd^2 / sigma^2 ~ chi2(n - 1)."""
    half = float(np.sqrt(np.mean(halves**2)))
    ratio = sd / (half / 1.96)
    lo, hi = (ratio * math.sqrt((n - 1) / stats_chi2.ppf(p, n - 1)) for p in (0.975, 0.025))
    return half, ratio, (lo, hi)


def describe_group(
    name: str, runs: list[Run], figures: Path, box: Box
) -> dict[str, tuple[float, float, int]]:
    """Print the group's runs and its statistics; return quantity -> (mean, sd, n)."""
    print(f"== {name}: {len(runs)} realization(s), seeds {', '.join(r.label for r in runs)}")
    stats = {}
    for q in quantities(box):
        if any(q not in r.values for r in runs):
            print(f"   {q}: not in every run (a tradeoff variant has no baseline of its own)")
            continue
        vals = np.array([r.values[q] for r in runs])
        per_run = []
        for r in runs:
            s = fmt(q, r.values[q])
            if q in r.intervals:
                lo, hi = r.intervals[q]
                s += f" [{lo:.3f}, {hi:.3f}]" + ("" if r.reliable[q] else "*")
            per_run.append(s)
        n = len(vals)
        mean = float(vals.mean())
        sd = float(vals.std(ddof=1)) if n > 1 else math.nan
        stats[q] = (mean, sd, n)
        line = f"   {q}: " + "; ".join(per_run) + f" | mean {fmt(q, mean)}"
        if n > 1:
            line += f", sd between runs {sd:.3f}"
        # runs whose interval is determined (too few independent snapshots leave none)
        known = [r for r in runs if q in r.intervals and np.isfinite(r.intervals[q]).all()]
        if known and n > 1:
            halves = np.array([(r.intervals[q][1] - r.intervals[q][0]) / 2 for r in known])
            half, ratio, (lo_r, hi_r) = interval_ratio(sd, halves, n)
            held = sum(
                r.intervals[q][0]
                <= np.mean([o.values[q] for o in runs if o is not r])
                <= r.intervals[q][1]
                for r in known
            )
            line += (
                f", rms 95 % half-width {half:.3f} (runs' {halves.min():.3f}-{halves.max():.3f})"
                ", sd / (half-width / 1.96) "
                f"{ratio:.2f} (95 %: {lo_r:.2f}-{hi_r:.2f}); {held} of {len(known)} intervals "
                "hold the others' mean"
                + (f" ({n - len(known)} run(s) without one)" if len(known) < n else "")
            )
        print(line)
    if (line := slip_correlations(runs, box)) is not None:
        print(line)
    print(steadiness(runs))
    walls = {  # every chunk's solver job, summed
        r.label: float(pd.read_csv(f, sep="\t")["s"].sum())
        for r in runs
        if (f := figures / "realizations" / f"{r.scene}_benchmark.tsv").is_file()
    }
    if walls:
        print(
            "   solver job's wall time (these copies; Snakemake's benchmark): "
            + ", ".join(f"seed {k} {v:.0f} s" for k, v in walls.items())
        )
    return stats


def steadiness(runs: list[Run]) -> str:
    """The case check's verdict on each run's slip over its snapshots (its drift: the larger
    of the linear trend over the window and the difference of its halves, as a share of the
    mean; steady below the check's 5 %): runs still drifting are not yet realizations of one
    saturated state, and their spread is partly their distance from it."""
    n_steady = sum(r.steady for r in runs)
    drifts = "; ".join(f"{100 * r.drift:.1f} %" for r in runs)
    return (
        f"   case check: steady over the snapshots in {n_steady} of {len(runs)} runs "
        f"(slip drift {drifts}; steady below 5 %)"
    )


def slip_correlations(runs: list[Run], box: Box) -> str | None:
    """Across a group's runs (three or more), the Pearson correlation of each correction and
    kappa with the run's domain-mean slip: whether the runs differ as their drag reduction
    does. None where the group has fewer runs or its slip does not vary."""
    if len(runs) < 3:
        return None
    slip = np.array([r.values[SLIP] for r in runs])
    if np.ptp(slip) == 0:
        return None
    parts = []
    for q in quantities(box):
        if not q.startswith((*METHODS, "kappa")) or q.endswith("divided"):
            continue
        if any(q not in r.values for r in runs):
            continue
        vals = np.array([r.values[q] for r in runs])
        r_q = float(np.corrcoef(slip, vals)[0, 1]) if np.ptp(vals) > 0 else math.nan
        parts.append(f"{q} {r_q:+.2f}")
    # |r| above which a correlation is significant at 5 % (two-sided) for these many runs
    t = float(stats_t.ppf(0.975, len(runs) - 2))
    r_crit = t / math.sqrt(t**2 + len(runs) - 2)
    return (
        f"   correlation with the slip across the {len(runs)} runs: "
        + ", ".join(parts)
        + f" (|r| above {r_crit:.3f} is significant at 5 %)"
    )


def _curve(ax, table: Path, method: str, **style) -> None:
    """One run's ``method`` correction over phi_f at 9 d_p (model B, n_p = 1, reliable bins)
    with its 95 % intervals."""
    corr = pd.read_csv(table)
    corr["filter_dp"] = corr.filter_dp.round(6)
    sel = corr[
        (corr.form == "B")
        & (corr.n_p == 1)
        & (corr.filter_dp == 9.0)
        & (corr.method == method)
        & corr.reliable
    ].sort_values("phi_lo")
    if not sel.empty:
        ax.errorbar(0.5 * (sel.phi_lo + sel.phi_hi), sel.ratio,
                    yerr=[sel.ratio - sel.ratio_lo, sel.ratio_hi - sel.ratio], capsize=2,
                    **style)  # fmt: skip


def plot(figures: Path, out: Path, box: Box = BOXES[0]) -> None:
    """The Eulerian and Lagrangian corrections over phi_f at 9 d_p, one line per
    realization of ``box``, each group in its own colour, and its judge's."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 5), sharey=True)
    colours = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:red", "tab:brown")
    for (name, base), colour in zip(box.groups.items(), colours, strict=True):
        for k, run in enumerate(group_runs(figures, base, box)):
            found = files(figures, run.scene)
            assert found is not None
            for ax, method in zip(axes, METHODS, strict=True):
                _curve(ax, found[1], method, color=colour, lw=0.8, alpha=0.8,
                       label=name if k == 0 else None)  # fmt: skip
    found = files(figures, box.judge) if box.judge else None
    if found is not None:
        for ax, method in zip(axes, METHODS, strict=True):
            _curve(ax, found[1], method, color="k", ls="--", lw=1.2,
                   label=f"{box.judge} (DPMFoam)")  # fmt: skip
    for ax, method in zip(axes, METHODS, strict=True):
        ax.set_title(f"{method.capitalize()}, 9 d_p (reliable bins, 95 % intervals)")
        ax.set_xlabel("filtered solid fraction")
        ax.axvline(0.1, color="0.7", lw=0.5)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("filtered drag correction (Wen & Yu B)")
    base = next(iter(box.groups.values()))
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8,
               title=f"{base}, one line per packing seed")  # fmt: skip
    fig.tight_layout(rect=(0, 0.14, 1, 1))  # the legend below the panels, off the curves
    fig.savefig(out, dpi=120)
    plt.close(fig)


def describe_box(box: Box, figures: Path) -> None:
    """Print one box's groups, each control group against its scene group, its single-run
    controls against the scene group and its judge against every group."""
    group_stats = {}
    for name, base in box.groups.items():
        runs = group_runs(figures, base, box)
        if not runs and base == next(iter(box.groups.values())):
            print(f"== {base}: no committed run")
            return
        if not runs:
            continue
        group_stats[name] = describe_group(f"{name} ({base})", runs, figures, box)
    a_name = next(iter(group_stats))
    refs = [r for r in (box.references or (a_name,)) if r in group_stats]
    for k, ref in enumerate(refs):
        a = group_stats[ref]
        for b_name, b in group_stats.items():
            if b_name in refs[: k + 1]:
                continue
            compare_groups(ref, a, b_name, b, box)
    a = group_stats[a_name]
    singles = [(s, files(figures, s)) for s in (*box.controls, *[box.judge] * bool(box.judge))]
    singles = [(s, read_run(*f, s, 1, box)) for s, f in singles if f]
    if singles:
        print(f"== single runs against the {a_name}'s realizations: value (prediction sds away)")
        print("   " + " | ".join(s.removeprefix("clusters-small-") for s, _ in singles))
        for q in quantities(box):
            print(f"   {q}: " + " | ".join(against(run, a[q], q) for _, run in singles))
    judge = next((run for s, run in singles if s == box.judge), None)
    if judge is not None:
        print(
            f"== {box.judge} (DEM) against each group's realizations: value (prediction sds away)"
        )
        print("   " + " | ".join(group_stats))
        for q in quantities(box):
            print(f"   {q}: " + " | ".join(against(judge, st[q], q) for st in group_stats.values()))


def compare_groups(
    a_name: str,
    a: dict[str, tuple[float, float, int]],
    b_name: str,
    b: dict[str, tuple[float, float, int]],
    box: Box,
) -> None:
    """Group ``b`` against group ``a``: the difference of their means with Welch's standard
    error; a group of one run against ``a``'s runs in prediction sds (as ``against``)."""
    single = all(st[2] == 1 for st in b.values())
    how = "prediction sds of its runs" if single else "Welch standard error"
    print(f"== {b_name} minus {a_name}: difference of the means ({how})")
    for q in quantities(box):
        if q not in a or q not in b:
            continue
        (ma, sa, na), (mb, sb, nb) = a[q], b[q]
        if nb == 1 and na > 1:
            se, unit = sa * math.sqrt(1 + 1 / na), "prediction sds"
        else:
            se = math.sqrt(sa**2 / na + sb**2 / nb) if na > 1 and nb > 1 else math.nan
            unit = "standard errors"
        rel = f", {100 * (mb - ma) / ma:+.1f} % of {a_name}'s mean" if ma else ""
        if se > 0:
            print(f"   {q}: {mb - ma:+.3f} ({(mb - ma) / se:+.1f} {unit}){rel}")
        else:  # one run in each group, or none of the runs differ
            print(f"   {q}: {mb - ma:+.3f} (no spread between runs to set it against){rel}")


def against(run: Run, stats: tuple[float, float, int], q: str) -> str:
    """``run``'s value of ``q`` and how many prediction sds of a group it lies from the
    group's mean (a new run's spread about a mean itself uncertain): (x - mean) / (sd
    sqrt(1 + 1/n)), which follows Student's t with n - 1 degrees of freedom."""
    mean, sd, n = stats
    z = (run.values[q] - mean) / (sd * math.sqrt(1 + 1 / n)) if sd > 0 else math.nan
    return f"{fmt(q, run.values[q])} ({z:+.1f})"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    ap.add_argument("--copy", type=Path, default=None, metavar="RESULTS")
    ap.add_argument("--plot", type=Path, default=None, metavar="PNG", help="draw the curves")
    args = ap.parse_args(argv)
    if args.copy is not None:
        copied = copy(args.copy, args.figures)
        print(f"# copied {', '.join(copied) or 'nothing'}", file=sys.stderr)
    if args.plot is not None:
        plot(args.figures, args.plot)
    print("# corrections: model B, n_p = 1, phi_f bin holding <phi> = 0.1; * = unreliable bin")
    for box in BOXES:
        describe_box(box, args.figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
