"""Measure the cost model's figures on this machine and compare with the paper.

* c_dem: core-seconds per particle per DEM step -- Debian's LIGGGHTS running a generated
  cfdem case's DEM set-up (in.liggghts_init packing, then in.liggghts_run without the CFD
  coupling, real Hertz contacts at the case's DEM step) serially;
* c_cfd: core-seconds per cell per fluid step -- pimpleFoam (the PIMPLE algorithm
  cfdemSolverPimple is built on) on the generated CFD mesh, from a disturbed gas field.

Then the paper's cases are estimated with these figures, next to the paper's own figure
(>150 h on 256 cores for the 31.5 million particle case). Run:
    .venv/bin/python bench/cost_model.py [--size 24 24 48] [--phi 0.3] [--steps 2000]
"""

from __future__ import annotations

import argparse
import platform
import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from coarsedrag import config, cost, foamdict, runner
from coarsedrag.cases import cfdem, plan


def _case(size: list[int], phi: float) -> tuple[dict, config.Case]:
    cfg = config.load("paper")
    cfg["domain"]["size_dp"] = size
    cfg["cases"] = [{"d_p": 75.0e-6, "phi": phi}]
    cfg["solver"]["tasks"] = 1
    cfg["analysis"]["filter_cells"] = [1]
    cfg = config.validate(cfg)
    return cfg, config.cases(cfg)[0]


def measure_dem(cfg: dict, case: config.Case, work: Path) -> float:
    """LIGGGHTS' own loop timings of the generated in.liggghts_init: the shake runs with all
    N particles present are a granular gas at ~0.3 m/s (of order v_t) with Hertz contacts."""
    p = plan.plan_case(case, cfg)
    cfdem.write_case(case, cfg, p, work)
    dem = work / "DEM"
    subprocess.run(
        ["liggghts", "-in", "in.liggghts_init", "-log", "log.init"],
        cwd=dem,
        check=True,
        capture_output=True,
    )
    loops = re.findall(
        r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms",
        (dem / "log.init").read_text(),
    )
    shakes = [(float(t), int(s), int(n)) for t, s, n in loops if int(s) > 1]
    shakes = [x for x in shakes if x[2] >= case.n_particles][:-1]  # not the damped relax
    if not shakes:
        raise RuntimeError(f"no full-count shake run in {dem / 'log.init'}")
    return sum(t for t, _, _ in shakes) / sum(s * n for _, s, n in shakes)


def measure_cfd(cfg: dict, case: config.Case, work: Path, steps: int) -> float:
    p = plan.plan_case(case, cfg)
    cfdem.write_case(case, cfg, p, work)
    cfd = work / "CFD"
    env = runner.foam_env()
    subprocess.run(["blockMesh"], cwd=cfd, check=True, capture_output=True, env=env)
    n = int(np.prod(case.shape))
    rng = np.random.default_rng(0)
    u = 0.05 * rng.standard_normal((n, 3))
    body = "\n".join(f"({a:.6g} {b:.6g} {c:.6g})" for a, b, c in u)
    foamdict.write(
        cfd / "0" / "U",
        {
            "dimensions": "[0 1 -1 0 0 0 0]",
            "internalField": f"nonuniform List<vector>\n{n}\n(\n{body}\n)",
            "boundaryField": {p: {"type": "cyclic"} for p in cfdem.PATCHES},
        },
        cls="volVectorField",
    )
    control = (cfd / "system" / "controlDict").read_text()
    control = control.replace("startFrom       latestTime", "startFrom       startTime")
    control = re.sub(r"(?m)^endTime\s+[^;]+;", f"endTime {steps * p.dt!r};", control)
    control = re.sub(r"(?m)^writeInterval\s+[^;]+;", f"writeInterval {10 * steps};", control)
    (cfd / "system" / "controlDict").write_text(control)
    t0 = time.perf_counter()
    subprocess.run(["pimpleFoam"], cwd=cfd, check=True, capture_output=True, env=env)
    wall = time.perf_counter() - t0
    return wall / n / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--size", type=int, nargs=3, default=[24, 24, 48])
    ap.add_argument("--phi", type=float, default=0.3)
    ap.add_argument("--cfd-size", type=int, nargs=3, default=[96, 96, 192])
    ap.add_argument("--cfd-steps", type=int, default=50)
    args = ap.parse_args()
    cfg, case = _case(args.size, args.phi)
    with tempfile.TemporaryDirectory() as tmp:
        c_dem = measure_dem(cfg, case, Path(tmp) / "dem")
        cfg2, case2 = _case(args.cfd_size, 0.02)
        c_cfd = measure_cfd(cfg2, case2, Path(tmp) / "cfd", args.cfd_steps)
    print(f"# {platform.machine()} {platform.processor() or ''}, serial")
    print(
        f"c_dem = {c_dem:.3g} core-s per particle per DEM step (LIGGGHTS alone, "
        f"{case.n_particles} particles, phi = {args.phi})"
    )
    print(
        f"c_cfd = {c_cfd:.3g} core-s per cell per fluid step (pimpleFoam, "
        f"{int(np.prod(case2.shape))} cells, {args.cfd_steps} steps)"
    )
    # the paper's own set-up: the coupled CFDEM code (the scene runs DPMFoam by default,
    # whose cost figure is its own, bench/solver_cost.py), with LIGGGHTS' standalone cost
    paper = config.validate({**config.load("paper"), "backend": "cfdem"})
    paper["cost"] = {**paper["cost"], "dem_particle_step_s": c_dem, "cfd_cell_step_s": c_cfd}
    print("\n# the paper scene as cfdem with these figures (256 tasks):")
    print(cost.format_table(cost.table(paper)), end="")
    big = next(r for r in cost.table(paper) if r["case"] == "d75_phi0.300")
    implied = (150 * 256 * 3600 - c_cfd * big["cells"] * big["cfd_steps"]) / (
        big["n_particles"] * big["dem_steps"]
    )
    print(
        f"coupled cost per particle per DEM step implied by the paper's 150 h: {implied:.3g} "
        "core-s (the default cost.dem_particle_step_s)"
    )
    print(
        f"\n31.7 M particle case: {big['core_hours']:.4g} core-h = "
        f"{big['core_hours'] / 256:.3g} h on 256 cores (paper: > 150 h on 256 cores, i.e. the "
        f"coupled code costs {150 * 256 / big['core_hours']:.2g}x these standalone figures)"
    )


if __name__ == "__main__":
    main()
