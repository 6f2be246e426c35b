"""Stability suite (not CI): the corners of the parameter space run for real, long enough to
matter -- at least one tau_p or 2000 fluid steps, whichever is cheaper -- with DPMFoam and
MPPICFoam, then taken through conversion, filtering, analysis and the figures.

    .venv/bin/python bench/stability.py [--sizes 50 300] [--phis 0.005 0.02 0.3]
                                        [--backends dpmfoam mppic] [--steps 2000] [--out DIR]

Each corner is the smoke box (12 x 12 x 24 d_p, 3 d_p cells) on one rank, LIGGGHTS packing,
four snapshots evenly spaced over the run. Asserted per corner (a failure is printed in the
table and makes the exit status 1): no NaN or inf in the gas fields and particles, no inf
in any analysis table or summary and no NaN in any figure's data (``checks.
nonfinite_outputs``: an empty bin is an empty field in the analysis tables), no lost
particle, every particle in the box, particle and gas speeds below 10 v_t, the domain-mean
slip bounded (below 10 v_t), the largest Courant number the solver printed below 1. Prints
a Markdown table (the README shows it).
The CI version is ``tests/test_extremes.py`` (shorter runs, DPMFoam only, the same
``nonfinite_outputs`` check, which ``test_nonfinite_outputs_are_found`` shows can fail).
Momentum is bounded through the speeds and the mean slip; the mixture-momentum balance is
the per-case check's (``checks.py``), not this suite's.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

from coarsedrag import checks, config, physics, runner, snapshot, stages
from coarsedrag.cases import dpmfoam, plan


def corner_config(d_p: float, phi: float, backend: str, max_steps: int) -> dict:
    cfg = config.load("smoke")
    cfg["cases"] = [{"d_p": d_p, "phi": phi}]
    cfg["backend"] = backend
    cfg["solver"]["tasks"] = 1
    cfg["analysis"]["filter_cells"] = [1, 3]
    cfg["analysis"]["parcel_sizes"] = [1, 8]
    # the fluid step of a long run (a short schedule can shorten the step to fit it)
    cfg["schedule"] = {"warmup_tau": 1, "snapshot_every_tau": 1, "snapshots": 1}
    cfg["schedule"]["baseline_snapshots"] = 0
    case = config.cases(config.validate(cfg))[0]
    dt = plan.plan_case(case, config.validate(cfg)).dt
    span_tau = min(1.0, max_steps * dt / case.tau_p)  # 1 tau_p or max_steps, the cheaper
    cfg["schedule"] = {
        "warmup_tau": span_tau / 4,
        "snapshot_every_tau": span_tau / 4,
        "snapshots": 3,
        "baseline_snapshots": 0,
    }
    return config.validate(cfg)


def run_corner(d_p: float, phi: float, backend: str, max_steps: int, work: Path) -> dict:
    cfg = corner_config(d_p, phi, backend, max_steps)
    case = config.cases(cfg)[0]
    p = plan.plan_case(case, cfg)
    v_t = physics.wen_yu_terminal_velocity(d_p, 0.0, case.material)
    row = {
        "backend": backend,
        "d_p [um]": round(d_p * 1e6),
        "<phi>": phi,
        "particles": case.n_particles,
        "fluid steps": p.total_steps,
        "t / tau_p": p.end_time / case.tau_p,
    }
    t0 = time.perf_counter()
    problems: list[str] = []
    try:
        x = stages.initial_positions(case, cfg, work / "packing")
        tmpl = dpmfoam.write_case(case, cfg, p, work / "tmpl", x, collisions=backend == "dpmfoam")
        summary = runner.run_case(tmpl, work / "run", work / "log.txt")
        co = summary.get("courant_max")
        row["Courant max"] = co
        if co is None or not math.isfinite(co) or co >= 1.0:
            problems.append(f"Courant {co}")
        speeds, slips, paths = [], [], []
        for k in range(1, p.snapshots + 1):
            path = stages.convert(work / "run", k, work / f"{k:03d}.h5", scene="stability")
            s = snapshot.read(path)  # validates: NaN, shape, particles inside
            if s.n_particles != case.n_particles:
                problems.append(f"snapshot {k}: {s.n_particles} of {case.n_particles}")
            if not np.all((s.x >= 0) & (s.x < s.lengths)):
                problems.append(f"snapshot {k}: particles outside the box")
            for name, arr in (("u_g", s.u_g), ("v", s.v), ("p_g", s.p_g), ("phi", s.phi)):
                if not np.isfinite(arr).all():
                    problems.append(f"snapshot {k}: non-finite {name}")
            speeds.append(max(np.abs(s.v).max(), np.abs(s.u_g).max()) / v_t)
            slips.append(float(s.mean_slip()[2]) / v_t)
            stages.filter_snapshot(path, cfg, work / f"{k:03d}.parquet")
            paths.append(work / f"{k:03d}.parquet")
        row["max speed / v_t"] = max(speeds)
        row["mean slip / v_t"] = slips[-1]
        if max(speeds) >= 10 or max(abs(v) for v in slips) >= 10:
            problems.append("speeds above 10 v_t")
        stages.analyse({case.name: paths}, cfg, work / "analysis", work / "summary.json", n_boot=50)
        stages.figures(work / "analysis", cfg, work / "figures")
        problems += checks.nonfinite_outputs(work)
    except Exception as exc:  # a corner that dies is a result, not the end of the suite
        problems.append(f"{type(exc).__name__}: {str(exc).splitlines()[0][:120]}")
        traceback.print_exc(file=sys.stderr)
    row["wall [s]"] = time.perf_counter() - t0
    row["result"] = "clean" if not problems else "; ".join(problems)
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=float, nargs="+", default=[50, 300], help="d_p [um]")
    ap.add_argument("--phis", type=float, nargs="+", default=[0.005, 0.02, 0.3])
    ap.add_argument("--backends", nargs="+", default=["dpmfoam", "mppic"])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--out", type=Path, default=None, help="keep the runs here")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        root = args.out or Path(tmp)
        for backend in args.backends:
            for d in args.sizes:
                for phi in args.phis:
                    work = root / f"{backend}_d{d:g}_phi{phi:g}"
                    work.mkdir(parents=True, exist_ok=True)
                    row = run_corner(d * 1e-6, phi, backend, args.steps, work)
                    print(row, file=sys.stderr, flush=True)
                    rows.append(row)
    print(markdown(rows))
    return 0 if all(r["result"] == "clean" for r in rows) else 1


def markdown(rows: list[dict]) -> str:
    cols = list(dict.fromkeys(k for r in rows for k in r))

    def cell(v) -> str:
        if isinstance(v, float):
            return f"{v:.3g}"
        return "" if v is None else str(v)

    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(cell(r.get(c)) for c in cols) + " |" for r in rows]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
