"""The numbers the README quotes for a clustered scene, from its results (or the copies
committed under bench/figures/): the heterogeneity series of the case check, the baseline,
the corrections at the widest filter against the baseline, Eulerian against Lagrangian, the
n_p dependence, the Delta_f -> infinity values against the paper's 1 - 3.1 h(phi) and kappa.

    .venv/bin/python bench/clusters_summary.py [results/clusters] [--copy bench/figures]
                                               [--variants-only]
    .venv/bin/python bench/clusters_summary.py clusters --from-copies bench/figures

``--from-copies`` prints the same from the committed copies (the solver's logs and the
snapshots are not among them, so the lines that need them are left out).

``--variants-only`` prints only the tradeoff's run variants (a DEM scene's MP-PIC twin:
heterogeneity and Eulerian correction), which need not have the scene's own run beside them.

``--copy`` also copies the small outputs (summary.json, the check JSON, the analysis CSVs,
the solver's benchmark files, the closure and beyond outputs, the figures) to that
directory, prefixed with the scene name.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shutil
import sys
from pathlib import Path

import pandas as pd

from coarsedrag import correlations, runner


def step_cost(res: Path, case: str, window: float = 5.0) -> None:
    """Per ``window`` tau_p of the run, from the solver's log: the median CPU-s per fluid step
    (ExecutionTime) and, for DPMFoam, the median number of collision sub-cycles per fluid step
    it printed ("N move-collide subCycles": it sizes them by its fastest particle) beside the
    plan's, and the particles' rms speed over the Wen & Yu v_t (from the cloud's linear
    kinetic energy)."""
    import re

    import numpy as np

    from coarsedrag import config, physics, runner
    from coarsedrag.cases.plan import plan_case

    cfg = config.validate(config.load(res.name))
    c = config.case_by_name(cfg, case)
    tau = c.tau_p
    v_t = physics.wen_yu_terminal_velocity(c.d_p, 0.0, c.material)
    planned = plan_case(c, cfg).foam_subcycles  # DPMFoam's own count at the impact speed
    step_re = re.compile(
        r"^Time = ([0-9.eE+-]+)$(.*?)^ExecutionTime = ([0-9.eE+-]+) s", re.M | re.S
    )
    sub_re = re.compile(r"^\s*(\d+) move-collide subCycles", re.M)
    ke_re = re.compile(
        r"Current mass in system\s*=\s*(\S+).*?Linear kinetic energy\s*=\s*(\S+)", re.S
    )

    def print_windows(source, t, e, sub, rms=None) -> None:
        """Per window: the median CPU-s per step, sub-cycles and rms speed where known."""
        edges = np.arange(math.floor(t.min() / tau), t.max() / tau + window, window)
        parts = []
        for a, b in zip(edges[:-1], edges[1:], strict=False):
            idx = np.flatnonzero((t >= a * tau) & (t < b * tau))
            if idx.size > 2:
                part = f"{a:g}-{b:g} tau_p: {np.median(np.diff(e[idx])):.2f}"
                if np.isfinite(sub[idx]).any():
                    part += f" ({np.nanmedian(sub[idx]):.0f} sub-cycles"
                    if rms is not None:
                        part += f", rms speed {np.nanmedian(rms[idx]):.2f} v_t"
                    part += ")"
                parts.append(part)
        head = f"CPU-s per fluid step ({source}"
        if np.isfinite(sub).any():
            head += f"; the plan's sub-cycles: {planned}"
        print(head + "): " + ", ".join(parts))

    for log in sorted((res / "logs" / "simulate").glob(f"{case}.chunk*.log")):
        rows = step_re.findall(log.read_text())
        if len(rows) < 3:
            continue
        t = np.array([float(r[0]) for r in rows])
        e = np.array([float(r[2]) for r in rows])
        sub = np.array([float(m.group(1)) if (m := sub_re.search(r[1])) else np.nan for r in rows])
        rms = np.array(
            [
                math.sqrt(2 * float(m.group(2)) / float(m.group(1))) / v_t
                if (m := ke_re.search(r[1])) and float(m.group(1)) > 0
                else np.nan
                for r in rows
            ]
        )
        print_windows(log.name, t, e, sub, rms)
    # the runner's per-step record in the run directory (kept when a rerun replaces the logs)
    steps = sorted((res / "runs" / case / "postProcessing" / runner.STEPS).glob("*/steps.dat"))
    if steps:  # every leg joined, each cut at the next one's start
        from coarsedrag import cost

        rec = cost.read_steps(steps)
        if rec.t.size >= 3:
            sub = np.where(rec.subcycles > 1, rec.subcycles, np.nan)  # no log line for 1
            print_windows(f"the record's {rec.legs} legs", rec.t, np.cumsum(rec.cpu), sub)
    record_rates(steps, c, cfg, window)
    leg_ages(steps)


def leg_ages(steps: list[Path], min_steps: int = 50) -> None:
    """The CPU-s per fluid step within each leg of at least ``min_steps`` steps: the median over
    its first and its last fifth (medians: the steps that write are few), and across each
    restart the last fifth before against the first fifth after. A cost that rises within
    legs and falls back at restarts is not the physics (the state is the same across a
    restart); bench/restart_cost.py measures restarts on one machine."""
    import numpy as np

    legs = []
    for f in steps:
        rec = np.loadtxt(f, ndmin=2)
        if rec.ndim == 2 and len(rec) > min_steps:
            inc = np.diff(rec[:, 1])
            n = max(len(inc) // 5, 1)
            legs.append((float(rec[0, 0]), len(inc), np.median(inc[:n]), np.median(inc[-n:])))
    if not legs:
        return
    legs.sort()
    print(
        f"CPU-s per fluid step within each leg of > {min_steps} steps (median of its first -> "
        "last fifth): "
        + ", ".join(f"from t = {t:.4g} s ({n} steps) {a:.2f} -> {b:.2f}" for t, n, a, b in legs)
    )
    across = [
        f"{legs[k][0]:.4g} s {legs[k - 1][3]:.2f} -> {legs[k][2]:.2f}" for k in range(1, len(legs))
    ]
    if across:
        print("across each restart (last fifth before -> first fifth after): " + ", ".join(across))


def record_rates(steps: list[Path], c, cfg, window: float) -> None:
    """The cost model's own figure, measured: per ``window`` tau_p of the per-step record,
    the wall seconds per tau_p and the core-seconds (wall x tasks) per particle-step (per
    particle and collision sub-cycle for DPMFoam) once the cell part at the model's
    cfd_cell_step_s is taken out, beside the model's figure; and the whole record's."""
    import numpy as np

    from coarsedrag import cost, physics
    from coarsedrag.cases.plan import plan_case

    if not steps:
        return
    # legs joined, each cut at the next one's start (cost.read_steps)
    rec = cost.read_steps(steps)
    if rec.t.size < 2:
        return
    t, dt, dwall, nsub = rec.t, rec.dt, rec.wall, rec.subcycles
    tau = c.tau_p
    tasks = int(cfg["solver"]["tasks"])
    backend = str(cfg["backend"])
    par = {k: float(v) for k, v in cfg["cost"].items()}
    cells = math.prod(c.shape)
    model = cost.particle_step_s(par, backend)
    per_sub = backend == "dpmfoam"
    unit = "particle-sub-cycle" if per_sub else "particle-step"

    def rate(idx) -> tuple[float, float]:
        core = float(dwall[idx].sum()) * tasks - par["cfd_cell_step_s"] * cells * idx.size
        work = c.n_particles * (float(nsub[idx].sum()) if per_sub else idx.size)
        return float(dwall[idx].sum()), core / work

    max_co = cfg["solver"].get("max_courant")
    plan = plan_case(c, cfg)
    v_t = physics.wen_yu_terminal_velocity(c.d_p, 0.0, c.material)
    edges = np.arange(math.floor(t.min() / tau), t.max() / tau + window, window)
    parts, speeds = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=False):
        idx = np.flatnonzero((t >= a * tau) & (t < b * tau))
        if idx.size > 2:
            wall, r = rate(idx)
            span = float(dt[idx].sum()) / tau
            parts.append(f"{a:g}-{b:g} tau_p: {wall / span / 60:.1f} min/tau_p, {r:.2e}")
            if max_co is not None:  # the gas speed the adjustable step was set by
                step = float(np.median(dt[idx]))
                speed = float(max_co) * c.cell_size / step / v_t
                capped = step >= 0.999 * plan.dt  # at maxDeltaT: the speed is at most this
                speeds.append(
                    f"{a:g}-{b:g}: {idx.size / span:.0f} steps/tau_p, "
                    f"{'<= ' if capped else ''}{speed:.1f}"
                )
    wall, r = rate(np.arange(t.size))
    print(
        f"core-s per {unit} from the record (wall x {tasks} tasks, cell part at "
        f"{par['cfd_cell_step_s']:g} removed; the model: {model:.2e}): " + ", ".join(parts)
    )
    print(
        f"record in all: {t.size} fluid steps, {wall:.0f} s wall, {r:.2e} core-s per {unit} "
        f"({r / model:.2f}x the model's)"
    )
    if speeds:
        span = float(dt.sum()) / tau
        print(
            f"adjustable step (maxCo {max_co:g}): per {window:g} tau_p the steps per tau_p and "
            f"the gas speed that sets the step, maxCo dx / dt, in Wen & Yu v_t ('<=': at the "
            f"plan's step, the cap, {tau / plan.dt:.0f} steps/tau_p; the cost model's clustered "
            f"speed: {float(cfg['cost']['clustered_gas_speed_vt']):g}): " + "; ".join(speeds)
        )
        print(
            f"fluid steps: the record's {t.size} over {span:.3g} tau_p; the cost model's "
            f"{cost.fluid_steps(c, cfg, plan)} for the run's {plan.end_time / tau:.3g} tau_p "
            f"(the plan's fixed step: {plan.total_steps})"
        )


def slip_against_drag(info: dict) -> None:
    """The slip's change over the snapshots beside the drag's and the mixture-momentum
    residual: a net force of R % of W on the mixture moves the drag by at most R % of W (on
    the particles: by R M_g/M; on the gas: by R M_p/M), so a slip that rises at a steady drag
    is a lower drag per slip (the heterogeneity), and at most R of its rise is the residual's."""
    slip, ratio = info.get("slip_z"), info.get("drag_over_weight")
    rate = info.get("mixture_rate")
    if not slip or not ratio or rate is None:
        print("slip against drag: the case check has no slip, drag or mixture-rate series")
        return
    rise = slip[-1] / slip[0] - 1
    print(
        f"slip against drag over the snapshots: slip {slip[0]:.4g} -> {slip[-1]:.4g} m/s "
        f"({100 * rise:+.1f} %), drag / buoyant weight {min(ratio):.3f}-{max(ratio):.3f}; the "
        f"mixture-momentum residual ({100 * rate:+.2f} % of W) moves the drag by at most "
        f"{100 * abs(rate):.2f} % of W, and the slip with it (the drag rises a little faster than "
        f"the slip at Re_p < 1): at most {abs(rate) / max(abs(rise), 1e-12):.0%} of the slip's "
        "change"
    )


def drive_corrections(res: Path, case: str) -> None:
    """The drive corrections the runner made at the restarts (the run's drive log): the
    mixture-momentum rate it found, in % of the solids' buoyant weight, and the jump's change.
    Restarts whose rate was steady and within tolerance, or not steady, change nothing and are
    not in the log (the chunk logs say so)."""
    from coarsedrag import drive

    if not (res / "runs" / case / drive.DRIVE_LOG).is_file() and not (res / "logs").is_dir():
        print("drive corrections: the run's drive log is not among the files read")
        return
    log = drive.read_log(res / "runs" / case)
    if not log:
        print("drive corrections: none (every restart kept the drive)")
        return
    parts = [
        f"t = {e['time']:.6g} s: rate {100 * e['rate_over_weight']:+.2f} % of W over "
        f"{e['window'][0]:.4g}-{e['window'][1]:.4g} s, jump {e['old_jump']:.6g} -> "
        f"{e['new_jump']:.6g}"
        for e in log
    ]
    print("drive corrections: " + "; ".join(parts))


def solver_cost(res: Path, case: str, earlier: list[Path] | None = None) -> list[Path]:
    """The solver's wall and CPU seconds (Snakemake's benchmark files, every chunk) beside
    the cost model's prediction with and without its safety factor; returns the files read.
    A run extended under a longer schedule reruns its finished chunks as no-ops, which
    replace their benchmark files: ``earlier`` are the first run's (kept copies), added in;
    the no-op ones (under a minute each) are left out and counted."""
    from coarsedrag import config, cost

    files = sorted((res / "benchmarks" / "simulate").glob(f"{case}.chunk*.tsv"))
    if not files:
        return []
    earlier = [f for f in earlier or [] if f"{case}.chunk" in f.name]
    tables = [(f, pd.read_csv(f, sep="\t")) for f in files]
    noop = [f for f, t in tables if float(t["s"].sum()) < cost.NOOP_JOB_S] if earlier else []
    kept = [t for f, t in tables if f not in noop]
    kept += [pd.read_csv(f, sep="\t") for f in earlier or []]
    rows = pd.concat(kept, ignore_index=True)
    wall, cpu = float(rows["s"].sum()), float(rows["cpu_time"].sum())
    if earlier:
        print(
            f"chunks: {len(earlier)} of the first run ({', '.join(f.name for f in earlier)}), "
            f"{len(kept) - len(earlier)} of the extension, {len(noop)} no-op reruns left out"
        )
        ext = pd.concat(kept[: len(kept) - len(earlier)], ignore_index=True)
        first = pd.concat(kept[len(kept) - len(earlier) :], ignore_index=True)
        print(
            f"first run: {first['s'].sum():.0f} s wall, {first['cpu_time'].sum():.0f} CPU-s; "
            f"extension: {ext['s'].sum():.0f} s wall, {ext['cpu_time'].sum():.0f} CPU-s"
        )
    cfg = config.validate(config.load(res.name))
    est = cost.estimate_case(config.case_by_name(cfg, case), cfg)
    safety = float(cfg["cost"]["safety"])
    print(
        f"solver: {wall:.0f} s wall, {cpu:.0f} CPU-s in {len(files)} chunk(s); cost model "
        f"{est.wall_hours:.3g} h with its {safety:g} safety factor, "
        f"{est.wall_hours / safety:.3g} h without ({est.core_hours:.3g} core-h without it)"
    )
    return [f for f in files if f not in noop]


def chunk_costs(res: Path, case: str) -> None:
    """Chunk by chunk, the solver's wall seconds beside the cost model's without its safety
    factor (``cost.compare_chunks``): from the per-step record (the launches, decomposition
    and reconstruction left out; a run still going is compared up to the time it has reached)
    and, for a finished chunk, from its benchmark file (all of the job)."""
    from coarsedrag import config, cost
    from coarsedrag.cases.plan import plan_case

    steps = sorted((res / "runs" / case / "postProcessing" / runner.STEPS).glob("*/steps.dat"))
    if not steps:
        return
    rec = cost.read_steps(steps)
    if rec.t.size < 2:
        return
    cfg = config.validate(config.load(res.name))
    c = config.case_by_name(cfg, case)
    plan = plan_case(c, cfg)
    jobs = {}
    for k in range(1, 100):
        bench = res / "benchmarks" / "simulate" / f"{case}.chunk{k}.tsv"
        if bench.is_file():
            s = float(pd.read_csv(bench, sep="\t")["s"].sum())
            if s >= cost.NOOP_JOB_S:
                jobs[k] = s
    print(
        "by chunk, wall against the cost model without its safety factor: "
        + "; ".join(
            row.describe(c.tau_p, jobs.get(row.chunk))
            for row in cost.compare_chunks(rec, c, cfg, plan)
        )  # fmt: skip
    )
    print(cost.describe_reached(rec, c, cfg, plan))


def heterogeneity_row(h: dict) -> str:
    """One snapshot's heterogeneity (a case check's entry) as a line of the printed table."""
    filt = " ".join(f"{f['width']}:{f['ratio']:.2f}" for f in h["filtered"])
    struct = (
        "/".join(
            f"{h.get(k, float('nan')):.2f}"
            for k in ("structure_lateral_cells", "structure_vertical_cells")
        )
        + f"/{h.get('structure_extent_cells', float('nan')):.0f}"
    )
    return (f"{h['time']:.4g} s  {h['phi_std'] / h['phi_std_poisson']:.2f}  {filt}  "
            f"{h['correlation_length_cells']:.2f}  {struct}  {h['slip_over_wen_yu']:.2f}  "
            f"{h['pinned_to_jump']}")  # fmt: skip


def variant_heterogeneity(res: Path, copy: Path | None = None) -> None:
    """The heterogeneity of each ``run`` variant of the scene's tradeoff (e.g. the MP-PIC twin
    of a DEM scene), from its own snapshots: the same measures as the case check's; and its
    Eulerian correction (model B) at phi_f ~ 0.1 per width from its own analysis. ``copy``:
    the variant's correction table goes there as ``<scene>_tradeoff_<variant>_corrections.csv``.
    """
    from coarsedrag import snapshot, structure

    for path in sorted((res / "tradeoff").glob("*/snapshots.json")):
        info = json.loads(path.read_text())
        if info.get("failed") or not info.get("snapshots"):
            continue
        variant = path.parent
        print(f"== tradeoff variant {variant.name}: heterogeneity of its snapshots")
        for snap_path in info["snapshots"]:
            print(heterogeneity_row(structure.heterogeneity(snapshot.read(snap_path))))
        table = variant / "analysis" / "corrections.csv"
        if not table.is_file():
            continue
        c = pd.read_csv(table)
        at = c[(c["method"] == "eulerian") & (c["form"] == "B") & (c["phi_lo"] <= 0.1)]
        at = at[(at["phi_hi"] > 0.1) & at["reliable"].astype(bool)].sort_values("filter_dp")
        print(
            f"tradeoff variant {variant.name}: Eulerian (model B) at phi_f ~ 0.1: "
            + ", ".join(
                f"{w:g} d_p {r:.3f} [{lo:.3f}, {hi:.3f}]"
                for w, r, lo, hi in zip(
                    at["filter_dp"], at["ratio"], at["ratio_lo"], at["ratio_hi"], strict=True
                )
            )
        )
        if copy is not None:
            copy.mkdir(parents=True, exist_ok=True)
            shutil.copy(table, copy / f"{res.name}_tradeoff_{variant.name}_corrections.csv")


def results_from_copies(figures: Path, scene: str, root: Path) -> Path:
    """A results-like directory ``root/<scene>`` built (as links) from the copies that
    ``--copy`` committed under ``figures``: summary, case checks, analysis tables, the
    solver's benchmark files, drive logs and per-step records. What was not copied (the
    solver's logs, snapshots) is not there, and the lines that need it are not printed."""
    res = root / scene
    links: dict[Path, Path] = {res / "summary.json": figures / f"{scene}_summary.json"}
    for name in ("corrections", "extrapolation", "kappa", "baseline"):
        links[res / "analysis" / f"{name}.csv"] = figures / f"{scene}_{name}.csv"
    check = re.compile(rf"{re.escape(scene)}_d\d+_phi[\d.]+\.json")  # not the drive logs
    for f in figures.glob(f"{scene}_d*_phi*.json"):
        if check.fullmatch(f.name):
            links[res / "checks" / f.name.removeprefix(f"{scene}_")] = f
    for f in figures.glob(f"{scene}_benchmark_*.tsv"):
        links[res / "benchmarks" / "simulate" / f.name.removeprefix(f"{scene}_benchmark_")] = f
    for f in figures.glob(f"{scene}_drive_*.json"):
        case = f.stem.removeprefix(f"{scene}_drive_")
        links[res / "runs" / case / "coarsedrag.drive.json"] = f
    for f in figures.glob(f"{scene}_steps_*.dat"):
        case, start = f.stem.removeprefix(f"{scene}_steps_").rsplit("_", 1)
        links[res / "runs" / case / "postProcessing" / runner.STEPS / start / "steps.dat"] = f
    missing = [str(src) for src in links.values() if not src.is_file()]
    if missing:
        raise SystemExit(f"no committed copy of {scene}'s results: {', '.join(missing[:3])}")
    for dst, src in links.items():
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.symlink_to(src.resolve())
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, nargs="?", default=Path("results/clusters"))
    ap.add_argument("--copy", type=Path, default=None)
    ap.add_argument("--window-tau", type=float, default=5.0, help="step-cost window [tau_p]")
    ap.add_argument(
        "--earlier",
        type=Path,
        nargs="+",
        default=None,
        help="benchmark TSVs of the chunks a run had before it was extended (kept copies)",
    )
    ap.add_argument(
        "--variants-only",
        action="store_true",
        help="only the tradeoff's run variants (the scene's own run need not be there)",
    )
    ap.add_argument(
        "--from-copies",
        type=Path,
        default=None,
        metavar="DIR",
        help="read the copies committed in DIR (e.g. bench/figures) for the scene named by "
        "the results argument's last part, instead of results/",
    )
    args = ap.parse_args()
    res = args.results
    scene = res.name
    if args.from_copies is not None:
        if args.copy is not None:
            raise SystemExit("--from-copies and --copy: the copies are already there")
        if args.variants_only:
            raise SystemExit(
                "--from-copies --variants-only: the tradeoff's snapshots are not copied"
            )
        import tempfile

        tmp = tempfile.TemporaryDirectory()
        res = results_from_copies(args.from_copies, scene, Path(tmp.name))
    if args.variants_only:
        variant_heterogeneity(res, args.copy)
        return 0
    summary = json.loads((res / "summary.json").read_text())
    checks = sorted((res / "checks").glob("*.json"))
    benchmarks: list[Path] = []
    for path in checks:
        info = json.loads(path.read_text())
        print(f"== {info['case']}: {info['message']}")
        print(
            "t  std/Poisson(grid)  filtered/Poisson (w: ratio)  corr.length  "
            "structure across/along/extent (noise removed, cells)  slip/WY  pinned"
        )
        for h in info["heterogeneity"]:
            print(heterogeneity_row(h))
        print(f"largest Courant number printed: {info.get('courant_max')}")
        step_cost(res, info["case"], args.window_tau)
        drive_corrections(res, info["case"])
        slip_against_drag(info)
        benchmarks += solver_cost(res, info["case"], args.earlier)
        chunk_costs(res, info["case"])
    variant_heterogeneity(res, args.copy)
    corr = pd.read_csv(res / "analysis" / "corrections.csv")
    base = pd.read_csv(res / "analysis" / "baseline.csv")
    for form in ("B", "A"):
        print(f"\n== Wen & Yu model {form}")
        b = base[(base["form"] == form) & (base["n_p"] == 1)]
        print("baseline B(Delta_f):", {f"{m}@{w:g}": round(v, 3) for m, w, v in
              zip(b["method"], b["filter_dp"], b["baseline"], strict=True)})  # fmt: skip
        c = corr[(corr["form"] == form) & corr["reliable"].astype(bool)]
        widest = c["filter_dp"].max()
        for target in (0.05, 0.1, 0.2, 0.3):
            at = c[(c["phi_lo"] <= target) & (c["phi_hi"] > target)]
            rows = []
            for (method, n_p), g in at.groupby(["method", "n_p"]):
                g = g.sort_values("filter_dp")
                cells = zip(g["filter_dp"], g["ratio"], g["ratio_lo"], g["ratio_hi"], strict=True)
                values = ", ".join(
                    f"{w:g} d_p {r:.3f} [{lo:.3f}, {hi:.3f}]" for w, r, lo, hi in cells
                )
                rows.append(f"{method}{'' if method != 'parcel' else n_p}: {values}")
            if rows:
                print(f"phi_f ~ {target}: " + " | ".join(rows))
        print(f"widest reliable filter {widest:g} d_p")
    ext = pd.read_csv(res / "analysis" / "extrapolation.csv")
    kap = pd.read_csv(res / "analysis" / "kappa.csv")
    print("\n== Delta_f -> infinity (Eulerian, reliable bins) against 1 - 3.1 h(phi)")
    for (form, divided), g in ext[(ext["method"] == "eulerian") & ext["reliable"]].groupby(
        ["form", "baseline_divided"]
    ):
        paper = correlations.parmentier_correction(g["phi_mean"].to_numpy(), 3.1, 0.587)
        print(f"model {form}, {'/ baseline' if divided else 'raw'}: " + ", ".join(
            f"phi {p:.3f}: {i:.3f} [{lo:.3f}, {hi:.3f}] (paper {q:.3f})" for p, i, lo, hi, q in zip(
                g["phi_mean"], g["intercept"], g["intercept_lo"], g["intercept_hi"], paper,
                strict=True)))  # fmt: skip
    print("\n== kappa")
    cols = ["method", "form", "n_p", "baseline_divided", "kappa", "kappa_lo", "kappa_hi",
            "kappa_unweighted", "n_bins"]  # fmt: skip
    print(
        kap[cols].to_string(index=False, float_format=lambda v: f"{v:.3g}") if len(kap) else "none"
    )
    beyond = summary.get("beyond")
    if beyond:
        ex = pd.DataFrame(beyond["two_marker"]["explained"])
        if len(ex):
            print("\n== share of the one-marker scatter a second marker explains (1 - R_2D/R_1D)")
            piv = ex.pivot_table(
                index=["case", "method", "n_p", "filter_dp"], columns="marker", values="explained"
            )
            print(piv.to_string(float_format=lambda v: f"{v:.1%}"))
        dyn = pd.DataFrame(beyond["dynamic_kappa"]["per_width"])
        if len(dyn):
            print("\n== dynamic K (Germano, a priori) against K_true, per width")
            cols = ["case", "Fr_p", "filter_dp", "K_dynamic_mean", "K_dynamic_sd", "K_true_mean",
                    "K_true_sd", "snapshots"]  # fmt: skip
            print(dyn[cols].to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print(f"\nintervals: {summary['interval']}")
    if args.copy is not None:
        out = args.copy
        out.mkdir(parents=True, exist_ok=True)
        shutil.copy(res / "summary.json", out / f"{scene}_summary.json")
        for path in checks:
            shutil.copy(path, out / f"{scene}_{path.name}")
        for path in benchmarks:
            shutil.copy(path, out / f"{scene}_benchmark_{path.name}")
        for name in ("corrections", "extrapolation", "kappa", "baseline"):
            shutil.copy(res / "analysis" / f"{name}.csv", out / f"{scene}_{name}.csv")
        for name in ("correction.csv", "closure.json"):
            if (res / "closure" / name).is_file():
                shutil.copy(res / "closure" / name, out / f"{scene}_closure_{name}")
        for name in ("beyond.json", "two_marker.csv", "two_marker.png", "dynamic_kappa.csv"):
            if (res / "beyond" / name).is_file():
                shutil.copy(res / "beyond" / name, out / f"{scene}_beyond_{name}")
        for rec in sorted((res / "runs").glob(f"*/postProcessing/{runner.STEPS}/*/steps.dat")):
            case_dir = rec.parents[3].name
            shutil.copy(rec, out / f"{scene}_steps_{case_dir}_{rec.parent.name}.dat")
        for log in sorted((res / "runs").glob("*/coarsedrag.drive.json")):
            shutil.copy(log, out / f"{scene}_drive_{log.parent.name}.json")
        for png in (res / "figures").glob("*.png"):
            shutil.copy(png, out / f"{scene}_{png.name}")
        print(f"copied to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
