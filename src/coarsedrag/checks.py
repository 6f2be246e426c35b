"""Per-case checks of a run: statistical steady state and the momentum budget.

* **Slip series.** The domain-mean slip (gas volume-averaged with 1 - phi, minus the mean
  particle velocity) of every snapshot.
* **Steady state.** The snapshot window is called steady when a straight line through the
  slip series changes by less than ``tolerance`` of its mean over the window, and the mean
  of the first half agrees with that of the second within the same tolerance; otherwise a
  warning says by how much it drifts. One run cannot tell a start-up that has not ended
  from a slip that fluctuates as slowly as the window; the mean over runs from other
  packings at each time follows the start-up alone (``coarsedrag startup RUNDIR...``).
* **Momentum budget.** DPMFoam's particles feel WenYuDrag in its model-B form
  (beta_i / eps, gas velocity and voidage of their cell) and gravity with gas buoyancy, so
  at steady state the total drag equals N V_p (rho_p - rho_g) |g|. The drag is recomputed
  from each snapshot the way the solver computes it, and its ratio to that weight reported.
* **Mixture momentum.** Where the solver kept the per-step series (DPMFoam/MPPICFoam, see
  ``drive.py``), the rate of the box's total momentum over the steady window -- zero when
  the drive balances the mixture weight -- in units of the same weight, and the drive
  corrections made at restarts (chunks, the end of the warm-up). More than
  ``MIXTURE_TOLERANCE``: a warning.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from . import drive, filtering, physics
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
    mixture_rate: float | None = None
    corrections: int = 0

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


MIXTURE_TOLERANCE = 0.01  # of the solids' buoyant weight
# the largest Courant number the case check accepts without a warning: PIMPLE with one outer
# corrector and Euler time stepping (the generated cases) is accurate below about 1 (seen:
# MPPICFoam stalled at a printed maximum of 1.1 as clumps formed)
COURANT_LIMIT = 1.0


def mixture_message(momentum: Mapping[str, Any] | None) -> tuple[float | None, int, str]:
    """(rate, number of corrections, sentence) from a run's ``mixture_momentum`` summary."""
    if not momentum or not momentum.get("measured"):
        why = (momentum or {}).get("why", "no run summary")
        return None, 0, f" Mixture momentum not measured ({why})."
    corrections = len(momentum.get("corrections", []))
    fixed = f"; {corrections} drive correction(s) at restarts (drive.py)" if corrections else ""
    window = momentum.get("window")
    if not window:
        return None, corrections, f" Mixture momentum: no steps after the warm-up{fixed}."
    rate = float(window["rate"])
    where = f"over t = {window['t0']:.4g}..{window['t1']:.4g} s{fixed}"
    if int(window.get("steps", 0)) < drive.MIN_STEPS:
        return rate, corrections, (
            f" Mixture momentum: {window.get('steps', 0)} steps after the warm-up, too few to "
            f"judge its balance (fitted {100 * rate:+.2f} % of the solids' buoyant weight)."
        )  # fmt: skip
    if not window.get("steady", True):
        return rate, corrections, (
            f" WARNING: the mixture momentum rate changes within the snapshot window (halves "
            f"{100 * window['first_half']:+.2f} / {100 * window['second_half']:+.2f} % of the "
            f"solids' buoyant weight {where}): not balanced at a steady rate."
        )  # fmt: skip
    if abs(rate) > MIXTURE_TOLERANCE:
        return rate, corrections, (
            f" WARNING: the mixture momentum drifts at {100 * rate:+.2f} % of the solids' "
            f"buoyant weight {where} (> {100 * MIXTURE_TOLERANCE:.0f} %): the drive does not "
            "balance the mixture weight; run in restart chunks to correct it (drive.py)."
        )  # fmt: skip
    return (
        rate,
        corrections,
        (
            f" Mixture momentum balanced: rate {100 * rate:+.2f} % of the solids' buoyant weight "
            f"{where}."
        ),
    )


def case_checks(
    snaps: Sequence[Snapshot],
    interpolation: str = "cell",
    tolerance: float = 0.05,
    momentum: Mapping[str, Any] | None = None,
) -> CaseChecks:
    times, slips, ratios = [], [], []
    for s in snaps:
        times.append(float(s.time))
        slips.append(float(s.mean_slip()[2]))
        weight = physics.gas_buoyant_weight(
            s.n_particles, s.d_p, s.rho_p, s.rho_g, abs(float(s.gravity[2]))
        )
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
            f"snapshot = {100 * budget:+.2f} %: lengthen the warm-up where the start-up has "
            "not ended, the snapshot window where the slip fluctuates as slowly as the window "
            "(one run cannot tell which; runs from other packings (solver.seed) can: "
            "coarsedrag startup RUNDIR...)"
        )
    if snaps and snaps[0].backend == "MPPICFoam":
        msg += (
            " (MP-PIC: MPPICFoam's particle-phase models, the packing limiter "
            "(solver.mppic.limiting) and the damping and isotropy, change the cloud's momentum "
            "without passing it to the gas, and its coupling need not give the gas exactly the "
            "drag the particles feel, so the drag alone need not carry the weight: "
            "bench/mppic_momentum.py; the mixture-momentum balance is the check)"
        )
    rate, corrections, sentence = mixture_message(momentum)
    return CaseChecks(
        times, slips, ratios, steady, drift, budget, msg + "." + sentence, rate, corrections
    )


def nonfinite_outputs(directory: Any) -> list[str]:
    """What under ``directory`` holds a number that is not finite: an infinity in any numeric
    column of a CSV or parquet table, or in a JSON file; a NaN in the data written beside a
    figure (under a ``figures`` folder: what was drawn), except in an interval's bounds
    (``*_lo``, ``*_hi``: no interval, no error bar drawn, as with too few snapshots). A NaN
    elsewhere is allowed: the analysis tables write a bin with no sample as an empty field.
    An empty list: clean."""
    import json
    import math
    from pathlib import Path

    import pandas as pd

    bad: list[str] = []
    root = Path(directory)
    for path in sorted(root.rglob("*")):
        if path.suffix not in (".csv", ".parquet", ".json") or not path.is_file():
            continue
        name = str(path.relative_to(root))
        if path.suffix == ".json":
            found: list[float] = []

            def scan(x: Any, found: list[float] = found) -> None:
                if isinstance(x, float) and math.isinf(x):
                    found.append(x)
                elif isinstance(x, dict):
                    for v in x.values():
                        scan(v)
                elif isinstance(x, list):
                    for v in x:
                        scan(v)

            scan(json.loads(path.read_text()))
            if found:
                bad.append(f"{name}: inf")
            continue
        if path.suffix == ".csv" and path.stat().st_size <= 1:
            continue
        data = pd.read_csv(path) if path.suffix == ".csv" else pd.read_parquet(path)
        values = data.select_dtypes("number").to_numpy(float)
        if np.isinf(values).any():
            bad.append(f"{name}: inf")
        drawn = data.select_dtypes("number")
        bounds = [c for c in drawn if c.endswith(("_lo", "_hi")) and not c.startswith("phi_")]
        drawn = drawn.drop(columns=bounds)
        figure = "figures" in path.parts[len(root.parts) - 1 :]  # root itself may be one
        if figure and drawn.isna().to_numpy().any():
            bad.append(f"{name}: NaN in drawn data")
    return bad
