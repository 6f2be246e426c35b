"""Per-case checks of a run: statistical steady state and the momentum budget.

* **Slip series.** The domain-mean slip (gas volume-averaged with 1 - phi, minus the mean
  particle velocity) of every snapshot.
* **Steady state.** The snapshot window is called steady when a straight line through the
  slip series changes by less than ``tolerance`` of its mean over the window, and the mean
  of the first half agrees with that of the second within the same tolerance; otherwise a
  warning says by how much it drifts.
* **Momentum budget.** DPMFoam's particles feel WenYuDrag in its model-B form
  (beta_i / eps, gas velocity and voidage of their cell) and gravity with gas buoyancy, so
  at steady state the total drag equals N V_p (rho_p - rho_g) |g|. The drag is recomputed
  from each snapshot the way the solver computes it, and its ratio to that weight reported.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from . import filtering, physics
from .snapshot import Snapshot


@dataclass
class CaseChecks:
    times: list[float]
    slip_z: list[float]
    drag_over_weight: list[float]
    steady: bool
    drift: float
    budget_error: float
    message: str

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def solver_drag(snap: Snapshot, interpolation: str = "cell", model: str = "B") -> np.ndarray:
    """Per-particle drag (N, 3) as the solver computes it: Wen-Yu with the gas velocity and
    voidage of the particle's cell (``cell``) or interpolated (``trilinear``); model ``B``
    (DPMFoam, beta_i / eps) or ``A`` (CFDEMcoupling, beta_i)."""
    scheme = "cell" if interpolation == "cell" else "trilinear"
    ug = filtering.interpolate(snap.u_g, snap.x, snap.spacing, scheme)
    phi = filtering.interpolate(snap.phi, snap.x, snap.spacing, "cell")
    rel = ug - snap.v
    coefficient = physics.wen_yu_beta_openfoam if model == "B" else physics.wen_yu_beta_particle
    beta = coefficient(phi, np.linalg.norm(rel, axis=1), snap.d_p, snap.rho_g, snap.mu_g)
    return beta[:, None] * rel


def steady_state(values: Sequence[float], tolerance: float = 0.05) -> tuple[bool, float]:
    """(steady?, relative drift over the window) of a series; fewer than 3 values: not steady."""
    y = np.asarray(values, dtype=float)
    if y.size < 3 or not np.all(np.isfinite(y)):
        return False, float("nan")
    scale = max(abs(float(y.mean())), 1e-300)
    x = np.arange(y.size, dtype=float)
    slope = np.polyfit(x, y, 1)[0]
    drift = abs(slope) * (y.size - 1) / scale
    half = y.size // 2
    halves = abs(y[:half].mean() - y[-half:].mean()) / scale
    return bool(drift < tolerance and halves < tolerance), float(max(drift, halves))


def case_checks(
    snaps: Sequence[Snapshot], interpolation: str = "cell", tolerance: float = 0.05
) -> CaseChecks:
    times, slips, ratios = [], [], []
    for s in snaps:
        times.append(float(s.time))
        slips.append(float(s.mean_slip()[2]))
        weight = s.n_particles * s.particle_volume * (s.rho_p - s.rho_g) * abs(s.gravity[2])
        drag = s.f_drag if s.f_drag is not None else solver_drag(s, interpolation)
        ratios.append(float(drag[:, 2].sum() / weight))
    steady, drift = steady_state(slips, tolerance)
    window = ratios[len(ratios) // 2 :] if steady else ratios[-1:]
    budget = float(np.mean(window) - 1.0)
    if steady:
        msg = (
            f"steady over the snapshots (slip drifts {100 * drift:.1f} % < "
            f"{100 * tolerance:.0f} %); drag / buoyant weight - 1 = {100 * budget:+.2f} %"
        )
    else:
        msg = (
            f"WARNING: not at a statistical steady state (slip drifts "
            f"{100 * drift:.1f} % over the snapshots); drag / buoyant weight - 1 at the last "
            f"snapshot = {100 * budget:+.2f} %: lengthen the warm-up"
        )
    return CaseChecks(times, slips, ratios, steady, drift, budget, msg)
