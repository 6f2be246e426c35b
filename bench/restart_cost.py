"""Does a restart change the solver's cost per step? The same simulated interval of one case,
run on this machine once in one leg and once in several (each a fresh solver start from the
last written time), one after the other: the CPU and wall seconds per fluid step in windows
of simulated time and in all. The long `clusters` record's CPU per step rose within each leg
and fell back at most restarts (bench/figures/clusters-38tau_steps_*.dat); this separates a
leg-age effect from the physics (the same steps) and from the machine (the same machine).

    .venv/bin/python bench/restart_cost.py run TEMPLATE WORKDIR [--steps 360] [--legs 1 3]
    .venv/bin/python bench/restart_cost.py run RUNDIR WORKDIR --from-time T [--steps 660]
        [--env NAME=VALUE ...] [--tag -name]   (the solver's environment, e.g. its allocator)
        [--sort]   (each leg's start with its parcels in cell order: coarsedrag.cloud_order)
    .venv/bin/python bench/restart_cost.py show RECORDS [--windows 6] [--scene SCENE]
        (--scene: each record's core-s per step over the scene's cost model's)
    .venv/bin/python bench/restart_cost.py copy SCENE... --to DIR [--config FILE...]
        (with --config: one scene, the one those files make)
    .venv/bin/python bench/restart_cost.py workflow DIR

``copy`` keeps, per scene run by the workflow (results/<scene>/), its solver benchmarks and
per-step records (one per solver start) in DIR/<scene>/; ``workflow`` prints, from such
copies, each run's wall and CPU seconds, solver starts and CPU per fluid step, and their
ratios against the first: the whole run with restarts (solver.restart_every) against without.
With ``--config`` (the scene and overlay files, merged in order as Snakemake does), ``copy``
also keeps the cost model's estimate (`coarsedrag cost`), which ``workflow`` sets beside the
measured wall time, and the merged configuration (config.json), with which ``workflow`` sets
each restart chunk beside the model's share of it (``cost.compare_chunks``; a run copied
while still going, up to the time it has reached).

``run``: TEMPLATE is a generated case (results/<scene>/cases/<case>, `snakemake cases`); the
step is held fixed at the plan's (no adjustable step, so both runs take the same steps); each
run's per-step record goes to WORKDIR/legs<N>_<leg>.dat (the runner's format) and is shown
at the end. With ``--from-time T``, TEMPLATE is instead a decomposed run directory
(results/<scene>/runs/<case>) and both runs start from its written time T (a clustered state:
a homogeneous start cannot show an effect that builds up over a thousand steps); the start's
step index must be a multiple of steps/legs, so that every leg ends on a write.
``show`` prints the table from such records (committed:
bench/figures/restart_cost/, bench/figures/restart_cost.txt).
"""

from __future__ import annotations

import argparse
import json
import platform
import shutil
import sys
import time
from pathlib import Path

import numpy as np


def copy_from(run: Path, start: str, rundir: Path, ranks: int) -> None:
    """``run``'s set-up and its written time ``start`` only (its processor directories on
    2 ranks, its reconstructed case on 1), without its per-step records."""
    where = run / "processor0" if ranks > 1 else run
    if not (where / start / "lagrangian").is_dir():
        raise SystemExit(f"{where}/{start}: no such written time with a cloud")

    def skip(folder: str, names: list[str]) -> list[str]:
        out = []
        for n in names:
            if ranks == 1 and n.startswith("processor"):
                out.append(n)
                continue
            try:
                float(n)
            except ValueError:
                if n in ("postProcessing", "incomplete"):
                    out.append(n)
                continue
            if n != start:
                out.append(n)
        return out

    shutil.copytree(run, rundir, ignore=skip)


def run(
    template: Path,
    work: Path,
    steps: int,
    legs: int,
    start: str | None = None,
    ranks: int = 2,
    env: list[str] | None = None,
    tag: str = "",
    sort: bool = False,
) -> None:
    """One run of ``steps`` fixed steps in ``legs`` legs on ``ranks`` (1 or 2) MPI ranks, in
    WORKDIR/legs<legs><tag> (…r1 on one rank): from the template's beginning, or (``start``)
    from that written time of a decomposed run. ``env``: NAME=VALUE settings for the solver's
    processes (e.g. GLIBC_TUNABLES=glibc.malloc.hugetlb=1), passed on by mpirun. ``sort``:
    each leg starts from its written cloud put in cell order (``coarsedrag.cloud_order``)."""
    import os

    from coarsedrag import runner
    from coarsedrag.readers import openfoam

    settings = dict(e.split("=", 1) for e in env or [])
    if tag and ("_" in tag or "r1" in tag):
        raise SystemExit(f"--tag {tag!r}: no '_' or 'r1' in a tag (the record names use them)")
    os.environ.update(settings)
    work.mkdir(parents=True, exist_ok=True)
    name = f"legs{legs}{tag}" + ("r1" if ranks == 1 else "")
    rundir = work / name
    if rundir.exists():
        shutil.rmtree(rundir)
    for old in work.glob(f"{name}_*.dat"):
        old.unlink()
    per = steps // legs
    with open(work / f"{name}.log", "w") as log:
        if start is None:
            meta = runner.prepare(template, rundir, log)
        else:
            copy_from(template, start, rundir, ranks)
            meta = json.loads((rundir / "coarsedrag.json").read_text())
        dt = float(meta["dt"])  # type: ignore[arg-type]
        t_start = 0.0 if start is None else float(start)
        first = round(t_start / dt)
        if first % per or abs(first * dt - t_start) > 1e-6 * dt * max(first, 1):
            raise SystemExit(
                f"{template}: the start {start} is step {t_start / dt:.3f}, not a multiple of "
                f"{per} steps per leg: choose --steps so that every leg ends on a write"
            )
        control = rundir / "system" / "controlDict"
        runner._set_entry(control, "writeControl", "timeStep")
        runner._set_entry(control, "adjustTimeStep", "no")
        runner._set_entry(control, "startFrom", "latestTime")
        runner._set_write_interval(control, per)
        if start is None and ranks > 1:
            runner._run(["decomposePar"], rundir, log)
        launcher = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]
        launcher += [a for k in settings for a in ("-x", k)]
        if settings:
            print(f"{name}: the solver runs with {settings}", file=sys.stderr)
        command = [*launcher, str(meta["application"]), "-parallel"]
        if ranks == 1:
            command = [str(meta["application"])]
        for k in range(legs):
            stop = (first + (k + 1) * per) * dt
            runner._set_end_time(control, stop)
            where = rundir / ("processor0" if ranks > 1 else "")
            latest = openfoam.time_directories(where)[-1][0]
            if sort:  # as the runner does for solver.sort_parcels (it logs each cloud)
                runner.sort_clouds(where, latest, dt, sys.stderr)
            t0 = time.monotonic()
            runner._stream(
                command,
                rundir,
                log,
                stop,
                sys.stderr,
                steps=work / f"{name}_{k}.dat",
            )
            took = time.monotonic() - t0
            print(
                f"{name} leg {k}: {latest:.6g} -> {stop:.6g} s in {took:.0f} s wall",
                file=sys.stderr,
            )
            with open(work / f"{name}.walls", "a" if k else "w") as f:
                f.write(f"{took:.1f}\n")  # the leg's wall time, the solver's launch included


def per_step(files: list[Path]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Time, CPU-s, wall-s and Courant maximum of every step after each leg's first (whose
    cost includes the start-up)."""
    t, cpu, wall, co = [], [], [], []
    for f in files:
        a = np.loadtxt(f, ndmin=2)
        t.append(a[1:, 0])
        cpu.append(np.diff(a[:, 1]))
        wall.append(np.diff(a[:, 2]))
        co.append(a[1:, 4])
    return tuple(np.concatenate(x) for x in (t, cpu, wall, co))  # type: ignore[return-value]


def model_core_s_per_step(scene: str) -> tuple[str, float]:
    """(case, core-seconds per fluid step) of the cost model for ``scene``'s one case: the
    estimate's core-seconds over its fluid steps (for MP-PIC, one particle step per fluid
    step: the particle and the cell terms)."""
    from coarsedrag import config, cost

    cfg = config.validate(config.load(scene))
    case = config.cases(cfg)[0]
    est = cost.estimate_case(case, cfg)
    return case.name, est.core_hours * 3600.0 / est.cfd_steps


def show(records: Path, windows: int, scene: str | None = None) -> None:
    runs = sorted({p.name.split("_")[0] for p in records.glob("legs*_*.dat")})
    if not runs:
        raise SystemExit(f"{records}: no legs<N>_<leg>.dat record")
    print(f"# records in {records}; each leg's first step left out (start-up)")
    end = None
    totals = {}
    first = np.loadtxt(sorted(records.glob(f"{runs[0]}_*.dat"))[0], ndmin=2)
    step = first[1, 0] - first[0, 0]
    begin = (round(first[0, 0] / step) - 1) * step  # the time the runs start from
    for name in runs:
        files = sorted(records.glob(f"{name}_*.dat"), key=lambda p: int(p.stem.split("_")[1]))
        t, cpu, wall, co = per_step(files)
        end = t.max() if end is None else max(end, t.max())
        edges = np.linspace(begin, end * (1 + 1e-9), windows + 1)
        parts = []
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            m = (t >= a) & (t < b)
            parts.append(f"{1e3 * a:.1f}-{1e3 * b:.1f} ms: {cpu[m].mean():.3f}")
        totals[name] = cpu.mean()
        within, starts = [], []
        for f in files:
            a = np.loadtxt(f, ndmin=2)
            c = np.diff(a[:, 1])
            n = max(len(c) // 5, 1)
            within.append(f"{np.median(c[:n]):.3f} -> {np.median(c[-n:]):.3f}")
            starts.append(f"{a[0, 1]:.2f}")
        print(
            f"{name} ({len(files)} leg(s), {len(t)} steps): CPU-s per step and rank "
            f"{cpu.mean():.3f} (wall {wall.mean():.3f}), windows "
            + ", ".join(parts)
            + f"; window spread {np.std([float(p.split(': ')[1]) for p in parts]):.3f}; "
            f"Courant max {co.min():.2f}-{co.max():.2f}"
        )
        print(
            f"  {name} within each leg (median CPU-s per step of its first -> last fifth): "
            + ", ".join(within)
            + "; each leg's first step, start-up included: "
            + ", ".join(starts)
            + " CPU-s"
        )
        walls = records / f"{name}.walls"
        if walls.is_file():
            w = np.loadtxt(walls, ndmin=1)
            print(
                f"  {name} wall per leg, the solver's launch included: "
                + ", ".join(f"{x:g}" for x in w)
                + f" s; in all {w.sum():g} s"
            )
    print(
        "core-s per step (CPU-s per step and rank x ranks; a name ending r1 ran on 1 rank, "
        "the others on 2): "
        + ", ".join(f"{n} {totals[n] * (1 if n.endswith('r1') else 2):.3f}" for n in totals)
    )
    if scene:
        case, model = model_core_s_per_step(scene)
        print(
            f"cost model ({scene}, {case}, without its safety factor): {model:.3f} core-s per "
            "fluid step; measured / model: "
            + ", ".join(
                f"{n} {totals[n] * (1 if n.endswith('r1') else 2) / model:.2f}x" for n in totals
            )
        )
    if len(totals) > 1:
        names = sorted(totals)
        ref = totals[names[0]]
        print(
            "against "
            + names[0]
            + ": "
            + ", ".join(f"{n} {totals[n] / ref:.3f}x" for n in names[1:])
        )


def copy(scenes: list[str], to: Path, configs: list[Path] | None = None) -> None:
    """The solver benchmarks and per-step records of each scene's one case (and, with
    ``configs``, the cost model's estimate for it)."""
    estimate = None
    if configs:
        from coarsedrag import config, cost

        cfg = config.load(configs[0])
        for extra in configs[1:]:
            cfg = config.merge(cfg, config.load_yaml(extra))
        cfg = config.validate(cfg)
        rows = cost.table(cfg)
        if len(rows) != 1:
            raise SystemExit(f"{configs}: {len(rows)} cases; this compares runs of one case")
        estimate = {**rows[0], "safety": float(cfg["cost"]["safety"])}
        merged = cfg
    if configs and any(scene != merged["scene"] for scene in scenes):
        raise SystemExit(
            f"--config {' '.join(map(str, configs))} is scene {merged['scene']!r}, not "
            f"{', '.join(scenes)}: copy each run with its own scene and overlay files"
        )
    for scene in scenes:
        res = Path("results") / scene
        runs = sorted((res / "runs").iterdir())
        if len(runs) != 1:
            raise SystemExit(f"{res}/runs: {len(runs)} cases; this compares runs of one case")
        out = to / scene
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        for f in sorted((res / "benchmarks" / "simulate").glob("*.tsv")):
            shutil.copy2(f, out / f.name)
        for f in sorted((runs[0] / "postProcessing" / "coarsedrag.steps").glob("*/steps.dat")):
            shutil.copy2(f, out / f"steps_{f.parent.name}.dat")
        if estimate is not None:
            (out / "cost.json").write_text(json.dumps(estimate, indent=1) + "\n")
            # the configuration itself: ``workflow`` sets each chunk beside the model
            (out / "config.json").write_text(json.dumps(merged, indent=1) + "\n")
        print(f"{scene}: {len(list(out.iterdir()))} files -> {out}")


def workflow(where: Path) -> None:
    """Wall and CPU seconds of each copied run (its solver chunks' benchmarks), its solver
    starts (per-step records) and CPU per fluid step and rank."""
    rows = []
    for d in sorted(p for p in where.iterdir() if p.is_dir()):
        bench = [np.atleast_2d(np.loadtxt(f, skiprows=1, usecols=(0, 9))) for f in
                 sorted(d.glob("*.tsv"))]  # fmt: skip
        wall = sum(float(b[:, 0].sum()) for b in bench)
        cpu = sum(float(b[:, 1].sum()) for b in bench)
        records = sorted(d.glob("steps_*.dat"), key=lambda f: float(f.stem.split("_", 1)[1]))
        steps = [np.loadtxt(f, ndmin=2) for f in records]
        n = sum(len(a) for a in steps)
        solver_cpu = sum(float(a[-1, 1]) for a in steps)  # each start's CPU-s, start-up in
        model = None
        if (d / "cost.json").is_file():
            e = json.loads((d / "cost.json").read_text())
            model = 3600.0 * float(e["core_hours"]) / int(e["tasks"])  # without the safety
        going = still_going(d, steps)
        rows.append((d.name, wall, cpu, len(records), n, solver_cpu / n, model, going, len(bench)))
    if not rows:
        raise SystemExit(f"{where}: no copied run")
    print(f"# copies in {where}: solver chunks' benchmarks (s, cpu_time) and per-step records")
    for name, wall, cpu, starts, n, per, model, going, done in rows:
        if going:  # the benchmarks are those of the finished chunks; the model is the run's
            tail = f"; copied while still going ({going}): its chunks below"
        elif model is None:
            tail = ""
        else:
            tail = (
                f"; the cost model without its safety factor {model:.0f} s wall: "
                f"measured {wall / model:.2f}x"
            )
        print(
            f"{name}: {wall:.0f} s wall, {cpu:.0f} CPU-s (benchmarks of {done} chunk(s)); "
            f"{starts} solver starts, {n} fluid steps, {per:.3f} CPU-s per step and rank "
            "(start-ups included)" + tail
        )
    for d in sorted(p for p in where.iterdir() if (p / "config.json").is_file()):
        chunks(d)
    ref = rows[0]
    for name, wall, cpu, _, _, per, *_ in rows[1:]:
        print(
            f"against {ref[0]}: {name} wall {wall / ref[1]:.3f}x, CPU {cpu / ref[2]:.3f}x, "
            f"per step {per / ref[5]:.3f}x"
        )


def still_going(d: Path, steps: list[np.ndarray]) -> str:
    """Where a copied run had got to if it was copied before its end ("t of T tau_p"; the
    plan from its config.json); empty for a finished run or one copied without config."""
    if not (d / "config.json").is_file() or not steps:
        return ""
    from coarsedrag import config
    from coarsedrag.cases.plan import plan_case

    cfg = config.validate(json.loads((d / "config.json").read_text()))
    (case,) = config.cases(cfg)
    plan = plan_case(case, cfg)
    reached = max(float(a[-1, 0]) for a in steps)
    if reached >= plan.end_time * (1 - 1e-9):
        return ""
    return f"{reached / case.tau_p:.3g} of {plan.end_time / case.tau_p:.3g} tau_p"


def chunks(d: Path) -> None:
    """A copied run's restart chunks beside the cost model without its safety factor (from
    the per-step records, all legs joined; a run copied while still going up to the time it
    had reached), and each finished chunk's job (its benchmark)."""
    from coarsedrag import config, cost
    from coarsedrag.cases.plan import plan_case

    cfg = config.validate(json.loads((d / "config.json").read_text()))
    (case,) = config.cases(cfg)
    plan = plan_case(case, cfg)
    records = sorted(d.glob("steps_*.dat"), key=lambda f: float(f.stem.split("_", 1)[1]))
    rec = cost.read_steps(records, starts=[float(f.stem.split("_", 1)[1]) for f in records])
    jobs = {}
    for f in d.glob("*.chunk*.tsv"):
        k = int(f.stem.rsplit(".chunk", 1)[1])
        jobs[k] = float(np.atleast_2d(np.loadtxt(f, skiprows=1, usecols=(0,)))[:, 0].sum())
    rows = cost.compare_chunks(rec, case, cfg, plan)
    print(f"{d.name} by chunk, wall against the cost model without its safety factor:")
    for row in rows:
        print("  " + row.describe(case.tau_p, jobs.get(row.chunk)))
    print("  " + cost.describe_reached(rec, case, cfg, plan))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("template", type=Path)
    r.add_argument("work", type=Path)
    r.add_argument("--steps", type=int, default=360)
    r.add_argument("--legs", type=int, nargs="+", default=[1, 3])
    r.add_argument("--from-time", dest="start", help="start from this written time of RUNDIR")
    r.add_argument("--ranks", type=int, choices=(1, 2), default=2)
    r.add_argument("--env", nargs="+", default=None, metavar="NAME=VALUE",
                   help="environment settings for the solver (e.g. an allocator's)")  # fmt: skip
    r.add_argument("--tag", default="", help="appended to the run's name (legs<N><tag>)")
    r.add_argument("--sort", action="store_true",
                   help="start each leg from its cloud put in cell order")  # fmt: skip
    s = sub.add_parser("show")
    s.add_argument("records", type=Path)
    s.add_argument("--windows", type=int, default=6)
    s.add_argument("--scene", help="set the records beside this scene's cost model per step")
    c = sub.add_parser("copy")
    c.add_argument("scenes", nargs="+")
    c.add_argument("--to", type=Path, required=True)
    c.add_argument("--config", type=Path, nargs="+", help="scene and overlay files, in order")
    w = sub.add_parser("workflow")
    w.add_argument("copies", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "run":
        print(f"# {platform.node()} {platform.machine()}", file=sys.stderr)
        for legs in args.legs:
            run(args.template, args.work, args.steps, legs, args.start, args.ranks, args.env,
                args.tag, args.sort)  # fmt: skip
        show(args.work, 6)
    elif args.cmd == "copy":
        copy(args.scenes, args.to, args.config)
    elif args.cmd == "workflow":
        workflow(args.copies)
    else:
        show(args.records, args.windows, args.scene)
    return 0


if __name__ == "__main__":
    sys.exit(main())
