"""The mean-pressure-gradient drive of a periodic box, and its correction between restarts.

In a fully periodic box nothing but the drive and gravity acts on the mixture as a whole
(drag, collisions and pressure fluctuations are internal), so the mixture momentum
P = rho_g sum(alpha_g u_g V) + sum(m_p v) changes at exactly

    dP/dt = (drive) - (mixture weight),

which the drive is designed to cancel. The solver's discretisation leaves a residual
(solver-notes: 0.35 % of the solids' buoyant weight with ``cell`` interpolation, more with
parcels), and a wrong set-up leaves more. Between restart chunks the rate is measured from
the solver's own per-step series (``readers.openfoam.momentum_series``) and, where it is
steady and larger than a tolerance, the fixedJump is shifted to cancel it:
Delta jump = rate / (rho_g L_x L_y) (the jump is kinematic, negative on zmin).

"Steady" matters: in the start-up transient the measured mixture momentum is not a
straight line (the cloud's momentum reaches the gas one step late, so while the particles
accelerate the series bends; seen: an apparent -25 % of the weight, halving each step).
The rate is fitted over a window that leaves the start-up out -- from half the warm-up
(the report: from its end) and from the last correction on -- and used only when the fits
of the window's two halves agree.

Every correction is recorded in the run directory (``coarsedrag.drive.json``), so a reader
knows which jump produced a written time (``jump_at``).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

DRIVE_LOG = "coarsedrag.drive.json"
GAS_MOMENTUM = "gasMomentum"  # function object: weightedVolIntegrate(U.air) by alpha.air
CLOUD_MOMENTUM = "cloudMomentum"  # the cloud's "Linear momentum" lines, kept by the runner
TOLERANCE = 2e-3  # of the solids' buoyant weight: below this the drive is kept
MIN_STEPS = 12  # fewer steps in the window: no rate is fitted
AGREEMENT = 0.25  # the halves' rates must agree within this fraction of the rate (+ TOLERANCE)
MAX_CHANGE = 0.2  # a correction larger than this fraction of the jump is clamped and flagged


@dataclass(frozen=True)
class Rate:
    """The mixture-momentum rate over a window, in units of the solids' buoyant weight."""

    t0: float
    t1: float
    steps: int
    rate: float  # fitted over the whole window
    first_half: float
    second_half: float

    @property
    def steady(self) -> bool:
        spread = abs(self.first_half - self.second_half)
        return bool(self.steps >= MIN_STEPS and spread <= AGREEMENT * abs(self.rate) + TOLERANCE)

    def to_dict(self) -> dict[str, object]:
        return {**asdict(self), "steady": self.steady}


def _slope(t: np.ndarray, y: np.ndarray) -> float:
    return float(np.polyfit(t - t[0], y, 1)[0]) if t.size >= 2 else float("nan")


def momentum_rate(t: ArrayLike, p: ArrayLike, weight: float, t_from: float = 0.0) -> Rate | None:
    """The least-squares rate of the mixture momentum ``p`` (z, kg m/s) over the times
    ``t >= t_from``, divided by ``weight`` [N]; None with fewer than 2 samples there."""
    t = np.asarray(t, dtype=float)
    p = np.asarray(p, dtype=float)
    keep = t >= t_from * (1 - 1e-12)
    t, p = t[keep], p[keep]
    if t.size < 2:
        return None
    if not (np.all(np.isfinite(p)) and weight > 0):
        raise ValueError("mixture momentum series is not finite (or the weight is not positive)")
    half = t.size // 2
    return Rate(
        t0=float(t[0]),
        t1=float(t[-1]),
        steps=int(t.size),
        rate=_slope(t, p) / weight,
        first_half=_slope(t[: half + 1], p[: half + 1]) / weight,
        second_half=_slope(t[half:], p[half:]) / weight,
    )


def jump_change(rate: Rate, weight: float, rho_g: float, area: float) -> float:
    """The change of the kinematic jump [m^2/s^2] that cancels ``rate``: the jump's force on
    the gas is -jump rho_g L_x L_y, so an upward drift asks for a less negative jump."""
    return rate.rate * weight / (rho_g * area)


@dataclass(frozen=True)
class Decision:
    """What a restart does with the drive, and why (one log line)."""

    rate: Rate | None
    old_jump: float
    new_jump: float | None
    reason: str

    @property
    def changed(self) -> bool:
        return self.new_jump is not None


def decide(
    rate: Rate | None, jump: float, weight: float, rho_g: float, area: float,
    tolerance: float = TOLERANCE,
) -> Decision:  # fmt: skip
    """Keep or shift the jump, given the rate over the steady window."""
    if rate is None or rate.steps < MIN_STEPS:
        n = 0 if rate is None else rate.steps
        return Decision(rate, jump, None, f"{n} steps since the warm-up or the last correction "
                        f"(< {MIN_STEPS}): drive kept")  # fmt: skip
    what = (
        f"mixture momentum rate {100 * rate.rate:+.3f} % of the solids' buoyant weight over "
        f"t = {rate.t0:.6g}..{rate.t1:.6g} s ({rate.steps} steps; halves "
        f"{100 * rate.first_half:+.3f} / {100 * rate.second_half:+.3f} %)"
    )
    if not rate.steady:
        return Decision(rate, jump, None, f"{what}: not steady, drive kept")
    if abs(rate.rate) <= tolerance:
        return Decision(rate, jump, None, f"{what}: within {100 * tolerance:.2f} %, drive kept")
    change = jump_change(rate, weight, rho_g, area)
    note = ""
    if abs(change) > MAX_CHANGE * abs(jump):
        change = float(np.sign(change)) * MAX_CHANGE * abs(jump)
        note = (
            f" (clamped to {100 * MAX_CHANGE:.0f} % of the jump: a drift this large means a "
            "set-up error, check the case)"
        )
    new = jump + change
    return Decision(rate, jump, new, f"{what}: fixedJump {jump:.10g} -> {new:.10g}{note}")


def read_log(rundir: Path) -> list[dict[str, float]]:
    """The corrections made in ``rundir`` so far (time, old_jump, new_jump, ...), in order."""
    path = Path(rundir) / DRIVE_LOG
    if not path.exists():
        return []
    try:
        entries = json.loads(path.read_text())["corrections"]
    except (ValueError, KeyError, TypeError) as err:
        raise ValueError(f"{path}: not a coarsedrag drive log ({err})") from err
    return sorted(entries, key=lambda e: float(e["time"]))


def record(rundir: Path, time: float, decision: Decision) -> None:
    """Append a correction to the run's drive log (atomically)."""
    from . import atomic

    entries = read_log(rundir)
    assert decision.new_jump is not None and decision.rate is not None
    entries.append(
        {
            "time": float(time),
            "old_jump": decision.old_jump,
            "new_jump": decision.new_jump,
            "rate_over_weight": decision.rate.rate,
            "window": [decision.rate.t0, decision.rate.t1],
        }
    )
    atomic.write_json(Path(rundir) / DRIVE_LOG, {"corrections": entries})


def jump_at(rundir: Path, time: float, designed: float, dt: float) -> float:
    """The jump the solver used to reach ``time``: the designed one, changed by every
    correction made at a restart before ``time`` (a correction at t_c applies after t_c;
    the time t_c itself was written with the old jump)."""
    jump = designed
    for e in read_log(rundir):
        if float(e["time"]) < time - 0.5 * dt:
            jump = float(e["new_jump"])
    return jump


def last_correction(rundir: Path) -> float:
    """The time of the latest correction (0 when none)."""
    entries = read_log(rundir)
    return float(entries[-1]["time"]) if entries else 0.0
