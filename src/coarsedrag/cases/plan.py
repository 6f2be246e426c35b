"""Time steps and write schedule of a case, chosen from the physics.

* Fluid step: the Courant limit ``cfl dx / U`` at the expected gas speed
  ``U = impact_speed_vt v_t`` (v_t: the Wen & Yu terminal velocity of one particle, not the
  Stokes one, which overstates it threefold at 300 um and fivefold at 500 um), and a tenth
  of the particle relaxation time in the densest expected packing; then shrunk so that a
  whole number of steps fits one snapshot interval.
* Collisions: the Hertz contact time at the expected impact speed, resolved by
  ``collision_resolution_steps`` sub-steps (CFDEM's DEM step). DPMFoam sub-cycles
  adaptively by its own, more conservative formula at its fastest particle
  (``physics.openfoam_subcycles``); the plan counts those at the expected impact speed,
  which the fastest particle of a clustered run reaches (``foam_subcycles``, the cost
  model's DPMFoam collision steps).
* Schedule: the warm-up is rounded up to whole snapshot intervals; snapshot k
  (1-based) is written at step ``(warmup_intervals + k) * steps_per_snapshot``. Before
  that, ``baseline_snapshots`` early ones (every ``baseline_every`` steps, up to
  ``baseline_until_tau`` tau_p, inside the warm-up): the still homogeneous suspension,
  whose corrections are the self-induced-velocity baseline.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .. import physics
from ..config import Case


class UnstableStepError(ValueError):
    pass


@dataclass(frozen=True)
class Plan:
    dt: float
    steps_per_snapshot: int
    warmup_intervals: int
    snapshots: int
    contact_time: float
    collision_step: float
    reasons: tuple[str, ...]
    baseline_every: int = 0  # steps between baseline snapshots (0: none)
    baseline_count: int = 0
    foam_subcycles: int = 1  # DPMFoam's own collision sub-cycles per fluid step at U

    @property
    def baseline_steps(self) -> list[int]:
        """Early snapshots of the still homogeneous suspension (the self-induced baseline)."""
        return [k * self.baseline_every for k in range(1, self.baseline_count + 1)]

    @property
    def baseline_times(self) -> list[float]:
        return [s * self.dt for s in self.baseline_steps]

    @property
    def snapshot_steps(self) -> list[int]:
        return [
            (self.warmup_intervals + k) * self.steps_per_snapshot
            for k in range(1, self.snapshots + 1)
        ]

    @property
    def snapshot_times(self) -> list[float]:
        return [s * self.dt for s in self.snapshot_steps]

    @property
    def collision_substeps(self) -> int:
        """Collision steps per fluid step: DPMFoam's sub-cycles, CFDEM's coupling interval."""
        return max(1, math.ceil(self.dt / self.collision_step * (1.0 - 1e-12)))

    @property
    def end_time(self) -> float:
        return self.snapshot_times[-1]

    @property
    def total_steps(self) -> int:
        return self.snapshot_steps[-1]

    def describe(self) -> str:
        return "\n".join(self.reasons)


def plan_case(case: Case, cfg: Mapping[str, Any], *, dt: float | None = None) -> Plan:
    """The time step and schedule of ``case``; ``dt`` forces a step (checked, not trusted)."""
    solver = cfg["solver"]
    sched = cfg["schedule"]
    mat = case.material
    v_settle = physics.wen_yu_terminal_velocity(case.d_p, 0.0, mat)
    u_ref = solver["impact_speed_vt"] * v_settle
    dx = case.cell_size
    dt_cfl = solver["cfl"] * dx / u_ref
    eps_dense = 1.0 - min(0.6, 2.0 * case.phi)
    tau_dense = case.tau_p * eps_dense**3.65
    dt_relax = 0.1 * tau_dense
    dt_max = min(dt_cfl, dt_relax)
    interval = sched["snapshot_every_tau"] * case.tau_p
    reasons = [
        f"case {case.name}: tau_p = {case.tau_p:.4g} s, v_t = {case.v_t:.4g} m/s (Stokes), "
        f"{v_settle:.4g} m/s (Wen & Yu), "
        f"Fr_p = {case.froude:.4g}, {case.n_particles} particles",
        f"fluid step limit from CFL {solver['cfl']} at U = {u_ref:.3g} m/s, dx = {dx:.3g} m: "
        f"{dt_cfl:.3g} s",
        f"fluid step limit from relaxation (0.1 tau_p eps^3.65 at phi = {1 - eps_dense:.2f}): "
        f"{dt_relax:.3g} s",
    ]
    if dt is None:
        steps = max(1, math.ceil(interval / dt_max * (1.0 - 1e-12)))
        dt = interval / steps
        reasons.append(f"chosen dt = {dt:.4g} s ({steps} steps per snapshot interval)")
    else:
        cfl = dt * u_ref / dx
        if cfl > 1.0 or dt > tau_dense:
            raise UnstableStepError(
                f"case {case.name}: dt = {dt:.3g} s is unstable: Courant number {cfl:.2f} "
                f"at U = {u_ref:.3g} m/s (must be <= 1) and dt/tau = {dt / tau_dense:.2f} "
                f"in the densest expected packing (must be <= 1); use dt <= "
                f"{min(dx / u_ref, tau_dense):.3g} s"
            )
        steps = max(1, round(interval / dt))
        reasons.append(f"forced dt = {dt:.4g} s (Courant {cfl:.2f})")
    t_c = physics.hertz_contact_time(case.d_p, mat, u_ref)
    dt_c = t_c / solver["collision_resolution_steps"]
    warm = math.ceil(sched["warmup_tau"] / sched["snapshot_every_tau"] - 1e-9)
    foam = physics.openfoam_subcycles(
        case.d_p, mat, dt, u_ref, solver["collision_resolution_steps"]
    )
    reasons.append(
        f"Hertz contact time at {u_ref:.3g} m/s: {t_c:.3g} s; collision sub-step "
        f"{dt_c:.3g} s ({solver['collision_resolution_steps']} per contact), about "
        f"{max(1, math.ceil(dt / dt_c * (1.0 - 1e-12)))} sub-cycles per fluid step; DPMFoam "
        f"counts its own: {foam} once its fastest particle moves at {u_ref:.3g} m/s"
    )
    every, count = _baseline(sched, case.tau_p, dt, warm * steps)
    plan = Plan(
        dt, steps, warm, int(sched["snapshots"]), t_c, dt_c, tuple(reasons), every, count, foam
    )
    plan = Plan(**{**plan.__dict__, "reasons": (*reasons, _schedule_line(plan))})
    return plan


def _baseline(
    sched: Mapping[str, Any], tau_p: float, dt: float, warm_steps: int
) -> tuple[int, int]:
    """(steps between, number of) baseline snapshots: ``baseline_snapshots`` evenly spaced
    up to ``baseline_until_tau`` tau_p, all before the warm-up ends (the first snapshot is
    then still later); none where the warm-up has too few steps for them."""
    count = int(sched.get("baseline_snapshots", 3))
    until = float(sched.get("baseline_until_tau", 0.3)) * tau_p
    last = min(int(until / dt * (1.0 + 1e-12)), warm_steps - 1)
    every = last // count if count else 0
    if every < 1:
        return 0, 0
    return every, count


def _schedule_line(plan: Plan) -> str:
    base = (
        f"{plan.baseline_count} baseline snapshots every {plan.baseline_every} steps (to "
        f"{plan.baseline_times[-1]:.4g} s), "
        if plan.baseline_count
        else "no baseline snapshots (none configured, or no room in the warm-up), "
    )
    return (
        f"schedule: {base}warm-up {plan.warmup_intervals} intervals, then {plan.snapshots} "
        f"snapshots every {plan.steps_per_snapshot} steps; end time {plan.end_time:.6g} s "
        f"({plan.total_steps} steps)"
    )
