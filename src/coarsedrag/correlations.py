"""Published filtered-drag corrections to compare with (method.md section 5).

All return ``H`` or ``h`` such that the corrected drag is ``(1 - H) beta``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

PHI_MAX_PARMENTIER = 0.587

#: Joins of the piecewise h2D of Igci & Sundaresan (2011a), as coded in MFiX.
IGCI_JOINS = (0.0012, 0.014, 0.25, 0.455, 0.59)


def igci_h2d(phi: ArrayLike) -> FloatArray:
    """Igci & Sundaresan (2011a) h2D(phi), the filter-size independent part of H."""
    p = np.asarray(phi, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        branches = [
            2.7 * np.abs(p) ** 0.234,
            -0.019 * np.abs(p) ** -0.455 + 0.963,
            0.868 * np.exp(-0.38 * p) - 0.176 * np.exp(-119.2 * p),
            -4.59e-5 * np.exp(19.75 * p) + 0.852 * np.exp(-0.268 * p),
            (p - 0.59) * (-1501.0 * p**3 + 2203.0 * p**2 - 1054.0 * p + 162.0),
        ]
    j = IGCI_JOINS
    conds = [p < j[0], p < j[1], p < j[2], p < j[3], p <= j[4]]
    return np.asarray(np.select(conds, branches, default=0.0), dtype=np.float64)


def igci_filter_function(filter_width: ArrayLike, v_t: float, gravity: float) -> FloatArray:
    """f = Fr_f^-1.3 / (1.5 + Fr_f^-1.3), Fr_f = v_t^2 / (g Delta_f); f -> 1 as Delta_f -> inf."""
    fr = v_t**2 / (gravity * np.asarray(filter_width, dtype=np.float64))
    a = fr**-1.3
    return a / (1.5 + a)


def igci_correction(
    phi: ArrayLike, filter_width: ArrayLike, v_t: float, gravity: float
) -> FloatArray:
    """Igci & Sundaresan (2011a) correction factor 1 - f(Fr_f) h2D(phi)."""
    return 1.0 - igci_filter_function(filter_width, v_t, gravity) * igci_h2d(phi)


def parmentier_h(phi: ArrayLike, phi_max: float = PHI_MAX_PARMENTIER) -> FloatArray:
    """Parmentier et al. (2012) h(phi) = sqrt(x) (1 - x)^2 (1 - 1.88 x + 5.16 x^2), x = phi/phi_max.

    Zero outside 0 <= phi <= phi_max.
    """
    x = np.asarray(phi, dtype=np.float64) / phi_max
    inside = (x >= 0.0) & (x <= 1.0)
    xc = np.clip(x, 0.0, 1.0)
    h = np.sqrt(xc) * (1.0 - xc) ** 2 * (1.0 - 1.88 * xc + 5.16 * xc**2)
    return np.where(inside, h, 0.0)


def parmentier_correction(
    phi: ArrayLike, kappa: float, phi_max: float = PHI_MAX_PARMENTIER
) -> FloatArray:
    """Delta_f -> infinity correction 1 - kappa h(phi) (method.md section 6)."""
    return 1.0 - kappa * parmentier_h(phi, phi_max)


# --- Radl & Sundaresan (2014), as coded in CFDEMcoupling-PFM's BeetstraDrag ----------------
# Both a(phi) and h(phi) are piecewise cubics c0 + c1 x + c2 x^2 + c3 x^3 in x = phi - phi_0;
# each row below is (phi_0, (c0, c1, c2, c3)) of one branch, between consecutive joins (the
# last open-ended). The coefficients are those of method.md section 5, checked against the
# public code (BeetstraDrag.C, functions a and h).

#: Joins of the piecewise a(phi) of Radl & Sundaresan (2014). a jumps at 0.016 (21.51 -> 2.46)
#: and at 0.40 (1.88 -> 1.79): the published fit is discontinuous there, kept as published.
RADL_A_JOINS = (0.016, 0.10, 0.18, 0.25, 0.40)
_RADL_A = (
    (0.0, (21.51, 0.0, 0.0, 0.0)),
    (0.0, (1.96, 29.40, 164.91, -1923.0)),
    (0.10, (4.63, 4.68, -412.04, 2254.0)),
    (0.18, (3.52, -17.99, 128.80, -603.0)),
    (0.25, (2.68, -8.20, 2.18, 112.33)),
    (0.0, (1.79, 0.0, 0.0, 0.0)),
)

#: Joins of the piecewise h(phi) of Radl & Sundaresan (2014); h is continuous at each to the
#: printed precision of its coefficients (largest mismatch 1e-3, at 0.34).
RADL_H_JOINS = (0.03, 0.08, 0.12, 0.18, 0.34, 0.48, 0.55)
_RADL_H = (
    (0.0, (0.0, 7.97, 0.0, 0.0)),
    (0.03, (0.239, 4.640, -4.410, 253.630)),
    (0.08, (0.492, 6.100, 33.630, -789.600)),
    (0.12, (0.739, 5.010, -61.100, 310.800)),
    (0.18, (0.887, 1.030, -5.170, 5.990)),
    (0.34, (0.943, -0.170, -2.290, -9.120)),
    (0.48, (0.850, -1.350, -6.130, -132.600)),
    (0.55, (0.680, -2.340, -225.200, 0.0)),
)

#: Where the last branch of the Radl & Sundaresan h(phi) reaches zero (exactly 0.60 with the
#: published coefficients); above it h < 0, a correction > 1, and the fit is not used.
PHI_MAX_RADL = 0.60


def _piecewise_cubic(p: FloatArray, joins: tuple[float, ...], rows: tuple) -> FloatArray:
    """Branch k for joins[k-1] <= p < joins[k], the last branch for p >= joins[-1]."""
    k = np.searchsorted(np.asarray(joins), p, side="right")
    out = np.zeros_like(p)
    for i, (phi0, (c0, c1, c2, c3)) in enumerate(rows):
        x = p - phi0
        out = np.where(k == i, c0 + x * (c1 + x * (c2 + x * c3)), out)
    return out


def radl_sundaresan_a(phi: ArrayLike) -> FloatArray:
    """Radl & Sundaresan (2014) a(phi), the factor of L_c/Delta in H (as coded in
    CFDEMcoupling-PFM's BeetstraDrag). Piecewise, discontinuous at 0.016 and 0.40
    (``RADL_A_JOINS``); constant 21.51 below 0.016 and 1.79 from 0.40 on."""
    p = np.asarray(phi, dtype=np.float64)
    return _piecewise_cubic(p, RADL_A_JOINS, _RADL_A)


def radl_sundaresan_h(phi: ArrayLike) -> FloatArray:
    """Radl & Sundaresan (2014) h(phi), the Delta -> infinity limit of H (as coded in
    CFDEMcoupling-PFM's BeetstraDrag). Piecewise cubic, continuous at ``RADL_H_JOINS``;
    h = 7.97 phi below 0.03, so h(0) = 0. Evaluated as coded everywhere: h < 0 above
    ``PHI_MAX_RADL`` (radl_sundaresan_correction returns NaN there)."""
    p = np.asarray(phi, dtype=np.float64)
    return _piecewise_cubic(p, RADL_H_JOINS, _RADL_H)


def radl_sundaresan_length(u_t: float, gravity: float, d_p: float) -> float:
    """L_c = (u_t^2/g) Fr_p^(-2/3) with Fr_p = u_t^2/(g d_p), i.e. d_p Fr_p^(1/3)."""
    fr_p = u_t**2 / (gravity * d_p)
    return u_t**2 / gravity * fr_p ** (-2.0 / 3.0)


def radl_sundaresan_correction(
    phi: ArrayLike, filter_width: ArrayLike, u_t: float, gravity: float, d_p: float
) -> FloatArray:
    """Radl & Sundaresan (2014) correction factor 1 - H, H = h(phi) / (a(phi) L_c/Delta + 1).

    ``filter_width`` is Delta (the cell size in CFDEMcoupling-PFM), ``u_t`` the single-particle
    terminal velocity (CFDEMcoupling-PFM takes Beetstra's), ``d_p`` the particle diameter;
    L_c is :func:`radl_sundaresan_length`. 1 - H -> 1 as Delta -> 0 and -> 1 - h(phi) as
    Delta -> infinity, and 0 < 1 - H <= 1 wherever it is defined. NaN where the fit does not
    apply: phi < 0 or phi > ``PHI_MAX_RADL`` (where h < 0), or Delta < 0.
    """
    p = np.asarray(phi, dtype=np.float64)
    delta = np.asarray(filter_width, dtype=np.float64)
    lc = radl_sundaresan_length(u_t, gravity, d_p)
    with np.errstate(divide="ignore"):
        big_h = radl_sundaresan_h(p) / (radl_sundaresan_a(p) * lc / delta + 1.0)
    valid = (p >= 0.0) & (p <= PHI_MAX_RADL) & (delta >= 0.0)
    return np.where(valid, 1.0 - big_h, np.nan)


# --- Schneiderbauer & Pirker (2014), as coded in fmuni/filteredTFM --------------------------

#: phi_max of Schneiderbauer & Pirker's phi* = phi/phi_max. filteredTFM takes the dispersed
#: phase's alphaMax from the case; 0.63 (random close packing) is an assumption here.
PHI_MAX_SCHNEIDERBAUER = 0.63

#: The pole of h_Delta = Delta*^2.664 / (Delta*^2.664 - 25.89), as transcribed: Delta* ~ 3.39.
SP_POLE_DELTA_STAR = 25.89 ** (1.0 / 2.664)

#: Smallest Delta* = Delta g/u_t^2 where the transcribed fit is used (method.md section 5):
#: h_Delta is 1.06 there and falls to 1 as Delta* grows; just above the pole it gives H > 1.
SP_MIN_DELTA_STAR = 10.0


def schneiderbauer_pirker_delta_star(
    filter_width: ArrayLike, u_t: float, gravity: float
) -> FloatArray:
    """Dimensionless filter size Delta* = Delta g / u_t^2 (filteredTFM's filterSize)."""
    return np.asarray(filter_width, dtype=np.float64) * gravity / u_t**2


def schneiderbauer_pirker_h_phi(
    phi: ArrayLike, phi_max: float = PHI_MAX_SCHNEIDERBAUER
) -> FloatArray:
    """h_phi = (-6.743 x^2 + 6.728 x) / (x^3 - 7.247 x^2 + 6.289 x + 0.384), x = phi/phi_max."""
    x = np.asarray(phi, dtype=np.float64) / phi_max
    return (-6.743 * x**2 + 6.728 * x) / (x**3 - 7.247 * x**2 + 6.289 * x + 0.384)


def schneiderbauer_pirker_h_delta(delta_star: ArrayLike) -> FloatArray:
    """h_Delta = Delta*^2.664 / (Delta*^2.664 - 25.89), as transcribed (pole at Delta* ~ 3.39,
    -> 1 as Delta* -> infinity)."""
    d = np.asarray(delta_star, dtype=np.float64) ** 2.664
    with np.errstate(divide="ignore", invalid="ignore"):
        return d / (d - 25.89)


def schneiderbauer_pirker_valid(
    phi: ArrayLike,
    filter_width: ArrayLike,
    u_t: float,
    gravity: float,
    phi_max: float = PHI_MAX_SCHNEIDERBAUER,
) -> NDArray[np.bool_]:
    """Where :func:`schneiderbauer_pirker_correction` is defined: 0 <= phi <= phi_max and
    Delta* >= ``SP_MIN_DELTA_STAR``."""
    p = np.asarray(phi, dtype=np.float64)
    ds = schneiderbauer_pirker_delta_star(filter_width, u_t, gravity)
    return (p >= 0.0) & (p <= phi_max) & (ds >= SP_MIN_DELTA_STAR)


def schneiderbauer_pirker_correction(
    phi: ArrayLike,
    filter_width: ArrayLike,
    u_t: float,
    gravity: float,
    slip_star: ArrayLike = 1.0,
    phi_max: float = PHI_MAX_SCHNEIDERBAUER,
) -> FloatArray:
    """Schneiderbauer & Pirker (2014) correction factor, as coded in fmuni/filteredTFM:
    (1 - h_phi h_Delta) |u*_slip|^(-9 f_phi f_Delta), f_phi = phi (phi_max - phi),
    f_Delta = Delta*^5 / (Delta*^5 + 1024), Delta* = Delta g/u_t^2, u*_slip = slip / u_t
    (one slip component). With ``slip_star`` = 1 (the paper's Fig. 6) it is 1 - h_phi h_Delta,
    -> 1 - h_phi as Delta* -> infinity.

    NaN outside :func:`schneiderbauer_pirker_valid` (Delta* < ``SP_MIN_DELTA_STAR``, where
    the transcribed h_Delta approaches its pole, or phi outside [0, phi_max]) and where
    ``slip_star`` = 0 (the factor diverges; filteredTFM adds 1e-10). Between
    0.998 phi_max and phi_max h_phi < 0 and the factor slightly exceeds 1, as coded.
    """
    p = np.asarray(phi, dtype=np.float64)
    ds = schneiderbauer_pirker_delta_star(filter_width, u_t, gravity)
    slip = np.abs(np.asarray(slip_star, dtype=np.float64))
    f_phi = p * (phi_max - p)
    f_delta = ds**5 / (ds**5 + 1024.0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        big_h = schneiderbauer_pirker_h_phi(p, phi_max) * schneiderbauer_pirker_h_delta(ds)
        corr = (1.0 - big_h) * slip ** (-9.0 * f_phi * f_delta)
    valid = schneiderbauer_pirker_valid(p, filter_width, u_t, gravity, phi_max)
    return np.where(valid & (slip > 0.0), corr, np.nan)
