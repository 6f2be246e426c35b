"""Does MPPICFoam form clusters? One periodic box, several particle-phase settings, each run
for real (LIGGGHTS packing, MPPICFoam on one core) and measured snapshot by snapshot with
``coarsedrag.structure.heterogeneity``: phi std at the grid and after box filters against
the Poisson value of a random suspension, the lateral correlation length, a profile pinned
to the jump patch, the domain-mean slip over Wen & Yu at <phi>.

    .venv/bin/python bench/mppic_clustering.py [--size 45] [--tau 12] [--out DIR]

Prints one table row per setting and snapshot time and writes ``mppic_clustering.csv``.
Defaults: 50 um, <phi> = 0.1, a 45 x 45 x 180 d_p box (2 x 2 x 8 v_t^2/g; 15 x 15 x 60
cells of 3 d_p; 69,614 particles), 12 tau_p, a snapshot every tau_p. Not yet run as a
whole (the README quotes none of its output); each setting is minutes of one core.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import pandas as pd

from coarsedrag import config, runner, snapshot, stages, structure
from coarsedrag.readers import openfoam

SETTINGS = {
    # the set-up before the collision surrogates: stiff stress, no damping, no isotropy
    "pSolid 10, no surrogates": {
        "p_solid": 10.0,
        "eps": 1e-7,
        "damping": "none",
        "isotropy": "none",
    },
    "pSolid 10, damping + isotropy": {"p_solid": 10.0},
    "pSolid 1, damping + isotropy": {"p_solid": 1.0},
    "pSolid 0.1, damping + isotropy": {"p_solid": 0.1},
}


def scene(size: int, tau: float, mppic: dict, cfl: float) -> dict:
    cfg = config.load("demo")
    cfg["backend"] = "mppic"
    cfg["cases"] = [{"d_p": 50e-6, "phi": 0.1}]
    cfg["domain"] = {"size_dp": [size, size, 4 * size], "cell_dp": 3}
    cfg["schedule"] = {"warmup_tau": 1, "snapshot_every_tau": 1, "snapshots": int(tau) - 1,
                       "baseline_snapshots": 0}  # fmt: skip
    cfg["solver"]["tasks"] = 1
    cfg["solver"]["cfl"] = cfl
    cfg["solver"]["mppic"] = {**cfg["solver"].get("mppic", {}), **mppic}
    return config.validate(cfg)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=45, help="lateral box edge in d_p")
    ap.add_argument("--tau", type=float, default=12, help="simulated tau_p")
    ap.add_argument("--cfl", type=float, default=0.2)
    ap.add_argument("--out", type=Path, default=Path("results/bench/mppic_clustering"))
    ap.add_argument("--only", nargs="*", default=None, help="setting names to run")
    args = ap.parse_args()
    rows = []
    for name, mppic in SETTINGS.items():
        if args.only and name not in args.only:
            continue
        cfg = scene(args.size, args.tau, mppic, args.cfl)
        case = config.cases(cfg)[0]
        work = args.out / name.replace(" ", "_").replace(",", "").replace("+", "and")
        tmpl, run = work / "template", work / "run"
        if not tmpl.exists():
            stages.generate_case(cfg, case.name, tmpl, log=open(work.with_suffix(".gen.log"), "w"))
        start = time.perf_counter()
        error = ""
        try:
            runner.run_case(tmpl, run, work / "solver.log", tasks=1, progress=sys.stderr)
        except runner.SolverError as exc:
            error = str(exc)
        wall = time.perf_counter() - start
        meta = openfoam.case_metadata(run)
        for k, t in enumerate(meta["snapshot_times"], start=1):
            try:
                s = snapshot.read(stages.convert(run, k, work / f"{k:03d}.h5", scene="bench"))
            except Exception:  # a run that stalled has no later times
                break
            h = structure.heterogeneity(s)
            row = {"setting": name, "t_over_tau": t / case.tau_p, "wall_s": round(wall),
                   "phi_std_over_poisson": h["phi_std"] / h["phi_std_poisson"],
                   "corr_length_cells": h["correlation_length_cells"],
                   "pinned": h["pinned_to_jump"], "slip_over_wen_yu": h["slip_over_wen_yu"],
                   "error": error[:80]}  # fmt: skip
            for f in h["filtered"]:
                row[f"filtered_{f['width']}_over_poisson"] = f["ratio"]
            rows.append(row)
            print(" ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in row.values()))
    table = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "mppic_clustering.csv", index=False)
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
