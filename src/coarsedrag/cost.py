"""Cost model: core-hours, wall time and memory of a case before it is submitted.

    core_seconds = c_dem * N * DEM_steps + c_cfd * cells * CFD_steps
    memory       = m_particle * N + m_cell * cells  (+ a fixed base per rank)

``c_dem`` is core-seconds per particle per DEM step, per backend (``cost.
dem_particle_step_s`` for the coupled CFDEMcoupling code, calibrated on the paper's run;
``dpmfoam_particle_step_s`` and ``mppic_particle_step_s`` measured here by
``bench/solver_cost.py`` and the clusters scenes), ``c_cfd`` core-seconds per cell per
fluid step (``bench/cost_model.py``); all in the configuration's ``cost`` section so a
site can put its own figures there. DEM steps are the collision-resolving
steps of the plan (``cases.cfdem.dem_steps``) for CFDEM; for DPMFoam the sub-cycles it counts
itself once its fastest particle moves at the plan's impact speed (``Plan.foam_subcycles``,
``physics.openfoam_subcycles``: what a clustered run reaches); MPPICFoam takes one
particle step per fluid step.

A run longer than the queue's wall limit (``cost.max_runtime_h``, with the ``safety``
factor) is split into restart chunks that each end on a snapshot time; the workflow runs
them as successive jobs (see ``chunk_end_times``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .cases.plan import Plan
from .config import Case


@dataclass(frozen=True)
class Estimate:
    case: str
    backend: str
    tasks: int
    n_particles: int
    cells: int
    cfd_steps: int
    dem_steps: int
    core_hours: float
    wall_hours: float
    mem_mb_per_task: float
    chunks: int
    chunk_ends: tuple[float, ...]

    @property
    def runtime_min_per_chunk(self) -> int:
        """The SLURM ``runtime`` [min] of one chunk, with the safety factor included."""
        return max(10, math.ceil(60.0 * self.wall_hours / self.chunks))

    def describe(self) -> str:
        return (
            f"cost estimate {self.case} ({self.backend}, {self.tasks} tasks): "
            f"{self.n_particles} particles x {self.dem_steps} DEM steps, {self.cells} cells x "
            f"{self.cfd_steps} fluid steps -> {self.core_hours:.4g} core-h, "
            f"{self.wall_hours:.4g} h wall (with safety), {self.mem_mb_per_task:.0f} MB per task, "
            f"{self.chunks} chunk(s) of {self.runtime_min_per_chunk} min"
        )


def particle_step_s(par: Mapping[str, Any], backend: str) -> float:
    """Core-seconds per particle per particle step of ``backend`` (the ``cost`` section)."""
    return float(par.get(f"{backend}_particle_step_s", par["dem_particle_step_s"]))


def estimate(case: Case, cfg: Mapping[str, Any], plan: Plan) -> Estimate:
    """The cost of ``case`` under ``plan`` with the (validated) config's cost figures."""
    par = {k: float(v) for k, v in cfg["cost"].items()}
    backend = str(cfg["backend"])
    tasks = int(cfg["solver"]["tasks"])
    per_step = {"mppic": 1, "dpmfoam": plan.foam_subcycles}.get(backend, plan.collision_substeps)
    cfd_steps = plan.total_steps
    dem_steps = cfd_steps * per_step
    cells = math.prod(case.shape)
    n = case.n_particles
    core_s = (
        particle_step_s(par, backend) * n * dem_steps + par["cfd_cell_step_s"] * cells * cfd_steps
    )
    wall_h = par["safety"] * core_s / 3600.0 / tasks
    mem = (
        par["mem_base_mb_per_task"]
        + (par["mem_particle_bytes"] * n + par["mem_cell_bytes"] * cells)
        / tasks
        / 1e6
        * par["safety"]
    )
    chunks = max(1, math.ceil(wall_h / par["max_runtime_h"]))
    chunks = min(chunks, plan.warmup_intervals + plan.snapshots)
    return Estimate(
        case.name,
        backend,
        tasks,
        n,
        cells,
        cfd_steps,
        dem_steps,
        core_s / 3600.0,
        wall_h,
        mem,
        chunks,
        tuple(chunk_end_times(plan, chunks)),
    )


def estimate_case(case: Case, cfg: Mapping[str, Any]) -> Estimate:
    from .cases.plan import plan_case

    return estimate(case, cfg, plan_case(case, cfg))


COLUMNS = (
    "case backend tasks n_particles cells cfd_steps dem_steps core_hours wall_hours "
    "mem_mb_per_task chunks runtime_min_per_chunk"
).split()


def table(cfg: Mapping[str, Any]) -> list[dict[str, Any]]:
    from .config import cases

    return [
        {c: getattr(e, c) for c in COLUMNS}
        for e in (estimate_case(case, cfg) for case in cases(cfg))
    ]


def format_table(rows: list[dict[str, Any]]) -> str:
    def cell(v: Any) -> str:
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    lines = ["\t".join(COLUMNS)] + ["\t".join(cell(r[c]) for c in COLUMNS) for r in rows]
    return "\n".join(lines) + "\n"


def _sig3(v: float) -> str:
    """Three significant figures with thousands separators: 25.7, 128, 1,540."""
    if v == 0 or not math.isfinite(v):
        return f"{v:g}"
    r = float(f"{v:.3g}")
    decimals = max(0, 2 - math.floor(math.log10(abs(r))))
    return f"{r:,.{decimals}f}"


def format_markdown(rows: list[dict[str, Any]], max_runtime_h: float, safety: float) -> str:
    """The table as the README shows it (``coarsedrag cost SCENE --markdown``): particles in
    millions, core-hours without the safety factor, wall hours per case with it."""
    lines = [
        f"| case | particles | fluid steps | DEM steps | core-hours | wall h (×{safety:g}) "
        f"| chunks of ≤ {max_runtime_h:g} h |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['case']} | {r['n_particles'] / 1e6:.1f} M | {r['cfd_steps']:,} "
            f"| {r['dem_steps']:,} | {round(r['core_hours']):,} | {_sig3(r['wall_hours'])} "
            f"| {r['chunks']} |"
        )
    return "\n".join(lines) + "\n"


def write_table(cfg: Mapping[str, Any], out: Path) -> Path:
    from .atomic import output

    with output(out) as tmp:
        tmp.write_text(format_table(table(cfg)))
    return Path(out)


def chunk_end_times(plan: Plan, chunks: int) -> list[float]:
    """End times of ``chunks`` restart chunks: the run's snapshot intervals (warm-up ones
    included) shared out as evenly as whole intervals allow; the last ends at the end time."""
    intervals = plan.warmup_intervals + plan.snapshots
    chunks = max(1, min(int(chunks), intervals))
    ends = [round(intervals * (k + 1) / chunks) for k in range(chunks)]
    return [e * plan.steps_per_snapshot * plan.dt for e in ends]
