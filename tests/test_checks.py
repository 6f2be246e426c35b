"""Steady-state detection and the solver-drag recomputation."""

import numpy as np

from coarsedrag import checks, physics

from .conftest import random_snapshot


def test_flat_noisy_series_is_steady_and_a_trend_is_not():
    rng = np.random.default_rng(0)
    flat = 0.2 + 0.002 * rng.standard_normal(20)
    assert checks.steady_state(flat)[0]
    rising = np.linspace(0.1, 0.2, 20)
    ok, drift = checks.steady_state(rising)
    assert not ok and drift > 0.5
    assert not checks.steady_state([0.2, 0.2])[0]  # too few snapshots to say


def test_solver_drag_is_model_b_wen_yu_with_cell_values():
    s = random_snapshot(seed=4)
    f = checks.solver_drag(s, "cell")
    ijk = np.floor(s.x / s.spacing).astype(int)
    ug = s.u_g[ijk[:, 0], ijk[:, 1], ijk[:, 2]]
    phi = s.phi[ijk[:, 0], ijk[:, 1], ijk[:, 2]]
    rel = ug - s.v
    beta = physics.wen_yu_beta_openfoam(phi, np.linalg.norm(rel, axis=1), s.d_p, 1.3, 1.8e-5)
    np.testing.assert_allclose(f, beta[:, None] * rel, rtol=1e-12)


def test_case_checks_warn_when_not_steady():
    snaps = [random_snapshot(seed=1) for _ in range(4)]
    for k, s in enumerate(snaps):
        s.v[:, 2] -= 0.1 * k  # particles still accelerating
    result = checks.case_checks(snaps)
    assert not result.steady and result.message.startswith("WARNING")
    assert len(result.drag_over_weight) == 4 and np.all(np.isfinite(result.drag_over_weight))
    assert result.to_dict()["times"] == [0.1] * 4


def test_the_mixture_momentum_sentence_balanced_drifting_and_unmeasured(tmp_path):
    window = {"t0": 0.01, "t1": 0.02, "rate": 0.003, "steps": 40, "steady": True,
              "first_half": 0.003, "second_half": 0.003}  # fmt: skip
    balanced = {"measured": True, "window": window, "corrections": [{"time": 0.01}],
                "t": [0.01, 0.015, 0.02], "p_over_weight": [0.0, 1.5e-5, 3e-5],
                "slip_z": [0.2, 0.21, 0.2]}  # fmt: skip
    rate, n, text = checks.mixture_message(balanced)
    assert rate == 0.003 and n == 1 and "balanced" in text
    assert "1 drive correction(s) at restarts" in text
    drifting = {**balanced, "window": {**window, "rate": -0.04}, "corrections": []}
    rate, n, text = checks.mixture_message(drifting)
    assert n == 0 and "WARNING" in text and "-4.00 %" in text
    short = {**balanced, "window": {**window, "rate": -0.19, "steps": 3}}
    assert "too few to judge" in checks.mixture_message(short)[2]
    bending = {**balanced, "window": {**window, "rate": 0.02, "first_half": 0.04, "steady": False}}
    assert "rate changes within" in checks.mixture_message(bending)[2]
    assert checks.mixture_message(None)[0] is None
    assert "cfdem" in checks.mixture_message({"measured": False, "why": "cfdem: none"})[2]
    s = random_snapshot(seed=4)
    result = checks.case_checks([s, s, s], momentum=drifting)
    assert result.mixture_rate == -0.04 and "WARNING: the mixture momentum" in result.message
    from coarsedrag import plotting

    png = plotting.checks_figure(result.times, result.slip_z, result.drag_over_weight, 0.02,
                                 tmp_path / "c.png", momentum=balanced)  # fmt: skip
    table = png.with_suffix(".csv").read_text()
    assert png.exists() and "mixture_momentum_over_W_tau" in table
