"""The dynamic adjustment of kappa (Parmentier et al. 2012), tested a priori (method.md 6a).

A coarse simulation at filter width Delta has only the Delta-level fields phi_bar, u~_g
(gas-Favre) and u~_s (solids-Favre). A test filter t (``test_cells``, Delta + 2 cells as the
authors' code) applied to them gives phi^ = <phi_bar>_t, u^_g = <(1 - phi_bar) u~_g>_t /
(1 - phi^), u^_s = <phi_bar u~_s>_t / phi^, and the drift resolved between the two levels

    L = <phi_bar (u~_g - u~_s)>_t - phi^ (u^_g - u^_s)   (= <phi_bar u~_g>_t - phi^ u^_g).

With the subgrid drift flux D = <phi u_g> - phi_bar u~_g (phi_bar times the drift velocity)
modelled as D = K m, m(phi, f, w) = -phi h(phi) f w (so that the filtered drag is
beta(phi_bar) w~ (1 - K h f): H = K h f, Parmentier's form with kappa = K as f -> 1), the
Germano-type identity L = D(test level) - <D(Delta)>_t gives

    M = m(phi^, f_test, w^) - <m(phi_bar, f_Delta, w~)>_t,    K = sum L M / sum M M

over the domain (and per phi^ bin). ``f_delta`` and ``f_test`` are the filter function at
the two levels; :func:`igci_levels` gives them from Igci & Sundaresan's f(Fr_f) with the
test level's width sqrt(Delta^2 + t^2) (the variances of box filters add). The identity is
exact for the discrete box filters used here (tested); the model and f are assumptions.

``truth``: from the fine fields, the drift flux D(Delta) itself and the K it implies
(sum D m / sum m m at level Delta): what the dynamic K is compared with.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import correlations, filtering

FloatArray = NDArray[np.float64]


def level_fields(
    phi: FloatArray, u_g: FloatArray, u_s: FloatArray, width: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(phi_bar, u~_g, u~_s) at ``width`` cells from the fine fields."""
    _, ug = filtering.favre_filter(1.0 - phi, u_g, width)
    phi_bar, us = filtering.favre_filter(phi, u_s, width)
    return phi_bar, ug, us


def model(phi: FloatArray, f: float, w: FloatArray, phi_max: float) -> FloatArray:
    """m = -phi h(phi) f w (one component)."""
    return -phi * correlations.parmentier_h(phi, phi_max) * f * w


def drift_flux(phi: FloatArray, u_g: FloatArray, width: int, axis: int = 2) -> FloatArray:
    """D = <phi u_g>_Delta - phi_bar u~_g along ``axis``, from the fine fields."""
    gas, ug = filtering.favre_filter(1.0 - phi, u_g[..., axis], width)
    phi_bar = 1.0 - gas
    return filtering.box_filter(phi * u_g[..., axis], width) - phi_bar * ug


@dataclass(frozen=True)
class Dynamic:
    """The identity's terms at every cell and the domain K."""

    L: FloatArray
    M: FloatArray
    phi_hat: FloatArray
    K: float


def germano(
    phi_bar: FloatArray,
    ug: FloatArray,
    us: FloatArray,
    test_cells: int,
    f_delta: float,
    f_test: float,
    *,
    axis: int = 2,
    phi_max: float = correlations.PHI_MAX_PARMENTIER,
) -> Dynamic:
    """K from the Delta-level fields alone (one component, ``axis``)."""
    t = test_cells
    w_bar = ug[..., axis] - us[..., axis]
    phi_hat, ug_hat = filtering.favre_filter(1.0 - phi_bar, ug[..., axis], t)
    phi_hat, us_hat = filtering.favre_filter(phi_bar, us[..., axis], t)
    w_hat = ug_hat - us_hat
    big_l = filtering.box_filter(phi_bar * w_bar, t) - phi_hat * w_hat
    big_m = model(phi_hat, f_test, w_hat, phi_max) - filtering.box_filter(
        model(phi_bar, f_delta, w_bar, phi_max), t
    )
    mm = float(np.sum(big_m * big_m))
    k = float(np.sum(big_l * big_m) / mm) if mm > 0 else float("nan")
    return Dynamic(big_l, big_m, phi_hat, k)


def binned_k(dyn: Dynamic, edges: FloatArray) -> tuple[FloatArray, FloatArray]:
    """K per phi^ bin (sum L M / sum M M in each) and the bins' sum M M (their weight)."""
    idx = np.digitize(dyn.phi_hat.ravel(), edges) - 1
    nb = len(edges) - 1
    ok = (idx >= 0) & (idx < nb)
    lm = np.bincount(idx[ok], (dyn.L * dyn.M).ravel()[ok], nb)
    mm = np.bincount(idx[ok], (dyn.M * dyn.M).ravel()[ok], nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mm > 0, lm / np.where(mm > 0, mm, 1), np.nan), mm


def true_k(
    phi: FloatArray,
    u_g: FloatArray,
    u_s: FloatArray,
    width: int,
    f_delta: float,
    *,
    axis: int = 2,
    phi_max: float = correlations.PHI_MAX_PARMENTIER,
) -> float:
    """The K the fine data imply at level ``width``: sum D m / sum m m, D the drift flux."""
    phi_bar, ug, us = level_fields(phi, u_g, u_s, width)
    d = drift_flux(phi, u_g, width, axis)
    m = model(phi_bar, f_delta, ug[..., axis] - us[..., axis], phi_max)
    return float(np.sum(d * m) / np.sum(m * m))


def igci_levels(
    width_m: float, test_m: float, v_t: float, gravity: float
) -> tuple[float, float, float]:
    """(f_Delta, f_test, test-level width [m]) with Igci & Sundaresan's filter function,
    the test level being sqrt(Delta^2 + t^2) wide."""
    wide = float(np.hypot(width_m, test_m))
    f = correlations.igci_filter_function
    return float(f(width_m, v_t, gravity)), float(f(wide, v_t, gravity)), wide
