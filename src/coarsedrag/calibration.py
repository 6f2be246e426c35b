"""This machine's speed against the cost model, measured now (``coarsedrag cost SCENE
--measure``).

The cost model's figures (the ``cost`` section) were measured on the development machine;
machines of the same kind ran the same solver job between 0.5x and 1.8x the model's time
on different days (README, the fresh-clone timings). So before sizing a long run, run a
few fluid steps of the scene's own case, from rest, with its own solver and rank count,
and set the solver's CPU seconds per step and rank (the master rank's ExecutionTime, the
first step -- start-up -- left out) beside the model's for the same steps: the ratio scales
the model's wall time to this machine. The case is packed at random (numpy), not by
LIGGGHTS: the stepping cost does not depend on how the particles were placed.

What it cannot see: a suspension that clusters costs more per step than the homogeneous
start it measures (the `clusters` run's per-step record: 1.1-1.2 CPU-s per step and rank in
its first two legs, 1.0-2.4 in the halves of its legs after 10 tau_p), and a machine whose
speed changes in spells during the run.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from . import config, cost, packing, runner
from .cases import dpmfoam, plan
from .config import Case


@dataclass(frozen=True)
class Measurement:
    case: str
    backend: str
    tasks: int
    steps: int  # the steps measured (the run's first step, its start-up, left out)
    cpu_per_step: float  # the master rank's CPU-s per fluid step
    model_per_step: float  # the model's core-s per fluid step and rank, same sub-cycles
    subcycles: float  # DPMFoam's mean collision sub-cycles per measured step (1: MP-PIC)
    wall_s: float  # the solver run's wall time: meshing, decomposition, start-up included

    @property
    def ratio(self) -> float:
        return self.cpu_per_step / self.model_per_step

    def describe(self, est: cost.Estimate, safety: float) -> str:
        model_h = est.wall_hours / safety
        return (
            f"{self.case}: {self.steps} steps of {self.backend} on {self.tasks} rank(s) from "
            f"rest took {self.cpu_per_step:.4g} CPU-s per step and rank against the model's "
            f"{self.model_per_step:.4g} ({self.ratio:.2f}x; measured in {self.wall_s:.0f} s): "
            f"the model's {model_h:.3g} wall-hours without its safety factor would be "
            f"{model_h * self.ratio:.3g} here now, {model_h * self.ratio * safety:.3g} with it"
        )


def default_steps(case: Case, cfg: Mapping[str, Any], seconds: float = 30.0) -> int:
    """Steps for about ``seconds`` of stepping at the model's figures (10 to 400)."""
    p = plan.plan_case(case, cfg)
    per = model_per_step(case, cfg, p.foam_subcycles if cfg["backend"] == "dpmfoam" else 1.0)
    return int(min(400, max(10, math.ceil(seconds / per))))


def model_per_step(case: Case, cfg: Mapping[str, Any], subcycles: float) -> float:
    """The model's core-seconds per fluid step and rank at ``subcycles`` particle steps."""
    par = cfg["cost"]
    core = cost.particle_step_s(par, str(cfg["backend"])) * case.n_particles * subcycles + float(
        par["cfd_cell_step_s"]
    ) * math.prod(case.shape)
    return core / int(cfg["solver"]["tasks"])


def measure(
    case: Case, cfg: Mapping[str, Any], steps: int, work: Path, progress: TextIO = sys.stderr
) -> Measurement:
    """Run ``steps`` + 1 fluid steps of ``case`` from rest in ``work`` (the scene's backend,
    dpmfoam or mppic, and rank count) and set their cost beside the model's."""
    backend = str(cfg["backend"])
    if backend not in ("dpmfoam", "mppic"):
        raise ValueError(f"--measure runs DPMFoam or MPPICFoam cases, not backend {backend!r}")
    if steps < 1:
        raise ValueError(f"--steps must be at least 1, not {steps}")
    base = plan.plan_case(case, cfg)
    c = config.validate(
        {
            **cfg,
            "schedule": {
                "warmup_tau": 0,
                "snapshot_every_tau": (steps + 1) * base.dt / case.tau_p,
                "snapshots": 1,
                "baseline_snapshots": 0,
            },
            "solver": {**cfg["solver"], "drive_correction": False, "restart_every": 0},
        }
    )
    p = plan.plan_case(case, c, dt=base.dt)  # the scene's own step
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    tmpl = dpmfoam.write_case(case, c, p, work / "template", x, collisions=backend == "dpmfoam")
    tasks = int(c["solver"]["tasks"])
    t0 = time.perf_counter()
    runner.run_case(tmpl, work / "run", work / "log.txt", tasks=tasks, progress=progress)
    wall = time.perf_counter() - t0
    rec = cost.read_steps(sorted((work / "run" / "postProcessing" / runner.STEPS).glob("*/*")))
    if len(rec.cpu) < 2:
        raise RuntimeError(f"{work}: the solver wrote {len(rec.cpu)} step(s); need 2 or more")
    cpu = np.asarray(rec.cpu[1:], float)  # per-step increments, the first (start-up) left out
    sub = float(np.mean(rec.subcycles[1:])) if backend == "dpmfoam" else 1.0
    return Measurement(
        case.name,
        backend,
        tasks,
        len(cpu),
        float(cpu.mean()),
        model_per_step(case, c, sub),
        sub,
        wall,
    )
