"""Physics validation of the DPMFoam set-up against the drag law it is configured with: the
cases and what they measure, shared by ``tests/test_validation.py`` (which asserts the
README's tolerances) and ``bench/validation.py`` (which prints the figures the README quotes).

Each function builds a small DPMFoam case in ``work``, runs it and returns what was measured
as a plain dict (numbers, lists of numbers per snapshot), so that a test and the benchmark
read one and the same measurement.
"""

from __future__ import annotations

import re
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
