"""Physics validation of the DPMFoam set-up against the drag law it is configured with: the
cases and what they measure, shared by ``tests/test_validation.py`` (which asserts the
README's tolerances) and ``bench/validation.py`` (which prints the figures the README quotes).

Each function builds a small DPMFoam case in ``work``, runs it and returns what was measured
as a plain dict (numbers, lists of numbers per snapshot), so that a test and the benchmark
read one and the same measurement. :func:`drag_against_transfer` and :func:`momentum_budget`
instead run a copy of any run's write on for a few steps (:func:`run_on`): what a snapshot's
drag is, and where the particles' weight goes (``bench/drag_transfer.py``,
``bench/mppic_momentum.py``).
"""

from __future__ import annotations

import re
import shutil
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from . import checks, config, drive, filtering, packing, physics, runner
from .cases import dpmfoam, plan
from .readers import openfoam


def smoke_case(
    directory: Path,
    *,
    tasks: int,
    schedule: dict,
    domain: dict | None = None,
    solver: dict | None = None,
    seed: int = 1,
):
    """The smoke case (its box changed by ``domain``, its solver settings by ``solver``) with
    ``schedule`` and ``tasks`` ranks, randomly packed (``seed``), written as a DPMFoam
    template in ``directory``: (config, case, plan, template directory)."""
    cfg = config.load("smoke")
    cfg["solver"] = {**cfg.get("solver", {}), **(solver or {}), "tasks": tasks}
    cfg["schedule"] = dict(schedule)
    if domain is not None:
        cfg["domain"] = dict(domain)
    cfg = config.validate(cfg)
    case = config.cases(cfg)[0]
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=seed)
    return cfg, case, p, dpmfoam.write_case(case, cfg, p, Path(directory), x)


def wen_yu_slip(case: config.Case, phi: float) -> float:
    """The slip at which DPMFoam's drag (model B) carries one particle's buoyant weight
    (gas buoyancy: its ``gravity`` force)."""
    return physics.wen_yu_terminal_velocity(case.d_p, phi, case.material, model="B")


def _seen_slip(s) -> float:
    """The mean vertical slip the particles see: gas of their own cell minus their velocity
    (what DPMFoam's drag uses, ``cell`` interpolation)."""
    return float((filtering.interpolate(s.u_g, s.x, s.spacing, "cell") - s.v)[:, 2].mean())


def single_particle(work: Path) -> dict[str, Any]:
    """One 75 um particle in a periodic box of 80 d_p, cells of 20 d_p, for 6 tau_p.

    DPMFoam's particle feels WenYuDrag (model B at the voidage of its cell) with the gas
    velocity of its cell and gravity with gas buoyancy, so its slip against the gas of its
    cell must settle at the speed where that drag balances m g (1 - rho_g/rho_p). (It falls
    about six box lengths on the way, through the periodic z faces again and again.)
    Returns the slip at each snapshot, the expected one, and the per-case check's verdict.
    """
    work = Path(work)
    d = 75e-6
    cfg = config.load("smoke")
    vp = physics.particle_volume(d)
    cfg["cases"] = [{"d_p": d, "phi": vp / (80 * d) ** 3}]
    cfg["domain"] = {"size_dp": [80, 80, 80], "cell_dp": 20}
    cfg["analysis"]["filter_cells"] = [1]
    cfg["analysis"]["parcel_sizes"] = [1]
    cfg["solver"]["tasks"] = 1
    cfg["schedule"] = {"warmup_tau": 5.0, "snapshot_every_tau": 0.5, "snapshots": 3}
    cfg = config.validate(cfg)
    case = config.cases(cfg)[0]
    p = plan.plan_case(case, cfg)
    start = np.array([[0.5, 0.5, 0.5]]) * np.asarray(case.lengths)
    tmpl = dpmfoam.write_case(case, cfg, p, work / "tmpl", start)
    runner.run_case(tmpl, work / "run", work / "log.txt")
    # model B at the voidage of the particle's own cell
    expected = physics.wen_yu_terminal_velocity(d, vp / case.cell_size**3, case.material, model="B")
    slips, snaps, inside = [], [], True
    for t in p.snapshot_times:
        s = openfoam.read_snapshot(work / "run", t)
        snaps.append(s)
        ijk = np.floor(s.x[0] / s.spacing).astype(int)
        slips.append(float(s.u_g[tuple(ijk)][2] - s.v[0, 2]))
        inside &= bool(s.n_particles == 1 and np.all((s.x >= 0) & (s.x < s.lengths)))
    result = checks.case_checks(snaps, "cell")
    return {
        "n_particles": case.n_particles,
        "v_t": case.v_t,
        "expected": float(expected),
        "slips": slips,
        "inside": inside,
        "steady": bool(result.steady),
        "budget_error": float(result.budget_error),
        "message": result.message,
    }


def per_cell_mismatch(s, drag: np.ndarray, transfer: np.ndarray, dt: float):
    """rms of (drag summed per cell - the solver's transfer) / rms transfer, over every cell
    and over the cells that no particle can have entered or left during the step (no particle
    within 1.5 |v| dt of a face of the cell, on either side); and how many such cells."""
    ijk = np.floor(s.x / s.spacing).astype(int)
    per_cell = np.zeros(s.shape)
    np.add.at(per_cell, tuple(ijk.T), drag)
    reach = 1.5 * np.abs(s.v) * dt
    touched = np.zeros(s.shape, bool)
    for corner in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3):
        other = np.floor((s.x + corner * reach) / s.spacing).astype(int) % np.array(s.shape)
        near = np.any(other != ijk, axis=1)
        touched[tuple(other[near].T)] = True
        touched[tuple(ijk[near].T)] = True

    def rms(mask):
        return float(
            np.sqrt(np.mean((per_cell - transfer)[mask] ** 2) / np.mean(transfer[mask] ** 2))
        )

    everywhere = np.ones(s.shape, bool)
    return rms(everywhere), rms(~touched), int((~touched).sum())


def homogeneous_suspension(work: Path, *, tasks: int = 2, seed: int = 1) -> dict[str, Any]:
    """660 particles at <phi> = 0.1 in the smoke box, ``tasks`` ranks, to 2 tau_p.

    Measures the slip the particles see against Wen & Yu (model B) at <phi> and at each
    particle's own cell phi, the domain-mean slip, the momentum budget (drag over the
    buoyant weight; the mixture-momentum rate before and after the drive correction at the
    end of the warm-up), and the drag recomputed from each snapshot against what the solver
    transferred to the gas in that step (``kinematicCloud:UTrans``), in total and per cell.
    """
    work = Path(work)
    schedule = {"warmup_tau": 1.5, "snapshot_every_tau": 0.25, "snapshots": 2}
    schedule["baseline_snapshots"] = 0  # this case is about the steady slip
    _, case, p, tmpl = smoke_case(work / "tmpl", tasks=tasks, schedule=schedule, seed=seed)
    run = work / "run"
    runner.run_case(tmpl, run, work / "log.txt", tasks=tasks)
    expected = wen_yu_slip(case, case.phi)
    snaps = [openfoam.read_snapshot(run, t) for t in p.snapshot_times]
    seen = [_seen_slip(s) for s in snaps]
    own, weighted = [], []
    for s in snaps:
        phi_cell = np.round(filtering.interpolate(s.phi, s.x, s.spacing, "cell"), 8)
        weighted.append(float(phi_cell.mean()))
        values, inverse = np.unique(phi_cell, return_inverse=True)
        own.append(float(np.array([wen_yu_slip(case, v) for v in values])[inverse].mean()))
    budget = checks.case_checks(snaps, "cell")
    corrections = drive.read_log(run)
    rate = runner.mixture_rate(run)
    total, every, clean, n_clean = [], [], [], []
    for t, s in zip(p.snapshot_times, snaps, strict=True):
        transfer = -openfoam.read_momentum_transfer(run, t)[..., 2] / p.dt
        drag = checks.solver_drag(s, "cell")[:, 2]
        total.append(float(drag.sum() / transfer.sum()))
        e, c, n = per_cell_mismatch(s, drag, transfer, p.dt)
        every.append(e)
        clean.append(c)
        n_clean.append(n)
    return {
        "n_particles": case.n_particles,
        "cells": int(np.prod(snaps[0].shape)),
        "expected": float(expected),
        "seen": seen,
        "own": own,
        "weighted_phi": weighted,
        "domain": [float(s.mean_slip()[2]) for s in snaps],
        "drag_over_weight": [float(v) for v in budget.drag_over_weight],
        "warmup_end": p.warmup_intervals * p.steps_per_snapshot * p.dt,
        "corrections": corrections,
        "rate": None if rate is None else {"t0": rate.t0, "rate": rate.rate},
        "drag_over_transfer": total,
        "per_cell_every": every,
        "per_cell_clean": clean,
        "clean_cells": n_clean,
    }


def initial_slip(work: Path, cell_dp: int) -> dict[str, Any]:
    """2640 particles at <phi> = 0.1 in a 24^3 d_p box on cells of ``cell_dp`` d_p, DPMFoam
    with the collisions switched off (a random suspension barely collides in its first half
    tau_p; it isolates the drag law and the drive, and makes the run take seconds instead of
    the ~20 min the collision search costs on coarse cells). Snapshots at 0.25 and 0.5 tau_p:
    the slip the particles see, the domain-mean slip and the particle-weighted cell phi."""
    work = Path(work)
    schedule = {"warmup_tau": 0.0, "snapshot_every_tau": 0.25, "snapshots": 2}
    domain = {"size_dp": [24, 24, 24], "cell_dp": cell_dp}
    _, case, p, tmpl = smoke_case(work / "tmpl", tasks=1, schedule=schedule, domain=domain)
    props = tmpl / "constant" / "kinematicCloudProperties"
    text, n = re.subn(r"collisionModel\s+pairCollision;", "collisionModel none;", props.read_text())
    if n != 1:
        raise RuntimeError(f"{props}: no 'collisionModel pairCollision;' to switch off")
    props.write_text(text)
    runner.run_case(tmpl, work / "run", work / "log.txt")
    snaps = [openfoam.read_snapshot(work / "run", t) for t in p.snapshot_times]
    return {
        "n_particles": case.n_particles,
        "phi": case.phi,
        "expected": float(wen_yu_slip(case, case.phi)),
        "seen": [_seen_slip(s) for s in snaps],
        "domain": [float(s.mean_slip()[2]) for s in snaps],
        "weighted_phi": [
            float(filtering.interpolate(s.phi, s.x, s.spacing, "cell").mean()) for s in snaps
        ],
        "drag_over_weight": [float(v) for v in checks.case_checks(snaps, "cell").drag_over_weight],
    }


def step_length(case: Path, time: float) -> float:
    """The length of the step that ended at the written ``time`` (its ``uniform/time``
    deltaT: with an adjustable step, not the plan's)."""
    tdir = openfoam.nearest_time(Path(case), time, 1e-9 * max(abs(time), 1.0))
    text = (tdir / "uniform" / "time").read_text()
    found = re.search(r"(?m)^\s*deltaT\s+([^;\s]+)\s*;", text)
    if found is None:
        raise openfoam.FoamReadError(f"{tdir}/uniform/time: no deltaT entry")
    return float(found.group(1))


def run_on(
    rundir: Path,
    time: float,
    work: Path,
    steps: int,
    every: int = 1,
    cloud: Mapping[str, str] | None = None,
) -> tuple[dict[str, object], list[float]]:
    """A copy of ``rundir``'s reconstructed write at ``time`` in ``work``, run on one rank for
    ``steps`` fixed steps of the length of the step that ended there, writing every
    ``every`` steps and keeping the per-step momentum series (``openfoam.momentum_series``).
    ``cloud``: kinematicCloudProperties entries set to other values (e.g. ``applyLimiting``:
    ``no``), each of which must occur exactly once. Returns the case metadata and the
    written times from the start on."""
    rundir, work = Path(rundir), Path(work)
    meta = openfoam.case_metadata(rundir)
    start = openfoam.nearest_time(rundir, time, 0.5 * float(meta["dt"]))  # type: ignore[arg-type]
    if not (start / "lagrangian").is_dir():
        raise openfoam.FoamReadError(f"{start}: no cloud written (reconstruct it first)")
    if work.exists():
        raise FileExistsError(f"{work}: exists; a run on from a write goes into a fresh copy")
    work.mkdir(parents=True)
    for name in ("constant", "system"):
        shutil.copytree(rundir / name, work / name)
    for name in ("coarsedrag.json", drive.DRIVE_LOG):
        if (rundir / name).exists():
            shutil.copy2(rundir / name, work / name)
    shutil.copytree(start, work / start.name)
    props = work / "constant" / f"{dpmfoam.CLOUD}Properties"
    for key, value in (cloud or {}).items():
        text = props.read_text()
        text, n = re.subn(rf"(?m)^(\s*){re.escape(key)}\s+[^;]+;", rf"\g<1>{key} {value};", text)
        if n != 1:
            raise ValueError(f"{props}: {n} entries {key!r}, not one, to set to {value!r}")
        props.write_text(text)
    t0 = float(start.name)
    dt = step_length(rundir, t0)
    control = work / "system" / "controlDict"
    runner._set_entry(control, "startFrom", "latestTime")
    runner._set_entry(control, "writeControl", "timeStep")
    runner._set_write_interval(control, every)
    runner._set_entry(control, "adjustTimeStep", "no")
    runner._set_entry(control, "deltaT", repr(dt))
    end = t0 + steps * dt  # OpenFOAM stops within half a step of it
    runner._set_end_time(control, end)
    with open(work / "log.txt", "w") as log:
        runner._stream(
            [str(meta["application"])], work, log, end, log,
            series=runner._series_file(work, t0),
        )  # fmt: skip
    times = [t for t, _ in openfoam.time_directories(work) if t >= t0 - 0.5 * dt]
    if len(times) != steps // every + 1:
        raise runner.SolverError(
            f"{work}: {len(times) - 1} writes after the start, not {steps // every}"
        )
    return meta, times


def _drag_match(s, drag: np.ndarray, transfer: np.ndarray, dt: float) -> dict[str, Any]:
    every, clean, n_clean = per_cell_mismatch(s, drag, transfer, dt)
    return {
        "total": float(drag.sum() / transfer.sum()),
        "per_cell_every": every,
        "per_cell_clean": clean,
        "clean_cells": n_clean,
    }


def drag_against_transfer(rundir: Path, time: float, work: Path, steps: int = 2) -> dict[str, Any]:
    """The drag recomputed from written states (``checks.solver_drag``: what conversion stores
    as ``particles/f_drag``) against the momentum the solver gave the gas
    (``kinematicCloud:UTrans``), in the step that *ended* at each state and in the step that
    *started* from it (:func:`run_on`: ``steps`` steps from ``rundir``'s write at ``time``,
    writing every step).

    A written state is the end of one step and the start of the next. MPPICFoam changes the
    parcels' velocities after the drag each step (its damping, packing and isotropy models),
    so its written state sets the drag of the step that starts there, not of the one that
    ended there; DPMFoam's parcels change only through their forces and collisions. Returns
    the case, the start and one row per written time: its step length, ``ending`` (the step
    that ended there: total ratio, per-cell rms over every cell and over the cells no
    particle can have entered or left, as :func:`per_cell_mismatch`) and ``next`` (the step
    that starts there; None for the last)."""
    meta, times = run_on(rundir, time, work, steps)
    rows = []
    for k, t in enumerate(times):
        dt = step_length(work, t)
        s = openfoam.read_snapshot(work, t, tolerance=0.25 * dt)
        drag = checks.solver_drag(s, str(meta.get("interpolation", "cell")))[:, 2]
        row: dict[str, Any] = {"time": t, "dt": dt, "next": None}
        ending = -openfoam.read_momentum_transfer(work, t)[..., 2] / dt
        row["ending"] = _drag_match(s, drag, ending, dt)
        if k + 1 < len(times):
            dt_next = step_length(work, times[k + 1])
            following = -openfoam.read_momentum_transfer(work, times[k + 1])[..., 2] / dt_next
            row["next"] = _drag_match(s, drag, following, dt_next)
        rows.append(row)
    return {"case": str(rundir), "application": str(meta["application"]), "start": times[0],
            "rows": rows}  # fmt: skip


def momentum_budget(
    rundir: Path,
    time: float,
    work: Path,
    steps: int = 40,
    every: int = 5,
    cloud: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """Where the particles' weight goes, step by step (:func:`run_on`, ``cloud`` settings
    changed). At every written step k, in units of the solids' buoyant weight W_b: the drag
    the cloud transferred in that step (UTrans / dt: what the particles received from the
    gas), the particles' momentum change over the step (the cloud's per-step series), and
    from them the rest of the force on the particles, ``other`` = dP_p/dt - drag + 1 (in a
    periodic box nothing but drag and gravity should act on the particles as a whole, so
    this is the net of MPPICFoam's packing, damping and isotropy steps, which change the
    parcels' velocities without passing momentum to the gas); and, from the gas's own
    momentum balance, the drag the gas received, ``gas_received`` = (rho_g |jump| A - rho_g
    alpha_g g V - dP_g/dt) / W_b (the gas carries the whole mean pressure gradient: model B)."""
    meta, times = run_on(rundir, time, work, steps, every, cloud)
    series = openfoam.momentum_series(work)
    weight = runner.solids_weight(meta)
    mat = meta["material"]
    assert isinstance(mat, dict)
    lengths = [float(v) for v in meta["lengths"]]  # type: ignore[union-attr]
    area, volume = lengths[0] * lengths[1], float(np.prod(lengths))
    solids = float(meta["n_particles"]) * physics.particle_volume(float(meta["d_p"]))  # type: ignore[arg-type]
    gas_weight = float(mat["rho_g"]) * float(mat["gravity"]) * (volume - solids)
    rows = []
    for t in times[1:]:
        dt = step_length(work, t)
        i = int(np.argmin(np.abs(series.t - t)))
        if abs(series.t[i] - t) > 0.25 * dt:
            raise openfoam.FoamReadError(f"{work}: no momentum series at t = {t:.9g}")
        if i == 0:  # the run's first step: the series has no step before it
            continue
        step = series.t[i] - series.t[i - 1]
        p_rate = (series.particles[i, 2] - series.particles[i - 1, 2]) / step
        g_rate = (series.gas[i, 2] - series.gas[i - 1, 2]) / step
        drag = -float(openfoam.read_momentum_transfer(work, t)[..., 2].sum()) / dt
        jump = drive.jump_at(work, t, float(meta["pressure_jump"]), float(meta["dt"]))  # type: ignore[arg-type]
        received = float(mat["rho_g"]) * abs(jump) * area - gas_weight - g_rate
        rows.append(
            {
                "time": t,
                "drag": drag / weight,
                "particles_rate": p_rate / weight,
                "other": (p_rate - drag) / weight + 1.0,
                "gas_received": received / weight,
            }
        )
    if not rows:
        raise openfoam.FoamReadError(f"{work}: no write after the run's first step")
    return {"case": str(rundir), "application": str(meta["application"]), "start": times[0],
            "cloud": dict(cloud or {}), "rows": rows}  # fmt: skip
