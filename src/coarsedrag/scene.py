"""What a scene models, and warnings where a setting is outside what its purpose needs.

"Model only what a scene requires": every scene states its ``purpose`` (``closure``: numbers
meant to be quoted as a filtered drag closure; ``demo``, ``smoke``, ``validation``: showing or
checking the machinery). :func:`physics` says in words what the configuration turns on;
:func:`warnings` lists settings that do not serve the purpose (the workflow prints them at
start-up and the report carries them). Warnings never stop a run; the errors that would make
a run wrong or impossible are in :mod:`coarsedrag.config`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from . import config, physics

#: the paper's fine grid is 3 d_p; beyond ~4 d_p the clusters are no longer resolved
MAX_RESOLVED_CELL_DP = 4.0
#: clusters are meso-scale structures of order L = v_t^2/g (v_t: the Wen & Yu terminal
#: velocity of one particle), elongated along gravity: a closure box should be at least 1 L
#: across and 4 L along gravity (2-3 L across for 3-D clusters). The paper's 240 x 240 x 960
#: d_p boxes meet it at 75 um (3.7 L across) but not at 150 and 300 um (0.84 and 0.30 L)
MIN_VERTICAL_FROUDE_LENGTHS = 4.0
MIN_LATERAL_FROUDE_LENGTHS = 1.0
MIN_WARMUP_TAU = 5.0
#: the start-up lengthens with the box: over realizations (bench/startup_transient.py:
#: MP-PIC, 50 um, <phi> = 0.1) it ended by about 20 tau_p at 1 L across (five runs to 50
#: tau_p), 30 at 2 L (five runs), 40 at 3 L (one run), and, tried after, between 20 and 30
#: at 1.6 L (three runs; the rule: 26); a closure's warm-up shorter
#: than STARTUP_TAU_BASE + STARTUP_TAU_PER_L x (narrower lateral edge / L) is flagged
STARTUP_TAU_BASE = 10.0
STARTUP_TAU_PER_L = 10.0
MIN_SNAPSHOTS = 10


def froude_length(case: config.Case) -> float:
    """L = v_t^2 / g, v_t the Wen & Yu terminal velocity of one particle (m)."""
    v_t = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material)
    return v_t**2 / case.material.gravity


def startup_tau(case: config.Case) -> float:
    """The warm-up (tau_p) a box as wide as ``case``'s needed to leave its start-up, from the
    realizations measured here (``STARTUP_TAU_*``)."""
    across = min(case.lengths[0], case.lengths[1]) / froude_length(case)
    return STARTUP_TAU_BASE + STARTUP_TAU_PER_L * across


def physics_summary(cfg: Mapping[str, Any]) -> list[str]:
    """The physics the scene turns on, in words."""
    m, solver, ana = cfg["material"], cfg["solver"], cfg["analysis"]
    backend = cfg["backend"]
    lines = [
        "gas: incompressible, laminar, fully periodic box, mean pressure gradient = mixture weight"
    ]
    if backend == "cfdem":
        lines.append(
            "drag: Wen & Yu model A (Schiller-Naumann C_d, voidage exponent -1.65 per particle), "
            "gravity, pressure-gradient force on the particles (gradPForce)"
        )
    else:
        lines.append(
            "drag: OpenFOAM's WenYuDrag, model B (Schiller-Naumann C_d, voidage exponent -2.65 "
            "per particle), gravity with the gas buoyancy; no pressure-gradient force on the "
            "particles (the gas carries it)"
        )
    if backend == "mppic":
        mp = solver["mppic"]
        lines.append(
            "particles: MP-PIC parcels, no contacts: HarrisCrighton particle stress (pSolid "
            f"{mp['p_solid']:g} Pa, beta {mp['beta']:g}, packed at {mp['alpha_packed']:g}, eps "
            f"{mp['eps']:g}, implicit packing model, limiter "
            f"{'on' if mp.get('limiting', True) else 'off'}); collision surrogates: damping "
            f"{mp['damping']}, isotropy "
            f"{mp['isotropy']} (restitution {m['restitution']} in their time scales); no "
            "friction, no rotation"
        )
    else:
        solver_name = "CFDEMcoupling/LIGGGHTS" if backend == "cfdem" else "DPMFoam"
        lines.append(
            f"particles: soft-sphere DEM ({solver_name}): Hertz contacts, Y = {m['young']:.3g} "
            f"Pa, nu = {m['poisson']}, restitution {m['restitution']} (Tsuji alpha "
            f"{physics.tsuji_alpha(m['restitution']):.3f}), Coulomb friction {m['friction']}, "
            "particle rotation"
        )
    lines.append(f"gas at the particles: {solver['interpolation']} interpolation")
    resolved = ana.get("resolved_force", "solver")
    how = (
        "the solver's drag (f_drag), phi and cell counts"
        if resolved == "solver"
        else f"recomputed (authors' convention, {ana['mapping']} re-mapping)"
    )
    lines.append(
        f"analysis: filters of {ana['filter_cells']} cells, parcels of n_p = "
        f"{ana['parcel_sizes']} particles; resolved force: {how}; estimator "
        f"{ana.get('estimator', 'force_ratio')}"
    )
    return lines


def warnings(cfg: Mapping[str, Any]) -> list[str]:
    """Settings outside what the scene's purpose needs (empty when everything fits)."""
    purpose = cfg["purpose"]
    dom, sched, ana = cfg["domain"], cfg["schedule"], cfg["analysis"]
    out: list[str] = []
    if dom["cell_dp"] > MAX_RESOLVED_CELL_DP:
        out.append(
            f"domain.cell_dp = {dom['cell_dp']}: a fluid cell wider than "
            f"{MAX_RESOLVED_CELL_DP:g} d_p does not resolve the clusters the filtered drag is "
            "about (the paper: 3 d_p); the 'resolved' drag is then already a filtered one"
        )
    widths = [w * dom["cell_dp"] for w in ana["filter_cells"]]
    if widths and max(widths) <= dom["cell_dp"]:
        out.append(
            "analysis.filter_cells: no filter wider than one cell: nothing is coarsened, every "
            "correction is 1 by construction"
        )
    if purpose != "closure":
        return out
    for case in config.cases(cfg):
        v_t = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material)
        lv = froude_length(case)
        need = [MIN_LATERAL_FROUDE_LENGTHS] * 2 + [MIN_VERTICAL_FROUDE_LENGTHS]
        short = [
            f"{'xyz'[i]} = {e / case.d_p:.0f} d_p < {need[i] * lv / case.d_p:.0f}"
            for i, e in enumerate(case.lengths)
            if e < need[i] * lv
        ]
        if short:
            out.append(
                f"BOX-LIMITED: {case.name}: box edge(s) {', '.join(short)} d_p (v_t^2/g = "
                f"{lv / case.d_p:.0f} d_p with the Wen & Yu v_t = {v_t:.3g} m/s; wanted: "
                f"{MIN_VERTICAL_FROUDE_LENGTHS:g} along gravity, {MIN_LATERAL_FROUDE_LENGTHS:g} "
                "across): the box limits the clusters, so a closure from it is box-limited"
            )
    if cfg["backend"] == "mppic":
        out.append(
            "backend mppic for a closure: MP-PIC replaces collisions by a particle-stress "
            "model, so the resolved data already carry a model; use it to explore, DEM to quote"
        )
    startup = {c.name: startup_tau(c) for c in config.cases(cfg)}
    widest = max(startup, key=startup.__getitem__)
    if sched["warmup_tau"] < MIN_WARMUP_TAU:
        out.append(
            f"schedule.warmup_tau = {sched['warmup_tau']}: shorter than {MIN_WARMUP_TAU:g} "
            "tau_p; the clusters may not have reached a statistical steady state (the paper: 10)"
        )
    elif sched["warmup_tau"] < startup[widest]:
        across = (startup[widest] - STARTUP_TAU_BASE) / STARTUP_TAU_PER_L
        beyond = f", extrapolated to {across:.2g} L" if not 1.0 <= across <= 3.0 else ""
        out.append(
            f"schedule.warmup_tau = {sched['warmup_tau']}: shorter than the start-up measured "
            f"in boxes as wide as {widest}'s (about {startup[widest]:.0f} tau_p: "
            f"{STARTUP_TAU_BASE:g} + {STARTUP_TAU_PER_L:g} per v_t^2/g across; realizations of "
            f"MP-PIC at 50 um, <phi> = 0.1, in 1-3 L boxes{beyond}, "
            "bench/startup_transient.py): the first snapshots may fall in the start-up; runs "
            "from other packings (solver.seed) tell, `coarsedrag startup RUNDIR...`"
        )
    if sched["snapshots"] < MIN_SNAPSHOTS:
        out.append(
            f"schedule.snapshots = {sched['snapshots']}: fewer than {MIN_SNAPSHOTS}: the "
            "intervals rest on few, correlated samples (the paper: 20)"
        )
    if not math.isclose(ana["parcel_seed_fraction"], 1.0):
        out.append(
            f"analysis.parcel_seed_fraction = {ana['parcel_seed_fraction']}: parcels from a "
            "subset of the particles (a speed knob; its cost in accuracy: `snakemake tradeoff`)"
        )
    return out
