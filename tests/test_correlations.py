"""Published correlations: joins, limits, and the numbers method.md quotes."""

import numpy as np
import pytest

from coarsedrag import correlations as c


@pytest.mark.parametrize("join", c.IGCI_JOINS[:-1])
def test_igci_h2d_nearly_continuous_at_joins(join):
    below, above = c.igci_h2d(join - 1e-12), c.igci_h2d(join + 1e-12)
    # MFiX's fit is continuous to about 2e-3 at its joins
    assert abs(below - above) < 2.5e-3


def test_igci_h2d_vanishes_at_and_beyond_close_packing():
    assert c.igci_h2d(0.59) == pytest.approx(0.0, abs=1e-10)
    assert c.igci_h2d(0.62) == 0.0
    assert c.igci_h2d(0.0) == 0.0
    phi = np.linspace(0, 0.59, 500)
    assert np.all(c.igci_h2d(phi) >= 0) and np.all(c.igci_h2d(phi) < 1)


def test_igci_filter_function_limits():
    v_t, g = 0.255, 9.81
    assert c.igci_filter_function(1e6, v_t, g) == pytest.approx(1.0, abs=1e-6)
    assert c.igci_filter_function(1e-9, v_t, g) == pytest.approx(0.0, abs=1e-6)
    widths = np.geomspace(1e-4, 1, 20)
    f = c.igci_filter_function(widths, v_t, g)
    assert np.all(np.diff(f) > 0)


def test_parmentier_minimum_with_kappa_3_1():
    phi = np.linspace(0, 0.587, 200001)
    corr = c.parmentier_correction(phi, 3.1)
    assert corr.min() == pytest.approx(0.24, abs=0.01)
    assert phi[corr.argmin()] == pytest.approx(0.24, abs=0.01)
    assert corr[0] == 1.0 and corr[-1] == pytest.approx(1.0)


def test_parmentier_h_zero_outside_range():
    assert c.parmentier_h(-0.1) == 0 and c.parmentier_h(0.6) == 0


# Radl & Sundaresan (2014), as coded in CFDEMcoupling-PFM's BeetstraDrag

U_T, G, D_P = 0.255, 9.81, 75e-6  # about the 75 um case of Table 1 (Stokes v_t)


@pytest.mark.parametrize("join", c.RADL_H_JOINS)
def test_radl_h_continuous_at_joins(join):
    below, above = c.radl_sundaresan_h(join - 1e-12), c.radl_sundaresan_h(join + 1e-12)
    # to the printed precision of the coefficients: the largest mismatch is 0.98e-3 (at 0.34)
    assert abs(below - above) < 1.1e-3
    assert abs(below - above) / above < 1.1e-3


def test_radl_a_jumps_where_the_published_fit_does():
    # a silently 'fixed' transcription would be continuous at these two joins
    assert c.radl_sundaresan_a(0.016 - 1e-12) == pytest.approx(21.51)
    assert c.radl_sundaresan_a(0.016) == pytest.approx(
        1.96 + 29.40 * 0.016 + 164.91 * 0.016**2 - 1923 * 0.016**3
    )
    assert c.radl_sundaresan_a(0.016 - 1e-12) - c.radl_sundaresan_a(0.016 + 1e-12) > 19.0
    below = 2.68 - 8.20 * 0.15 + 2.18 * 0.15**2 + 112.33 * 0.15**3  # 1.878
    assert c.radl_sundaresan_a(0.40 - 1e-12) == pytest.approx(below)
    assert c.radl_sundaresan_a(0.40) == 1.79 and c.radl_sundaresan_a(0.5) == 1.79
    assert below - 1.79 > 0.08
    # and nowhere else: continuous to the printed precision at the other joins
    for join in (0.10, 0.18, 0.25):
        lo, hi = c.radl_sundaresan_a(join - 1e-12), c.radl_sundaresan_a(join + 1e-12)
        assert abs(lo - hi) / hi < 2e-3


def test_radl_h_vanishes_at_zero_and_at_0_6():
    assert c.radl_sundaresan_h(0.0) == 0.0
    assert c.radl_sundaresan_h(0.01) == pytest.approx(0.0797)
    assert c.radl_sundaresan_h(c.PHI_MAX_RADL) == pytest.approx(0.0, abs=1e-12)
    assert c.radl_sundaresan_h(0.61) < 0
    phi = np.linspace(1e-6, 0.6 - 1e-6, 2001)
    assert np.all(c.radl_sundaresan_h(phi) > 0) and np.all(c.radl_sundaresan_h(phi) < 1)


@pytest.mark.parametrize("phi", [0.005, 0.05, 0.2, 0.45, 0.58])
def test_radl_limits_in_filter_width(phi):
    tiny = c.radl_sundaresan_correction(phi, 1e-12, U_T, G, D_P)
    huge = c.radl_sundaresan_correction(phi, 1e9, U_T, G, D_P)
    assert tiny == pytest.approx(1.0, abs=1e-8)
    assert c.radl_sundaresan_correction(phi, 0.0, U_T, G, D_P) == 1.0
    assert huge == pytest.approx(1.0 - c.radl_sundaresan_h(phi), rel=1e-6)
    widths = np.geomspace(1e-5, 1.0, 30)
    assert np.all(np.diff(c.radl_sundaresan_correction(phi, widths, U_T, G, D_P)) < 0)


def test_radl_value_by_hand():
    # phi = 0.2: the branches starting at 0.18, x = 0.02; Delta = 9 d_p
    a = 3.52 - 17.99 * 0.02 + 128.80 * 0.02**2 - 603.0 * 0.02**3  # 3.206896
    h = 0.887 + 1.030 * 0.02 - 5.170 * 0.02**2 + 5.990 * 0.02**3  # 0.90557992
    fr_p = 0.255**2 / (9.81 * 75e-6)  # 88.38
    l_c = 0.255**2 / 9.81 * fr_p ** (-2.0 / 3.0)  # 3.341e-4 m = 4.454 d_p
    expected = 1.0 - h / (a * l_c / (9 * 75e-6) + 1.0)  # 0.6500
    assert expected == pytest.approx(0.6500, abs=1e-4)
    assert c.radl_sundaresan_length(U_T, G, D_P) == pytest.approx(l_c, rel=1e-12)
    got = c.radl_sundaresan_correction(0.2, 9 * D_P, U_T, G, D_P)
    assert got == pytest.approx(expected, rel=1e-12)
    # one point in every other branch of h and a (Delta -> infinity isolates h)
    hand_h = {
        0.02: 7.97 * 0.02,
        0.05: 0.239 + 4.640 * 0.02 - 4.410 * 0.02**2 + 253.630 * 0.02**3,
        0.10: 0.492 + 6.100 * 0.02 + 33.630 * 0.02**2 - 789.600 * 0.02**3,
        0.15: 0.739 + 5.010 * 0.03 - 61.100 * 0.03**2 + 310.800 * 0.03**3,
        0.40: 0.943 - 0.170 * 0.06 - 2.290 * 0.06**2 - 9.120 * 0.06**3,
        0.50: 0.850 - 1.350 * 0.02 - 6.130 * 0.02**2 - 132.600 * 0.02**3,
        0.57: 0.680 - 2.340 * 0.02 - 225.200 * 0.02**2,
    }
    for phi, h in hand_h.items():
        assert c.radl_sundaresan_h(phi) == pytest.approx(h, rel=1e-12), phi
    hand_a = {
        0.01: 21.51,
        0.05: 1.96 + 29.40 * 0.05 + 164.91 * 0.05**2 - 1923.0 * 0.05**3,
        0.15: 4.63 + 4.68 * 0.05 - 412.04 * 0.05**2 + 2254.0 * 0.05**3,
        0.30: 2.68 - 8.20 * 0.05 + 2.18 * 0.05**2 + 112.33 * 0.05**3,
        0.55: 1.79,
    }
    for phi, a in hand_a.items():
        assert c.radl_sundaresan_a(phi) == pytest.approx(a, rel=1e-12), phi


def test_radl_nan_outside_its_range():
    assert np.isnan(c.radl_sundaresan_correction(0.61, 9 * D_P, U_T, G, D_P))
    assert np.isnan(c.radl_sundaresan_correction(-0.01, 9 * D_P, U_T, G, D_P))
    assert np.isnan(c.radl_sundaresan_correction(0.2, -1.0, U_T, G, D_P))
    assert c.radl_sundaresan_correction(0.6, 9 * D_P, U_T, G, D_P) == pytest.approx(1.0)


def test_radl_correction_between_zero_and_one():
    phi = np.linspace(0.0, 0.55, 551)[1:]
    for width in np.geomspace(D_P, 1.0, 15):
        corr = c.radl_sundaresan_correction(phi, width, U_T, G, D_P)
        assert np.all(corr > 0) and np.all(corr <= 1)


# Schneiderbauer & Pirker (2014), as coded in fmuni/filteredTFM


def _width(delta_star):
    return delta_star * U_T**2 / G


def test_sp_pole_and_valid_range():
    assert c.SP_POLE_DELTA_STAR == pytest.approx(3.392, abs=1e-3)
    assert c.SP_MIN_DELTA_STAR >= 10.0
    assert c.schneiderbauer_pirker_delta_star(_width(20.0), U_T, G) == pytest.approx(20.0)
    for bad in (0.5, c.SP_POLE_DELTA_STAR, 5.0, 9.99):
        assert np.isnan(c.schneiderbauer_pirker_correction(0.2, _width(bad), U_T, G))
    assert np.isfinite(c.schneiderbauer_pirker_correction(0.2, _width(10.0), U_T, G))
    for phi in (-0.01, c.PHI_MAX_SCHNEIDERBAUER + 0.01):
        assert np.isnan(c.schneiderbauer_pirker_correction(phi, _width(20.0), U_T, G))
    assert np.isnan(c.schneiderbauer_pirker_correction(0.2, _width(20.0), U_T, G, slip_star=0.0))
    mask = c.schneiderbauer_pirker_valid(
        [0.2, 0.2, 0.7], _width(np.array([20.0, 5.0, 20.0])), U_T, G
    )
    assert mask.tolist() == [True, False, False]


@pytest.mark.parametrize("phi", [0.01, 0.1, 0.3, 0.5])
def test_sp_tends_to_h_phi_for_wide_filters(phi):
    huge = c.schneiderbauer_pirker_correction(phi, _width(1e6), U_T, G)
    assert huge == pytest.approx(1.0 - c.schneiderbauer_pirker_h_phi(phi), rel=1e-9)
    assert c.schneiderbauer_pirker_h_delta(1e6) == pytest.approx(1.0, abs=1e-12)
    assert c.schneiderbauer_pirker_h_delta(10.0) > 1.0  # as transcribed: from above


def test_sp_value_by_hand():
    # phi = 0.2, phi_max = 0.63, Delta* = 20
    x = 0.2 / 0.63
    h_phi = (-6.743 * x**2 + 6.728 * x) / (x**3 - 7.247 * x**2 + 6.289 * x + 0.384)  # 0.86575
    h_delta = 20.0**2.664 / (20.0**2.664 - 25.89)  # 1.00893
    expected = 1.0 - h_phi * h_delta
    assert expected == pytest.approx(0.1265, abs=1e-4)
    got = c.schneiderbauer_pirker_correction(0.2, _width(20.0), U_T, G, phi_max=0.63)
    assert got == pytest.approx(expected, rel=1e-12)
    # the slip factor |u*|^(-9 f_phi f_Delta), f_phi = phi (phi_max - phi)
    f = 0.2 * (0.63 - 0.2) * 20.0**5 / (20.0**5 + 1024.0)
    slow = c.schneiderbauer_pirker_correction(0.2, _width(20.0), U_T, G, slip_star=0.5)
    assert slow == pytest.approx(expected * 0.5 ** (-9.0 * f), rel=1e-12)
    both = c.schneiderbauer_pirker_correction(0.2, _width(20.0), U_T, G, slip_star=-0.5)
    assert both == pytest.approx(slow, rel=1e-12)  # per component, by magnitude


def test_sp_correction_between_zero_and_one_at_unit_slip():
    phi = np.linspace(0.0, 0.55, 551)[1:]
    for delta_star in np.geomspace(c.SP_MIN_DELTA_STAR, 1e4, 15):
        corr = c.schneiderbauer_pirker_correction(phi, _width(delta_star), U_T, G)
        assert np.all(np.isfinite(corr))
        assert np.all(corr > 0) and np.all(corr <= 1)


def test_no_scene_reaches_the_sp_range():
    """README: with the Stokes v_t, Delta* <= 0.8 for every filter of every scene (the
    largest: 21 d_p at 50 um), so the S&P curve is never drawn."""
    from pathlib import Path

    from coarsedrag import config

    largest = 0.0
    for path in sorted((Path(__file__).parents[1] / "config" / "scenes").glob("*.yaml")):
        cfg = config.validate(config.load(path.stem))
        for case in config.cases(cfg):
            width = max(cfg["analysis"]["filter_cells"]) * case.cell_size
            ds = c.schneiderbauer_pirker_delta_star(width, case.v_t, case.material.gravity)
            largest = max(largest, float(ds))
    assert 0.79 < largest <= 0.81 < c.SP_MIN_DELTA_STAR
