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

Fluid steps are the plan's for a fixed step. With OpenFOAM's adjustable step
(``solver.max_courant``) the step shrinks as clusters raise the largest gas speed in the box:
the model takes the steps per second to rise linearly over the warm-up from the plan's (its
step is the cap) to those of maxCo at ``cost.clustered_gas_speed_vt`` v_t and to stay there
through the snapshots (``interval_steps``; the figure is measured from a clustering run's
per-step record, ``read_steps``, by bench/clusters_summary.py). A restart chunk's queue time
is that of the costliest chunk.

A run longer than the queue's wall limit (``cost.max_runtime_h``, with the ``safety``
factor) is split into restart chunks that each end on a snapshot time; the workflow runs
them as successive jobs (see ``chunk_end_times``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import physics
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
    largest_chunk_share: float = 1.0  # the costliest chunk's share of the run

    @property
    def runtime_min_per_chunk(self) -> int:
        """The SLURM ``runtime`` [min] of one chunk (the costliest), safety factor included."""
        return max(10, math.ceil(60.0 * self.wall_hours * self.largest_chunk_share))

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
    cfd_steps = fluid_steps(case, cfg, plan)
    if backend == "dpmfoam":
        dem_steps = max(cfd_steps, _dpmfoam_subcycles(case, cfg, plan))
    else:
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
    intervals = plan.warmup_intervals + plan.snapshots
    chunks = min(max(1, math.ceil(wall_h / par["max_runtime_h"])), intervals)
    per = interval_steps(case, cfg, plan)

    weights = interval_core_s(case, cfg, plan)

    def share(n: int) -> float:
        """The costliest of ``n`` chunks' share of the run (fixed step: the mean chunk)."""
        if all(x == per[0] for x in per):
            return 1.0 / n
        ends = [0, *chunk_intervals(plan, n)]
        costs = [sum(weights[a:b]) for a, b in zip(ends[:-1], ends[1:], strict=True)]
        return max(costs) / sum(weights)

    # an adjustable step's later chunks take more steps: enough chunks that the costliest fits
    while chunks < intervals and wall_h * share(chunks) > par["max_runtime_h"]:
        chunks += 1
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
        share(chunks),
    )


def clustered_step(case: Case, cfg: Mapping[str, Any], plan: Plan) -> float | None:
    """The adjustable step once clusters have formed: ``max_courant dx / (k v_t)`` with
    ``k = cost.clustered_gas_speed_vt``, capped at the plan's step (OpenFOAM's maxDeltaT);
    None for a fixed step (no ``solver.max_courant``, or the cfdem backend)."""
    max_co = cfg["solver"].get("max_courant")
    if max_co is None or cfg["backend"] == "cfdem":
        return None
    v_t = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material)
    speed = float(cfg["cost"]["clustered_gas_speed_vt"]) * v_t
    return min(plan.dt, float(max_co) * case.cell_size / speed)


def interval_steps(case: Case, cfg: Mapping[str, Any], plan: Plan) -> list[float]:
    """The fluid steps of each snapshot interval of the run (warm-up ones first): the
    plan's for a fixed step; for the adjustable step the steps per second rise linearly
    over the warm-up from the plan's to the clustered step's (``clustered_step``: the record
    of the `clusters` run shows them rising from a few tau_p on, the step leaving the plan's
    cap long before the gas speed it would take a linear rise of the speed to) and stay at
    the clustered step's through the snapshot intervals."""
    n_warm, n = plan.warmup_intervals, plan.warmup_intervals + plan.snapshots
    dt_c = clustered_step(case, cfg, plan)
    if dt_c is None:
        return [float(plan.steps_per_snapshot)] * n
    ratio = plan.dt / dt_c  # the clustered steps per planned one
    out = []
    for i in range(n):
        if i < n_warm:  # the rate's mean over interval i of the warm-up's linear rise
            out.append(plan.steps_per_snapshot * (1.0 + (ratio - 1.0) * (i + 0.5) / n_warm))
        else:
            out.append(plan.steps_per_snapshot * ratio)
    return out


def interval_core_s(case: Case, cfg: Mapping[str, Any], plan: Plan) -> list[float]:
    """The model's core-seconds of each snapshot interval (warm-up ones first): its fluid
    steps (``interval_steps``) at the cell figure and its particle steps at the particle
    figure: one per fluid step for MP-PIC, the plan's collision steps for CFDEM, for DPMFoam
    its own sub-cycles at that interval's mean step (``physics.openfoam_subcycles``; an
    adjustable step's shorter steps need fewer sub-cycles each). Their sum is the estimate's
    core-seconds up to rounding."""
    par = {k: float(v) for k, v in cfg["cost"].items()}
    backend = str(cfg["backend"])
    cells = math.prod(case.shape)
    c_p = particle_step_s(par, backend) * case.n_particles
    per = interval_steps(case, cfg, plan)
    if backend == "dpmfoam":
        particle = [s * max(1.0, sub) for s, sub in zip(per, _interval_subcycles(case, cfg, plan),
                                                         strict=True)]  # fmt: skip
    else:
        particle = [s * (1 if backend == "mppic" else plan.collision_substeps) for s in per]
    return [
        c_p * d + par["cfd_cell_step_s"] * cells * s for d, s in zip(particle, per, strict=True)
    ]


def modelled_wall_s(
    case: Case, cfg: Mapping[str, Any], plan: Plan, times: list[float]
) -> list[float]:
    """The cost model's wall seconds, without its safety factor, from the start of the run
    to each of ``times`` [s]: the estimate's total shared out over the snapshot intervals in
    proportion to their cost (``interval_core_s``) and linearly within an interval. So a run
    can be set beside the model chunk by chunk, or up to the time a run still going has
    reached."""
    est = estimate(case, cfg, plan)
    total = est.wall_hours / float(cfg["cost"]["safety"]) * 3600.0
    per = interval_core_s(case, cfg, plan)
    span = plan.steps_per_snapshot * plan.dt
    cum = [0.0]
    for w in per:
        cum.append(cum[-1] + w)
    out = []
    for t in times:
        x = min(max(float(t) / span, 0.0), float(len(per)))
        i = min(int(x), len(per) - 1)
        out.append(total * (cum[i] + (x - i) * per[i]) / cum[-1])
    return out


@dataclass(frozen=True)
class ChunkCost:
    """One restart chunk of a run beside the cost model (``compare_chunks``): its span
    [s] (``to`` below ``end`` while the run is still in it), the per-step record's wall
    seconds over it and the model's, without its safety factor, over the same span."""

    chunk: int
    start: float
    to: float
    end: float
    record_s: float
    model_s: float
    steps: int = 0  # the record's fluid steps over the span

    @property
    def finished(self) -> bool:
        return self.to >= self.end * (1.0 - 1e-9)

    @property
    def ratio(self) -> float:
        return self.record_s / self.model_s

    def describe(self, tau_p: float, job_s: float | None = None) -> str:
        """As printed by the bench scripts; ``job_s``: the chunk's benchmark wall seconds
        (the whole job, start-ups included), shown for a finished chunk."""
        part = f"chunk {self.chunk} ({self.start / tau_p:.3g}-{self.to / tau_p:.3g} tau_p"
        part += ")" if self.finished else f" of {self.end / tau_p:.3g}, still going)"
        part += (
            f": record {self.record_s:.0f} s in {self.steps} steps, model {self.model_s:.0f} s "
            f"({self.ratio:.2f}x)"
        )
        if job_s is not None and self.finished:
            part += f"; job {job_s:.0f} s ({job_s / self.model_s:.2f}x)"
        return part


def compare_chunks(rec: StepRecord, case: Case, cfg: Mapping[str, Any], plan: Plan) -> list:
    """The run's restart chunks (the estimate's ``chunk_ends``) that the per-step record
    ``rec`` reaches into, each as a ``ChunkCost``; the last one up to the record's last time."""
    import numpy as np

    ends = [0.0, *estimate(case, cfg, plan).chunk_ends]
    reached = float(np.max(rec.t))
    mid = rec.t - rec.dt / 2  # a step belongs where its middle is: no rounding tolerance
    out = []
    for k in range(1, len(ends)):
        a, b = ends[k - 1], ends[k]
        idx = np.flatnonzero((mid > a) & (mid <= b))
        if idx.size == 0:
            continue
        # a record that starts inside the chunk (its first steps not kept) from its first step
        start = max(a, float(rec.t[idx[0]] - rec.dt[idx[0]]))
        to = min(b, reached)
        m0, m1 = modelled_wall_s(case, cfg, plan, [start, to])
        out.append(ChunkCost(k, start, to, b, float(rec.wall[idx].sum()), m1 - m0, idx.size))
    return out


def describe_reached(rec: StepRecord, case: Case, cfg: Mapping[str, Any], plan: Plan) -> str:
    """The whole per-step record beside the model up to the time it reached, as the bench
    scripts print it."""
    reached = float(rec.t.max())
    (m,) = modelled_wall_s(case, cfg, plan, [reached])
    return (
        f"to {reached / case.tau_p:.3g} tau_p (of {plan.end_time / case.tau_p:.3g}): record "
        f"{rec.wall_s:.0f} s wall in {rec.t.size} fluid steps and {rec.legs} legs, model "
        f"{m:.0f} s ({rec.wall_s / m:.2f}x)"
    )


def fluid_steps(case: Case, cfg: Mapping[str, Any], plan: Plan) -> int:
    """The fluid steps of the run (``interval_steps`` summed; never fewer than the plan's)."""
    return max(plan.total_steps, math.ceil(sum(interval_steps(case, cfg, plan)) - 1e-9))


def _interval_subcycles(case: Case, cfg: Mapping[str, Any], plan: Plan) -> list[int]:
    """DPMFoam's collision sub-cycles per fluid step in each snapshot interval: its own count
    (``physics.openfoam_subcycles`` at the expected impact speed) for the interval's mean
    step."""
    solver = cfg["solver"]
    v_t = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material)
    u_ref = solver["impact_speed_vt"] * v_t
    interval = plan.steps_per_snapshot * plan.dt
    return [
        physics.openfoam_subcycles(
            case.d_p, case.material, interval / steps, u_ref, solver["collision_resolution_steps"]
        )
        for steps in interval_steps(case, cfg, plan)
    ]


def _dpmfoam_subcycles(case: Case, cfg: Mapping[str, Any], plan: Plan) -> int:
    """DPMFoam's collision sub-cycles over the run (``_interval_subcycles`` times each
    interval's steps, summed)."""
    per = interval_steps(case, cfg, plan)
    sub = _interval_subcycles(case, cfg, plan)
    return math.ceil(sum(s * n for s, n in zip(per, sub, strict=True)) - 1e-9)


@dataclass(frozen=True)
class StepRecord:
    """The runner's per-step record of one run, all legs joined: per fluid step its end time,
    step, CPU and wall seconds (the master rank's ExecutionTime / ClockTime increments),
    collision sub-cycles and printed Courant maximum."""

    t: Any
    dt: Any
    cpu: Any
    wall: Any
    subcycles: Any
    courant: Any
    legs: int

    @property
    def wall_s(self) -> float:
        return float(self.wall.sum())

    @property
    def cpu_s(self) -> float:
        return float(self.cpu.sum())


def read_steps(files: list[Path], starts: list[float] | None = None) -> StepRecord:
    """Join the legs of a per-step record (``postProcessing/coarsedrag.steps/<start>/
    steps.dat``: Time, ExecutionTime, ClockTime, sub-cycles, Courant max; each leg's clocks
    count from its own start). A leg killed after its last write is rerun from that write,
    so each leg is cut at the next leg's start: the steps redone are counted once, the work
    lost is not counted (it is not what the model estimates). The last leg is kept whole (a
    run still going, or one killed for good: its steps past the last write count). ``legs``:
    the legs that kept a step. ``starts``: each file's leg
    start where the files are not named ``<start>/steps.dat`` (committed copies)."""
    import numpy as np

    legs = []
    for k, f in enumerate(files):
        with warnings.catch_warnings():  # a leg that wrote no step: its header alone
            warnings.simplefilter("ignore", UserWarning)
            rec = np.loadtxt(f, ndmin=2)
        if rec.size == 0:
            continue
        if rec.ndim != 2 or rec.shape[1] < 5:
            raise ValueError(f"{f}: expected 5 columns per step (Time ExecutionTime ...)")
        # a leg rerun from the same start appends to its file: its clock starts again
        step = np.diff(rec, axis=0)
        back = (step[:, 0] <= 0) | (step[:, 1] < 0) | (step[:, 2] < 0)
        cuts = [0, *(np.flatnonzero(back) + 1), len(rec)]
        start = float(f.parent.name) if starts is None else float(starts[k])
        legs += [(start, rec[a:b]) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]
    legs.sort(key=lambda leg: leg[0])  # stable: reruns of one start stay in order
    parts = []
    for k, (start, rec) in enumerate(legs):
        nxt = legs[k + 1][0] if k + 1 < len(legs) else math.inf
        # the first row's increments count from the leg's start (time and clocks at 0)
        prev = np.vstack([[start, 0.0, 0.0, 1.0, 0.0], rec])
        keep = rec[:, 0] <= nxt * (1.0 + 1e-12)
        inc = np.diff(prev, axis=0)[keep]
        if keep.any():
            parts.append((rec[keep], inc))
    if not parts:
        raise ValueError("no per-step record: " + ", ".join(str(f) for f in files[:3]))
    rec = np.concatenate([p[0] for p in parts])
    inc = np.concatenate([p[1] for p in parts])
    return StepRecord(
        rec[:, 0],
        inc[:, 0],
        inc[:, 1],
        inc[:, 2],
        np.maximum(rec[:, 3], 1.0),
        rec[:, 4],
        len(parts),
    )


def estimate_case(case: Case, cfg: Mapping[str, Any]) -> Estimate:
    from .cases.plan import plan_case

    return estimate(case, cfg, plan_case(case, cfg))


# a restart chunk's Snakemake job shorter than this [s] found its chunk already run (a resumed
# or extended run's no-op job): the bench scripts leave its benchmark file out
NOOP_JOB_S = 60.0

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


def chunk_intervals(plan: Plan, chunks: int) -> list[int]:
    """The snapshot interval (warm-up ones included) each of ``chunks`` restart chunks ends
    at: the intervals shared out as evenly as whole intervals allow."""
    intervals = plan.warmup_intervals + plan.snapshots
    chunks = max(1, min(int(chunks), intervals))
    return [round(intervals * (k + 1) / chunks) for k in range(chunks)]


def chunk_end_times(plan: Plan, chunks: int) -> list[float]:
    """End times of ``chunks`` restart chunks (``chunk_intervals``); the last ends at the
    end time."""
    return [e * plan.steps_per_snapshot * plan.dt for e in chunk_intervals(plan, chunks)]
