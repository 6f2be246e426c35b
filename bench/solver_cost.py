"""Solver cost per particle per simulated second: DPMFoam (DEM collisions) vs MPPICFoam.

Both run the same generated case (the demo box by default) for the same number of fluid
steps, serially, side by side in one run. Run: .venv/bin/python bench/solver_cost.py
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

from coarsedrag import config, packing, runner
from coarsedrag.cases import dpmfoam, plan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scene", default=None, help="scene name (default: the demo)")
    ap.add_argument("--steps", type=int, default=20)
    args = ap.parse_args()
    cfg = config.validate(config.load(args.scene))
    cfg["schedule"] = {"warmup_tau": 0, "snapshot_every_tau": 1e-9, "snapshots": 1}
    case = config.cases(cfg)[0]
    base = plan.plan_case(case, config.validate(config.load(args.scene)))
    cfg["schedule"]["snapshot_every_tau"] = args.steps * base.dt / case.tau_p
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    print(
        f"# {platform.machine()}, serial; case {case.name}: {case.n_particles} particles, "
        f"{case.shape} cells, {p.total_steps} steps of {p.dt:.3g} s"
    )
    print(f"{'solver':<10} {'wall [s]':>9} {'s per particle per simulated s':>32}")
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, collisions in (("DPMFoam", True), ("MPPICFoam", False)):
            c = {
                **cfg,
                "backend": "dpmfoam" if collisions else "mppic",
                "solver": {**cfg["solver"], "tasks": 1},
            }
            tmpl = dpmfoam.write_case(case, c, p, Path(tmp) / f"t-{name}", x, collisions=collisions)
            t0 = time.perf_counter()
            runner.run_case(tmpl, Path(tmp) / name, Path(tmp) / f"{name}.log")
            wall = time.perf_counter() - t0
            per = wall / case.n_particles / p.end_time
            results[name] = per
            print(f"{name:<10} {wall:9.1f} {per:32.3g}")
    print(f"DEM / MP-PIC cost ratio: {results['DPMFoam'] / results['MPPICFoam']:.1f}")


if __name__ == "__main__":
    main()
