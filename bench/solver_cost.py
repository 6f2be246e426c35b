"""Solver cost, start-up separated from stepping: DPMFoam (DEM collisions) and MPPICFoam
side by side on the same generated case (the demo box by default), serially.

From the solver's own log: ``ExecutionTime`` (CPU-s of the process) and ``ClockTime``
(wall-s) after every fluid step. Set-up and start-up is the run's wall time less the
steps' (ClockTime is whole seconds: about +-1 s); the stepping cost is the difference
between the first and the last step's figures over the steps between them. Also prints
the cost model's prediction for the same stepping (the backend's particle-step figure and
``cost.cfd_cell_step_s`` of the config), so that its defaults can be checked here.

    .venv/bin/python bench/solver_cost.py [--scene demo] [--steps 40] [--mppic-steps 400]
"""

from __future__ import annotations

import argparse
import math
import platform
import re
import tempfile
import time
from pathlib import Path

import numpy as np

from coarsedrag import config, cost, packing, runner
from coarsedrag.cases import dpmfoam, plan

STEP = re.compile(r"^ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s", re.M)


def startup(seconds: float) -> str:
    """The set-up + start-up wall time; ClockTime has a resolution of 1 s, so a figure
    below 1 s (negative included) says only that."""
    return f"{seconds:.1f} s" if seconds >= 1.0 else "< 1 s (ClockTime resolution)"


def step_times(log: Path) -> list[tuple[float, float]]:
    """(CPU-s, wall-s) after each fluid step, as the solver printed them."""
    return [(float(a), float(b)) for a, b in STEP.findall(log.read_text())]


def run(cfg: dict, case, steps: int, collisions: bool, x, tmp: Path, name: str) -> dict:
    cfg = {**cfg, "schedule": dict(cfg["schedule"])}
    base = plan.plan_case(case, cfg)
    cfg["schedule"] = {
        "warmup_tau": 0,
        "snapshot_every_tau": steps * base.dt / case.tau_p,
        "snapshots": 1,
        "baseline_snapshots": 0,
    }
    c = {
        **cfg,
        "backend": "dpmfoam" if collisions else "mppic",
        "solver": {**cfg["solver"], "tasks": 1},
    }
    c = config.validate(c)
    p = plan.plan_case(case, c)
    tmpl = dpmfoam.write_case(case, c, p, tmp / f"t-{name}", x, collisions=collisions)
    log = tmp / f"{name}.log"
    t0 = time.perf_counter()
    runner.run_case(tmpl, tmp / name, log)
    total = time.perf_counter() - t0
    times = step_times(log)
    (cpu0, wall0), (cpu1, wall1) = times[0], times[-1]
    n = len(times) - 1
    per_cpu = (cpu1 - cpu0) / n
    # DPMFoam's own collision sub-cycles per step (sized by its fastest particle: fewer than
    # the plan's count in a run from rest), from the runner's per-step record, over the same
    # steps as the CPU difference (the second to the last)
    rec = np.concatenate(
        [np.loadtxt(f, ndmin=2) for f in (tmp / name).glob(f"postProcessing/{runner.STEPS}/*/*")]
    )
    assert len(rec) == len(times), (len(rec), len(times))
    substeps = float(rec[np.argsort(rec[:, 0])][1:, 3].mean()) if collisions else 1.0
    par = c["cost"]
    predicted = cost.particle_step_s(par, c["backend"]) * case.n_particles * substeps + par[
        "cfd_cell_step_s"
    ] * math.prod(case.shape)
    return {
        "solver": name,
        "steps": len(times),
        "substeps": substeps,
        "planned_substeps": p.foam_subcycles if collisions else 1,
        "total_wall": total,
        # set-up, meshing and start-up: the run's wall time less its steps' wall time
        "startup_wall": total - len(times) * (wall1 - wall0) / n,
        "step_cpu": per_cpu,
        "step_wall": (wall1 - wall0) / n,
        "per_particle_step": per_cpu / (case.n_particles * substeps),
        "per_particle_sim_s": per_cpu / p.dt / case.n_particles,
        "predicted_step": predicted,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=None, help="scene name (default: the demo)")
    ap.add_argument("--steps", type=int, default=40, help="DPMFoam fluid steps")
    ap.add_argument("--mppic-steps", type=int, default=400, help="MPPICFoam fluid steps")
    args = ap.parse_args()
    cfg = config.validate(config.load(args.scene))
    case = config.cases(cfg)[0]
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    print(
        f"# {platform.machine()}, serial; case {case.name}: {case.n_particles} particles, "
        f"{case.shape} cells"
    )
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, collisions, steps in (
            ("DPMFoam", True, args.steps),
            ("MPPICFoam", False, args.mppic_steps),
        ):
            rows.append(run(cfg, case, steps, collisions, x, Path(tmp), name))
    print(
        "| solver | fluid steps (mean collision sub-cycles each) | run_case wall | "
        "set-up + start-up wall | CPU-s per fluid step | wall-s per fluid step | "
        "CPU-s per particle-step | CPU-s per particle per simulated s | cost model per fluid step |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ratio = r["step_cpu"] / r["predicted_step"]
        print(
            f"| {r['solver']} | {r['steps']} ({r['substeps']:.4g}; plan "
            f"{r['planned_substeps']}) | {r['total_wall']:.1f} s | "
            f"{startup(r['startup_wall'])} | {r['step_cpu']:.4g} | {r['step_wall']:.4g} | "
            f"{r['per_particle_step']:.3g} | {r['per_particle_sim_s']:.3g} | "
            f"{r['predicted_step']:.4g} (measured / model {ratio:.2f}) |"
        )
    dem, mp = rows
    print(
        f"DEM / MP-PIC per particle per simulated second: "
        f"{dem['per_particle_sim_s'] / mp['per_particle_sim_s']:.1f} (stepping only, CPU-s)"
    )


if __name__ == "__main__":
    main()
