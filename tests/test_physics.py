"""Physics core against Table 1 of the paper, limits and identities."""

import math

import numpy as np
import pytest

from coarsedrag import physics

MAT = physics.Material()
PAPER_TAU = {75e-6: 0.026, 150e-6: 0.104, 300e-6: 0.416}
PAPER_VT = {75e-6: 0.255, 150e-6: 1.022, 300e-6: 4.080}
PAPER_FR = {75e-6: 88.4, 150e-6: 709.8, 300e-6: 5656.3}


@pytest.mark.parametrize("d_p", PAPER_TAU)
def test_table1_relaxation_time_and_stokes_velocity(d_p):
    tau = physics.stokes_relaxation_time(d_p, MAT.rho_p, MAT.mu_g)
    v_t = physics.stokes_terminal_velocity(d_p, MAT.rho_p, MAT.rho_g, MAT.mu_g, MAT.gravity)
    # the table truncates tau to three decimals (0.4167 s is printed 0.416)
    assert math.floor(tau * 1000) / 1000 == PAPER_TAU[d_p]
    # the table's v_t match (rho_p - rho_g) g d^2 / (18 mu) within 0.1 %
    assert v_t == pytest.approx(PAPER_VT[d_p], rel=1e-3)


@pytest.mark.parametrize("d_p", PAPER_FR)
def test_table1_froude_numbers(d_p):
    # The table's Fr_p follow from its rounded v_t to the printed digit ...
    assert round(physics.froude_number(PAPER_VT[d_p], MAT.gravity, d_p), 1) == PAPER_FR[d_p]
    # ... and from the unrounded Stokes v_t within 0.2 %.
    v_t = physics.stokes_terminal_velocity(d_p, MAT.rho_p, MAT.rho_g, MAT.mu_g, MAT.gravity)
    assert physics.froude_number(v_t, MAT.gravity, d_p) == pytest.approx(PAPER_FR[d_p], rel=2e-3)


@pytest.mark.parametrize(("phi", "millions"), [(0.02, 2.1), (0.1, 10.5), (0.2, 21.0), (0.3, 31.5)])
def test_table1_particle_counts(phi, millions):
    d_p = 75e-6
    box = 240 * 240 * 960 * d_p**3
    n = physics.particle_count(phi, box, d_p)
    assert n == round(phi * 240 * 240 * 960 * 6 / math.pi)
    # the paper's counts are 105 M x phi: ours (105.6 M x phi) agree within 0.6 %
    assert n / 1e6 == pytest.approx(millions, rel=6e-3)


def test_wen_yu_volume_and_particle_forms_agree():
    phi = np.array([0.01, 0.1, 0.3, 0.5])
    w = np.array([0.01, 0.3, 1.0, 5.0])
    d = 150e-6
    b_i = physics.wen_yu_beta_particle(phi, w, d, MAT.rho_g, MAT.mu_g)
    b_v = physics.wen_yu_beta_volume(phi, w, d, MAT.rho_g, MAT.mu_g)
    np.testing.assert_allclose(b_v, b_i * phi / physics.particle_volume(d), rtol=1e-14)
    # the explicit MFiX form 3/4 Cd rho eps phi |w| eps^-2.65 / d
    eps = 1 - phi
    cd = physics.wen_yu_cd(eps * MAT.rho_g * w * d / MAT.mu_g)
    np.testing.assert_allclose(
        b_v, 0.75 * cd * MAT.rho_g * eps * phi * w * eps**-2.65 / d, rtol=1e-12
    )


def test_wen_yu_stokes_limit_is_finite_at_zero_slip():
    d = 75e-6
    b0 = physics.wen_yu_beta_particle(0.0, 0.0, d, MAT.rho_g, MAT.mu_g)
    assert b0 == pytest.approx(3 * math.pi * MAT.mu_g * d, rel=1e-12)
    # voidage factor eps^-2.65 in the Stokes limit
    b = physics.wen_yu_beta_particle(0.2, 0.0, d, MAT.rho_g, MAT.mu_g)
    assert b == pytest.approx(3 * math.pi * MAT.mu_g * d * 0.8**-2.65, rel=1e-12)


def test_wen_yu_cap_at_re_1000():
    assert physics.wen_yu_cd(999.999) == pytest.approx(24 / 999.999 * (1 + 0.15 * 999.999**0.687))
    assert physics.wen_yu_cd(1000.0) == 0.44
    assert physics.wen_yu_cd(5e4) == 0.44


def test_openfoam_form_has_one_more_inverse_voidage():
    phi, w, d = 0.2, 0.4, 1e-4
    ratio = physics.wen_yu_beta_openfoam(phi, w, d, 1.3, 1.8e-5) / physics.wen_yu_beta_particle(
        phi, w, d, 1.3, 1.8e-5
    )
    assert ratio == pytest.approx(1 / 0.8, rel=1e-14)


def test_terminal_velocity_reduces_to_stokes_for_small_particles():
    d = 20e-6  # Re << 1
    v = physics.wen_yu_terminal_velocity(d, 0.0, MAT)
    v_st = physics.stokes_terminal_velocity(d, MAT.rho_p, MAT.rho_g, MAT.mu_g, MAT.gravity)
    re = MAT.rho_g * v * d / MAT.mu_g
    assert v == pytest.approx(v_st / (1 + 0.15 * re**0.687), rel=1e-6)
    assert v < v_st


def test_hertz_contact_time_scales_as_v_to_minus_one_fifth():
    t1 = physics.hertz_contact_time(75e-6, MAT, 0.1)
    t2 = physics.hertz_contact_time(75e-6, MAT, 3.2)
    assert t1 / t2 == pytest.approx(32**0.2, rel=1e-12)
    # order of magnitude check against a direct integration of the Hertz ODE
    from scipy.integrate import solve_ivp

    d = 75e-6
    m_star = physics.particle_mass(d, MAT.rho_p) / 2
    k = 4 / 3 * physics.effective_modulus(MAT.young, MAT.poisson) * math.sqrt(d / 4)

    def rhs(_t, y):
        return [y[1], -k * max(y[0], 0) ** 1.5 / m_star]

    def sep(_t, y):
        return y[0]

    sep.terminal, sep.direction = True, -1
    sol = solve_ivp(rhs, (0, 1e-3), [1e-15, 0.5], events=sep, rtol=1e-10, atol=1e-16, max_step=1e-7)
    assert sol.t_events[0][0] == pytest.approx(physics.hertz_contact_time(d, MAT, 0.5), rel=2e-3)


@pytest.mark.parametrize(("e", "alpha"), [(0.9, 0.0749), (0.8, 0.158), (0.97, 0.0217)])
def test_tsuji_alpha_gives_the_restitution(e, alpha):
    a = physics.tsuji_alpha(e)
    assert a == pytest.approx(alpha, abs=6e-4)
    assert physics.tsuji_restitution(a) == pytest.approx(e, abs=1e-6)


def test_restitution_is_one_without_damping_and_falls_with_alpha():
    assert physics.tsuji_restitution(0.0) == pytest.approx(1.0, abs=1e-6)
    es = [physics.tsuji_restitution(a) for a in (0.05, 0.1, 0.2, 0.4)]
    assert all(b < a for a, b in zip(es, es[1:], strict=False))


def test_buoyant_weight():
    n, d, phi = 1000, 1e-4, 0.1
    rho_bar = 0.1 * 1500 + 0.9 * 1.3
    assert physics.buoyant_weight(n, d, phi, MAT) == pytest.approx(
        n * math.pi / 6 * d**3 * (1500 - rho_bar) * 9.81, rel=1e-14
    )


def test_model_b_terminal_velocity_balances_openfoams_drag_and_is_slower():
    """OpenFOAM's WenYuDrag is beta_i / eps: more drag, so a lower settling speed, between
    eps (the Stokes limit, drag linear in the slip) and 1 times model A's; its own balance
    holds exactly."""
    d, phi = 150e-6, 0.1
    a = physics.wen_yu_terminal_velocity(d, phi, MAT)
    b = physics.wen_yu_terminal_velocity(d, phi, MAT, model="B")
    weight = physics.particle_volume(d) * (MAT.rho_p - MAT.rho_g) * MAT.gravity
    drag = physics.wen_yu_beta_openfoam(phi, b, d, MAT.rho_g, MAT.mu_g) * b
    assert drag == pytest.approx(weight, rel=1e-10)
    assert (1 - phi) * a < b < a
    with pytest.raises(ValueError, match="model 'C'"):
        physics.wen_yu_terminal_velocity(d, phi, MAT, model="C")
    n = 660
    assert physics.gas_buoyant_weight(n, d, MAT.rho_p, MAT.rho_g, MAT.gravity) == pytest.approx(
        n * weight, rel=1e-14
    )


def test_kinematic_wave_speed_has_the_stokes_limit_of_model_b():
    # Stokes drag with OpenFOAM's eps^-3.65 gives w = v_St (1 - phi)^3.65 against the gas
    # buoyancy: Richardson & Zaki with n = 4.65, U = (1 - phi) w = v_St (1 - phi)^4.65, so the
    # speed relative to the particles is phi |dU/dphi| = 4.65 v_St phi (1 - phi)^3.65; at 5 um
    # Re ~ 4e-4 and the Schiller-Naumann term is under 1e-3.
    d_p = 5e-6
    v_st = physics.stokes_terminal_velocity(d_p, MAT.rho_p, MAT.rho_g, MAT.mu_g, MAT.gravity)
    for phi in (0.02, 0.1, 0.3):
        expected = 4.65 * v_st * phi * (1 - phi) ** 3.65
        assert physics.kinematic_wave_speed(phi, d_p, MAT) == pytest.approx(expected, rel=2e-3)


def test_harris_crighton_slope_is_the_stress_derivative():
    args = (10.0, 2.0, 0.6, 1e-2)
    for phi in (0.05, 0.1, 0.3):
        h = 1e-6
        numeric = (
            physics.harris_crighton_stress(phi + h, *args)
            - physics.harris_crighton_stress(phi - h, *args)
        ) / (2 * h)
        assert physics.harris_crighton_slope(phi, *args) == pytest.approx(numeric, rel=1e-6)
    # the estimate: 4.4 Pa at phi = 0.1 with pSolid 10 Pa, a wave speed of 0.054 m/s
    slope = physics.harris_crighton_slope(0.1, *args)
    assert slope == pytest.approx(4.4, rel=1e-12)
    assert physics.dynamic_wave_speed(MAT, slope) == pytest.approx(0.0542, abs=1e-4)
    with pytest.raises(ValueError, match="packed"):
        physics.harris_crighton_slope(0.6, *args)


def test_wallis_ratio_is_dynamic_over_kinematic_and_scales_with_the_root_of_p_solid():
    kw = {"beta": 2.0, "alpha_packed": 0.6, "eps": 1e-2}
    d_p, phi = 50e-6, 0.1
    slope = physics.harris_crighton_slope(phi, 10.0, *kw.values())
    expected = physics.dynamic_wave_speed(MAT, slope) / physics.kinematic_wave_speed(phi, d_p, MAT)
    ratio = physics.wallis_ratio(phi, d_p, MAT, p_solid=10.0, **kw)
    assert ratio == pytest.approx(expected, rel=1e-12)
    # the stress is linear in pSolid, so the dynamic speed goes as its square root: the
    # issue's stable 10 Pa set-up (c_d 0.054 > c_k 0.033 m/s) and an unstable 0.1 Pa one
    assert ratio > 1.0
    low = physics.wallis_ratio(phi, d_p, MAT, p_solid=0.1, **kw)
    assert low == pytest.approx(ratio / 10.0, rel=1e-12) and low < 1.0


def test_stokes_terminal_velocity_overestimates_wen_yu_as_the_readme_says():
    """README: the plan's Courant limit uses Wen & Yu's v_t; Stokes' is 2.7x too fast at
    300 um (the paper scene's 300 um cases take 2.7x fewer fluid steps for it) and 4.4x at
    500 um."""
    for d_p, ratio in ((300e-6, 2.7), (500e-6, 4.4)):
        st = physics.stokes_terminal_velocity(d_p, MAT.rho_p, MAT.rho_g, MAT.mu_g, MAT.gravity)
        assert st / physics.wen_yu_terminal_velocity(d_p, 0.0, MAT) == pytest.approx(
            ratio, abs=0.05
        )
