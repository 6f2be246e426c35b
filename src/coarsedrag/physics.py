"""Particle and gas physics: derived scales, the Wen & Yu drag law, Hertz contacts.

Everything is SI. Conventions (see docs/method.md of the project):

* ``phi`` is the solid volume fraction, ``eps = 1 - phi`` the voidage.
* Wen & Yu is used in the common CFD-DEM form with the voidage inside the
  Reynolds number, ``Re = eps rho_g |w| d_p / mu_g`` and ``C_d = 24/Re (1 + 0.15
  Re^0.687)`` for ``Re < 1000``, else ``0.44``. Per particle the drag is
  ``f_d = beta_i w`` with ``beta_i = 3/4 C_d rho_g eps^-1.65 |w| V_p / d_p``;
  per unit mixture volume ``beta = 3/4 C_d rho_g eps phi |w| eps^-2.65 / d_p``
  (MFiX's model A form, ``beta = beta_i phi / V_p``).
* OpenFOAM's ``WenYuDrag`` particle force (model-B form used by DPMFoam) carries
  one more ``1/eps``: ``beta_OF = beta_i / eps``. :func:`wen_yu_beta_openfoam`
  gives it, for recomputing the solver's own drag.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Material:
    """Particle and gas properties (Table 1 of the paper by default)."""

    rho_p: float = 1500.0
    rho_g: float = 1.3
    mu_g: float = 1.8e-5
    gravity: float = 9.81
    young: float = 1.0e6
    poisson: float = 0.42
    restitution: float = 0.9
    friction: float = 0.5


def particle_volume(d_p: float) -> float:
    """Volume of a sphere of diameter ``d_p`` [m^3]."""
    return math.pi / 6.0 * d_p**3


def particle_mass(d_p: float, rho_p: float) -> float:
    """Mass of a sphere [kg]."""
    return rho_p * particle_volume(d_p)


def stokes_relaxation_time(d_p: float, rho_p: float, mu_g: float) -> float:
    """tau_p^St = rho_p d_p^2 / (18 mu_g) [s]."""
    return rho_p * d_p**2 / (18.0 * mu_g)


def stokes_terminal_velocity(
    d_p: float, rho_p: float, rho_g: float, mu_g: float, gravity: float
) -> float:
    """Single-particle Stokes settling speed (rho_p - rho_g) g d_p^2 / (18 mu_g) [m/s].

    Table 1 of the paper lists these Stokes values although it calls them Wen-Yu.
    """
    return (rho_p - rho_g) * gravity * d_p**2 / (18.0 * mu_g)


def froude_number(v_t: float, gravity: float, d_p: float) -> float:
    """Particle Froude number Fr_p = v_t^2 / (g d_p)."""
    return v_t**2 / (gravity * d_p)


def particle_count(phi: float, box_volume: float, d_p: float) -> int:
    """Number of particles that give mean solid fraction ``phi`` in ``box_volume``."""
    return int(round(phi * box_volume / particle_volume(d_p)))


def mixture_density(phi: float, rho_p: float, rho_g: float) -> float:
    """rho_bar = phi rho_p + (1 - phi) rho_g [kg/m^3]."""
    return phi * rho_p + (1.0 - phi) * rho_g


def gas_buoyant_weight(
    n_particles: float, d_p: float, rho_p: float, rho_g: float, gravity: float
) -> float:
    """N V_p (rho_p - rho_g) |g| [N]: the weight the drag carries at steady state where
    the particles' buoyancy comes from the gas density alone (DPMFoam's ``gravity`` force,
    m g (1 - rho_g/rho_p)); the unit of the drive correction's rates."""
    return n_particles * particle_volume(d_p) * (rho_p - rho_g) * gravity


def buoyant_weight(n_particles: int, d_p: float, phi: float, mat: Material) -> float:
    """Total buoyant weight N V_p (rho_p - rho_bar) |g| of the solids [N].

    At statistical steady state in the periodic box the domain-total drag
    equals this (method.md section 2).
    """
    rho_bar = mixture_density(phi, mat.rho_p, mat.rho_g)
    return n_particles * particle_volume(d_p) * (mat.rho_p - rho_bar) * mat.gravity


# --------------------------------------------------------------------------- drag


def wen_yu_cd(re: ArrayLike) -> FloatArray:
    """Schiller-Naumann drag coefficient with Wen & Yu's cap at Re >= 1000.

    ``re`` must be the voidage-weighted Reynolds number. ``re = 0`` gives ``inf``
    (use the ``*_beta`` functions, which are finite there).
    """
    re = np.asarray(re, dtype=np.float64)
    with np.errstate(divide="ignore"):
        cd = np.where(re < 1000.0, 24.0 / re * (1.0 + 0.15 * re**0.687), 0.44)
    return cd


def _cd_re(re: FloatArray) -> FloatArray:
    """C_d * Re, finite at Re = 0 (equals 24 there)."""
    return np.where(re < 1000.0, 24.0 * (1.0 + 0.15 * re**0.687), 0.44 * re)


def wen_yu_beta_particle(
    phi: ArrayLike, slip: ArrayLike, d_p: float, rho_g: float, mu_g: float
) -> FloatArray:
    """Per-particle Wen & Yu coefficient beta_i [kg/s]: f_d = beta_i (u_g - v).

    beta_i = 3/4 C_d(Re) rho_g eps^-1.65 |w| V_p / d_p with Re = eps rho_g |w| d_p / mu_g.
    Written through C_d Re so that zero slip gives the Stokes limit, not NaN.
    """
    eps = 1.0 - np.asarray(phi, dtype=np.float64)
    w = np.abs(np.asarray(slip, dtype=np.float64))
    re = eps * rho_g * w * d_p / mu_g
    # 3/4 C_d rho |w| V_p / d = 3/4 (C_d Re) mu V_p / (eps d^2)
    return 0.75 * _cd_re(re) * mu_g * particle_volume(d_p) / (eps * d_p**2) * eps**-1.65


def wen_yu_beta_volume(
    phi: ArrayLike, slip: ArrayLike, d_p: float, rho_g: float, mu_g: float
) -> FloatArray:
    """Wen & Yu coefficient per unit mixture volume beta [kg/(m^3 s)].

    beta = 3/4 C_d rho_g eps phi |w| eps^-2.65 / d_p = beta_i phi / V_p.
    """
    phi_a = np.asarray(phi, dtype=np.float64)
    return wen_yu_beta_particle(phi_a, slip, d_p, rho_g, mu_g) * phi_a / particle_volume(d_p)


def wen_yu_beta_openfoam(
    phi: ArrayLike, slip: ArrayLike, d_p: float, rho_g: float, mu_g: float
) -> FloatArray:
    """OpenFOAM's WenYuDrag particle coefficient (DPMFoam, model B): beta_i / eps."""
    eps = 1.0 - np.asarray(phi, dtype=np.float64)
    return wen_yu_beta_particle(phi, slip, d_p, rho_g, mu_g) / eps


def wen_yu_terminal_velocity(
    d_p: float,
    phi: float,
    mat: Material,
    *,
    buoyancy_density: float | None = None,
    model: str = "A",
) -> float:
    """Settling speed at which Wen & Yu drag balances the buoyant weight of a particle.

    ``buoyancy_density`` defaults to the gas density (a single particle); pass the
    mixture density for a homogeneous suspension in the periodic box. ``model`` ``A`` is
    beta_i (the paper, CFDEMcoupling), ``B`` OpenFOAM's WenYuDrag (beta_i / eps).
    """
    rho_b = mat.rho_g if buoyancy_density is None else buoyancy_density
    weight = particle_volume(d_p) * (mat.rho_p - rho_b) * mat.gravity
    if model not in ("A", "B"):
        raise ValueError(f"Wen & Yu model {model!r}: A (beta_i) or B (beta_i / eps)")
    coefficient = wen_yu_beta_particle if model == "A" else wen_yu_beta_openfoam

    def residual(w: float) -> float:
        return float(coefficient(phi, w, d_p, mat.rho_g, mat.mu_g)) * w - weight

    hi = 10.0 * stokes_terminal_velocity(d_p, mat.rho_p, mat.rho_g, mat.mu_g, mat.gravity)
    return float(brentq(residual, 0.0, hi, xtol=1e-14, rtol=1e-12))


# ------------------------------------------------------------- Wallis' criterion


def harris_crighton_stress(
    phi: float, p_solid: float, beta: float, alpha_packed: float, eps: float
) -> float:
    """MPPICFoam's HarrisCrighton particle stress [Pa]:
    P phi^beta / max(a_p - phi, eps (1 - phi))."""
    return p_solid * phi**beta / max(alpha_packed - phi, eps * (1.0 - phi))


def harris_crighton_slope(
    phi: float, p_solid: float, beta: float, alpha_packed: float, eps: float
) -> float:
    """d tau / d phi of :func:`harris_crighton_stress` [Pa], away from packing
    (a_p - phi > eps (1 - phi)): tau (beta / phi + 1 / (a_p - phi))."""
    if alpha_packed - phi <= eps * (1.0 - phi):
        raise ValueError(f"phi = {phi:g} is in the packed limit of HarrisCrighton")
    tau = harris_crighton_stress(phi, p_solid, beta, alpha_packed, eps)
    return tau * (beta / phi + 1.0 / (alpha_packed - phi))


def dynamic_wave_speed(mat: Material, stress_slope: float) -> float:
    """Wallis' dynamic (elastic) wave speed sqrt((d p_s / d phi) / rho_p) [m/s], relative to
    the particles."""
    return math.sqrt(stress_slope / mat.rho_p)


def kinematic_wave_speed(phi: float, d_p: float, mat: Material, *, h: float = 1e-5) -> float:
    """Wallis' kinematic (continuity) wave speed of a homogeneous suspension at ``phi``,
    relative to the particles [m/s]: phi |dU/dphi| with U = (1 - phi) w the gas's superficial
    velocity relative to them (Wallis' (1 - eps) dU/deps; central difference of step ``h``).

    Frame-independent, as the dynamic speed it is compared with: in the frame of zero mixture
    volume flux the wave runs at d[phi (1 - phi) w]/dphi and the particles at (1 - phi) w, and
    the difference is phi d[(1 - phi) w]/dphi. w is the uniform suspension's slip with the
    forces DPMFoam and MPPICFoam apply (OpenFOAM's Wen & Yu drag, gravity with the *gas*
    buoyancy, no pressure-gradient force on the particles: model-B-style), the slip the
    per-case check divides by. With Richardson & Zaki's U = v_t (1 - phi)^n it is
    n v_t phi (1 - phi)^(n-1).
    """

    def superficial(f: float) -> float:
        return (1.0 - f) * wen_yu_terminal_velocity(d_p, f, mat, model="B")

    return phi * abs(superficial(phi + h) - superficial(phi - h)) / (2.0 * h)


def wallis_ratio(
    phi: float,
    d_p: float,
    mat: Material,
    *,
    p_solid: float,
    beta: float,
    alpha_packed: float,
    eps: float,
) -> float:
    """Wallis' criterion for MPPICFoam's HarrisCrighton stress: the dynamic over the kinematic
    wave speed at ``phi``; above 1 the uniform suspension is stable, below 1 it is not."""
    slope = harris_crighton_slope(phi, p_solid, beta, alpha_packed, eps)
    return dynamic_wave_speed(mat, slope) / kinematic_wave_speed(phi, d_p, mat)


# ------------------------------------------------------------------------ contacts


def effective_modulus(young: float, poisson: float) -> float:
    """Y* for two equal particles: 1/Y* = 2 (1 - nu^2) / Y."""
    return young / (2.0 * (1.0 - poisson**2))


def hertz_contact_time(d_p: float, mat: Material, impact_speed: float) -> float:
    """Duration of an undamped Hertz collision of two equal spheres [s].

    t_c = 2.868 (m*^2 / (r* Y*^2 v))^(1/5) with m* = m/2, r* = d_p/4.
    """
    if impact_speed <= 0.0:
        raise ValueError(f"impact speed must be positive, got {impact_speed}")
    m_star = particle_mass(d_p, mat.rho_p) / 2.0
    r_star = d_p / 4.0
    y_star = effective_modulus(mat.young, mat.poisson)
    return 2.868 * (m_star**2 / (r_star * y_star**2 * impact_speed)) ** 0.2


def openfoam_subcycles(
    d_p: float, mat: Material, dt: float, fastest: float, resolution_steps: float
) -> int:
    """Collision sub-cycles DPMFoam takes in a fluid step ``dt`` when its fastest particle
    moves at ``fastest`` (|U| + |omega| d/2) [m/s]: OpenFOAM's PairSpringSliderDashpot::
    nSubCycles, ceil(dt / t_min) with t_min = 5.429675 R (rho / (Y* sqrt(2 U)))^0.4 / steps,
    R = d_p/4 (the pair's effective radius) and 2 U the worst-case relative speed. Its
    contact time is 1.87x shorter than ``hertz_contact_time`` at the same speed, so it takes
    about twice the sub-cycles a Hertz estimate would; its wall model (R = d_p/2, U) fewer.
    """
    if fastest <= 0.0:
        return 1
    y_star = effective_modulus(mat.young, mat.poisson)
    t_min = 5.429675 * (d_p / 4.0) * (mat.rho_p / (y_star * math.sqrt(2.0 * fastest))) ** 0.4
    return max(1, math.ceil(dt / (t_min / resolution_steps)))


def tsuji_restitution(alpha: float) -> float:
    """Coefficient of restitution of OpenFOAM's pairSpringSliderDashpot for damping ``alpha``.

    The model is m* x'' = -k x^1.5 - alpha sqrt(m* k) x^0.25 x' (Tsuji et al. 1992), whose
    restitution depends on alpha only; it is found by integrating one collision in
    units where m* = k = 1 and the impact speed is 1.
    """
    if alpha < 0.0:
        raise ValueError(f"alpha must be >= 0, got {alpha}")

    def rhs(_t: float, y: FloatArray) -> list[float]:
        x, v = y
        xp = max(x, 0.0)
        return [v, -(xp**1.5) - alpha * xp**0.25 * v]

    def separated(_t: float, y: FloatArray) -> float:
        return float(y[0])

    separated.terminal = True  # type: ignore[attr-defined]
    separated.direction = -1  # type: ignore[attr-defined]
    sol = solve_ivp(
        rhs, (0.0, 50.0), [1e-12, 1.0], events=separated, rtol=1e-10, atol=1e-13, max_step=0.01
    )
    if not sol.t_events[0].size:
        return 0.0  # overdamped: the particles never separate
    return float(-sol.y_events[0][0][1])


def tsuji_alpha(restitution: float) -> float:
    """Damping ``alpha`` of pairSpringSliderDashpot that gives ``restitution`` (0 < e <= 1)."""
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"restitution must be in (0, 1], got {restitution}")
    if restitution == 1.0:
        return 0.0
    return float(brentq(lambda a: tsuji_restitution(a) - restitution, 0.0, 3.0, xtol=1e-8))
