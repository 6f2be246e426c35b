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
