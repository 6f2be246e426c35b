"""Command line: ``coarsedrag inspect SNAPSHOT.h5``, ``coarsedrag filter SNAPSHOT.h5 ...``,
``coarsedrag export SNAPSHOT.h5 -o out.vtu``, ``coarsedrag cost SCENE``,
``coarsedrag balance RUNDIR`` and ``coarsedrag startup RUNDIR...``."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np


def _inspect(args: argparse.Namespace) -> int:
    from . import snapshot

    status = 0
    for path in args.snapshots:
        try:
            s = snapshot.read(path)
        except snapshot.SnapshotError as exc:
            print(f"INVALID {exc}", file=sys.stderr)
            status = 1
            continue
        vp = s.particle_volume
        box = float(np.prod(s.lengths))
        slip = s.mean_slip()
        print(f"{path}: valid (schema_version {snapshot.SCHEMA_VERSION})")
        print(f"  time        {s.time:.6g} s   backend {s.backend}   source {s.source}")
        print(
            f"  grid        {s.shape[0]} x {s.shape[1]} x {s.shape[2]} cells of "
            f"{s.spacing[0]:.4g} x {s.spacing[1]:.4g} x {s.spacing[2]:.4g} m "
            f"(box {' x '.join(f'{v:.4g}' for v in s.lengths)} m)"
        )
        print(
            f"  particles   N = {s.n_particles:,}, d_p = {s.d_p:.4g} m, rho_p = {s.rho_p:g} kg/m3"
        )
        print(
            f"  <phi>       {s.phi.mean():.6f} (grid field), {s.n_particles * vp / box:.6f} "
            "(N V_p / V_box)"
        )
        print(f"  phi range   {s.phi.min():.4f} .. {s.phi.max():.4f}")
        print(f"  mean slip   ({slip[0]:+.4g}, {slip[1]:+.4g}, {slip[2]:+.4g}) m/s")
        drag = "per-particle f_drag present" if s.f_drag is not None else "no f_drag"
        print(f"  drag        {drag}")
        for key, value in sorted(s.extra_attrs.items()):
            if key not in ("config",):
                print(f"  {key:<11} {value}")
    return status


def _filter(args: argparse.Namespace) -> int:
    import pandas as pd

    from . import binning, coarsening, snapshot

    s = snapshot.read(args.snapshot)
    edges = binning.bin_edges(args.bin_width, args.bin_max)
    cell_dp = float(s.spacing[0] / s.d_p)
    t0 = time.perf_counter()
    conv = coarsening.convention_for(
        s, args.resolved_force, mapping=args.mapping, filtered_interpolation=args.filtered
    )
    state = coarsening.grid_state(s, conv)
    tables = []
    for w in args.widths:
        samples = coarsening.eulerian(s, w, tuple(args.directions), state=state)
        tables.append(binning.bin_samples(samples, edges, cell_dp, args.min_slip))
        print(f"eulerian width {w}: done ({time.perf_counter() - t0:.1f} s)", file=sys.stderr)

    def progress(done: int, total: int) -> None:
        print(
            f"parcels: {done:,} / {total:,} seeds ({time.perf_counter() - t0:.1f} s)",
            file=sys.stderr,
        )

    tables.append(
        coarsening.lagrangian_tables(
            s,
            args.widths,
            edges,
            directions=tuple(args.directions),
            parcel_sizes=tuple(args.parcel_sizes),
            state=state,
            min_slip=args.min_slip,
            seed_fraction=args.seed_fraction,
            seed=args.seed,
            progress=progress,
        )
    )
    table = pd.concat(tables, ignore_index=True)
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == ".csv":
        table.to_csv(out, index=False)
    else:
        table.to_parquet(out, index=False)
    corr = binning.corrections(table)
    live = corr[corr["n_used"] > 0]
    print(
        f"wrote {out}: {len(table)} rows; {len(live)} populated bins "
        f"({time.perf_counter() - t0:.1f} s)",
        file=sys.stderr,
    )
    return 0


def _export(args: argparse.Namespace) -> int:
    from . import export, snapshot

    for path in export.export(snapshot.read(args.snapshot), args.output, args.format):
        print(f"wrote {path}", file=sys.stderr)
    return 0


def _cost(args: argparse.Namespace) -> int:
    from . import config, cost

    cfg = config.load(args.scene)
    if args.tasks is not None:
        cfg["solver"]["tasks"] = args.tasks
    cfg = config.validate(cfg, source=f"scene {args.scene}")
    if args.steps is not None and not args.measure:
        raise SystemExit("coarsedrag cost: --steps needs --measure")
    if args.measure and (args.steps is not None and args.steps < 1):
        raise SystemExit(f"coarsedrag cost: --steps must be at least 1, not {args.steps}")
    if args.measure and cfg["backend"] not in ("dpmfoam", "mppic"):
        raise SystemExit(
            f"coarsedrag cost: --measure runs DPMFoam or MPPICFoam cases; scene {args.scene} "
            f"has backend {cfg['backend']!r}"
        )
    rows = cost.table(cfg)
    sys.stdout.write(
        cost.format_markdown(rows, cfg["cost"]["max_runtime_h"], cfg["cost"]["safety"])
        if args.markdown
        else cost.format_table(rows)
    )
    if args.measure:
        import tempfile

        from . import calibration

        print("# measured on this machine now (calibration.py), from a homogeneous start; a")
        print("# suspension that clusters costs more per step, which this leaves out (about")
        print("# 1.2x in the clusters rerun of 2026-12-24, README):")
        for case in config.cases(cfg):
            steps = args.steps if args.steps is not None else calibration.default_steps(case, cfg)
            with tempfile.TemporaryDirectory(prefix=f"coarsedrag-measure-{case.name}-") as tmp:
                m = calibration.measure(case, cfg, steps, Path(tmp))
            print(m.describe(cost.estimate_case(case, cfg), float(cfg["cost"]["safety"])))
    return 0


def _balance(args: argparse.Namespace) -> int:
    from . import runner

    for rundir in args.rundirs:
        m = runner.momentum_summary(rundir)
        if not m["measured"]:
            raise ValueError(f"{rundir}: {m['why']}")
        t, slip = m["t"], m["slip_z"]
        assert isinstance(t, list) and isinstance(slip, list)
        print(f"{rundir}: {len(t)} samples of the per-step series, up to t = {t[-1]:.6g} s")
        print(f"  domain-mean slip at t = {t[-1]:.6g} s: {slip[-1]:.5g} m/s")
        window = m["window"]
        if isinstance(window, dict):
            state = "steady" if window["steady"] else "NOT steady"
            print(
                f"  mixture momentum rate {100 * window['rate']:+.3f} % of the solids' buoyant "
                f"weight over t = {window['t0']:.6g}..{window['t1']:.6g} s ({window['steps']} "
                f"steps; halves {100 * window['first_half']:+.3f} / "
                f"{100 * window['second_half']:+.3f} %; {state})"
            )
        else:
            print("  mixture momentum: no steps after the warm-up yet")
        corrections = m["corrections"]
        assert isinstance(corrections, list)
        for e in corrections:
            print(
                f"  drive corrected at t = {e['time']:.6g} s: fixedJump {e['old_jump']:.8g} -> "
                f"{e['new_jump']:.8g} (rate was {100 * e['rate_over_weight']:+.3f} %)"
            )
        if not corrections:
            print("  drive never corrected")
    return 0


def _startup(args: argparse.Namespace) -> int:
    from . import startup

    if args.snapshots is not None:
        startup.check_window(args.snapshots)  # before minutes of reading
    rs = startup.realizations(
        args.rundirs, progress=startup.progress_to_stderr, snapshots=args.snapshots
    )
    if args.csv is not None:
        e = startup.ensemble(rs.tables)
        e.insert(1, "t_over_tau", [rs.time(int(k)) for k in e["k"]])
        e.drop(columns="k").to_csv(args.csv, index=False, float_format="%.6g")
        print(f"# wrote {args.csv}", file=sys.stderr)
    for line in startup.describe(rs, args.snapshots):
        print(line)
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="coarsedrag", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("inspect", help="summarise and validate snapshot files")
    p.add_argument("snapshots", nargs="+", type=Path)
    p.set_defaults(func=_inspect)
    f = sub.add_parser("filter", help="filtered drag corrections of one snapshot -> binned table")
    f.add_argument("snapshot", type=Path)
    f.add_argument("-o", "--output", required=True, help=".parquet or .csv")
    f.add_argument(
        "-w", "--widths", type=int, nargs="+", default=[3, 5, 7], help="odd filter widths in cells"
    )
    f.add_argument("--parcel-sizes", type=int, nargs="*", default=[1, 8, 27])
    f.add_argument("--directions", nargs="+", default=["z"], choices=["x", "y", "z"])
    f.add_argument(
        "--resolved-force",
        default="solver",
        choices=["solver", "recomputed"],
        help="solver: the drag the solver applied (f_drag); recomputed: the authors' convention",
    )
    f.add_argument(
        "--mapping", default="kernel", choices=["kernel", "trilinear"], help="for recomputed"
    )
    f.add_argument(
        "--filtered",
        default="consistent",
        choices=["consistent", "trilinear"],
        help="filtered values at particles: as the resolved ones (consistent) or trilinear",
    )
    f.add_argument("--bin-width", type=float, default=0.02)
    f.add_argument("--bin-max", type=float, default=0.64)
    f.add_argument("--min-slip", type=float, default=1e-6)
    f.add_argument("--seed-fraction", type=float, default=1.0)
    f.add_argument("--seed", type=int, default=0)
    f.set_defaults(func=_filter)
    e = sub.add_parser("export", help="a snapshot to VTU (or any meshio format): grid + particles")
    e.add_argument("snapshot", type=Path)
    e.add_argument("-o", "--output", required=True, type=Path, help="e.g. out.vtu")
    e.add_argument("--format", default=None, help="a meshio format name (default: by suffix)")
    e.set_defaults(func=_export)
    c = sub.add_parser("cost", help="the cost model's core-hours, memory and chunks per case")
    c.add_argument("scene", help="scene name (config/scenes/<name>.yaml) or a config file")
    c.add_argument("--tasks", type=int, default=None, help="MPI ranks per case (override)")
    c.add_argument(
        "--markdown", action="store_true", help="the table as README.md shows it (Markdown)"
    )
    c.add_argument(
        "--measure",
        action="store_true",
        help="also run a few steps of each case here (from rest, its solver and ranks) and "
        "scale the model's wall time by this machine's speed",
    )
    c.add_argument(
        "--steps", type=int, default=None, help="steps to measure (default: about 30 s' worth)"
    )
    c.set_defaults(func=_cost)
    b = sub.add_parser(
        "balance",
        help="a DPMFoam/MPPICFoam run's mixture-momentum balance, slip and drive corrections",
    )
    b.add_argument("rundirs", nargs="+", type=Path, help="results/<scene>/runs/<case>")
    b.set_defaults(func=_balance)
    s = sub.add_parser(
        "startup",
        help="has the start-up ended? slip and heterogeneity per time over realizations of "
        "one case (other packings), each snapshot window's drift tested over the runs",
    )
    s.add_argument(
        "rundirs", nargs="+", type=Path, help="results/<scene>/runs/<case> of each realization"
    )
    s.add_argument(
        "--snapshots",
        type=int,
        default=None,
        help="snapshots per window (default: the whole snapshot window, one test)",
    )
    s.add_argument("--csv", type=Path, default=None, help="also write the per-time means here")
    s.set_defaults(func=_startup)
    args = ap.parse_args(argv)
    try:
        return int(args.func(args))
    except Exception as exc:  # a clear one-line message, not a traceback, for known errors
        from .snapshot import SnapshotError

        if isinstance(exc, SnapshotError | ValueError | FileNotFoundError):
            print(f"coarsedrag {args.command}: error: {exc}", file=sys.stderr)
            return 2
        raise


if __name__ == "__main__":
    sys.exit(main())
