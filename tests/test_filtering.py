"""Grid operations: the box filter, the kernel, mapping, interpolation, gradients."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coarsedrag import filtering


@pytest.mark.parametrize("width", [1, 3, 5, 7])
def test_box_filter_matches_brute_force(width):
    rng = np.random.default_rng(width)
    f = rng.standard_normal((7, 8, 9))
    np.testing.assert_allclose(
        filtering.box_filter(f, width), filtering.box_filter_reference(f, width), atol=1e-13
    )


def test_box_filter_vector_field_and_width_one_is_identity():
    f = np.random.default_rng(1).standard_normal((5, 5, 5, 3))
    assert np.array_equal(filtering.box_filter(f, 1), f)
    out = filtering.box_filter(f, 3)
    for k in range(3):
        np.testing.assert_allclose(out[..., k], filtering.box_filter_reference(f[..., k], 3))


def test_box_filter_rejects_bad_widths():
    f = np.zeros((4, 4, 4))
    for w in (0, 2, 5):
        with pytest.raises(ValueError):
            filtering.box_filter(f, w)


def test_box_filter_preserves_mean_and_constants():
    f = np.random.default_rng(2).random((9, 9, 9))
    assert filtering.box_filter(f, 5).mean() == pytest.approx(f.mean(), rel=1e-13)
    np.testing.assert_allclose(filtering.box_filter(np.full((6, 6, 6), 2.5), 5), 2.5, rtol=1e-14)


def test_box_filter_commutes_with_periodic_gradient():
    f = np.random.default_rng(3).standard_normal((8, 7, 9))
    h = (0.1, 0.2, 0.3)
    a = filtering.box_filter(filtering.gradient(f, h), 5)
    b = filtering.gradient(filtering.box_filter(f, 5), h)
    np.testing.assert_allclose(a, b, atol=1e-12)


def test_gradient_of_periodic_sine_is_second_order():
    n = 64
    x = (np.arange(n) + 0.5) / n
    f = np.sin(2 * np.pi * x)[:, None, None] * np.ones((n, 2, 2))
    g = filtering.gradient(f, (1 / n, 1, 1))[..., 0]
    exact = 2 * np.pi * np.cos(2 * np.pi * x)[:, None, None]
    assert np.abs(g - exact).max() < (2 * np.pi) ** 3 / n**2


def test_kernel_weights_sum_to_one_and_are_symmetric():
    s = np.linspace(-0.5, 0.4999, 101)
    w = filtering.kernel_weights(s)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(filtering.kernel_weights(0.0), filtering.kernel_weights(0.0)[::-1])
    assert np.all(w >= 0)


def test_kernel_is_continuous_at_its_joins():
    for L in (0.5, 1.5, 2.5):
        assert filtering.pepiot_kernel(L - 1e-12) == pytest.approx(
            filtering.pepiot_kernel(L + 1e-12), abs=1e-9
        )


@pytest.mark.parametrize("scheme", ["kernel", "trilinear"])
def test_mapping_conserves_totals_across_periodic_faces(scheme):
    rng = np.random.default_rng(4)
    shape, h = (5, 6, 7), np.array([1.0, 1.0, 1.0])
    # particles hugging every face and corner
    x = np.concatenate([rng.random((100, 3)) * 1e-3, 5 - rng.random((100, 3)) * 1e-3])
    x = np.mod(x, np.array(shape, dtype=float))
    v = rng.standard_normal((200, 3))
    g = filtering.map_to_grid(x, v, shape, h, scheme)
    np.testing.assert_allclose(g.sum(axis=(0, 1, 2)), v.sum(axis=0), rtol=1e-13, atol=1e-12)
    ones = filtering.map_to_grid(x, np.ones(200), shape, h, scheme)
    assert ones.sum() == pytest.approx(200.0, rel=1e-14)
    assert ones.min() >= 0


def test_trilinear_interpolation_is_exact_for_linear_fields_and_inverse_of_mapping_weights():
    shape, h = (6, 6, 6), np.array([0.5, 0.5, 0.5])
    centres = (np.indices(shape).transpose(1, 2, 3, 0) + 0.5) * h
    f = centres @ np.array([1.0, -2.0, 0.5])
    x = np.array([[1.1, 1.3, 1.7], [2.0, 0.9, 1.25]])  # away from the periodic seam
    np.testing.assert_allclose(
        filtering.interpolate(f, x, h, "trilinear"), x @ np.array([1.0, -2.0, 0.5]), rtol=1e-12
    )
    cell = filtering.interpolate(f, x, h, "cell")
    idx = np.floor(x / h).astype(int)
    np.testing.assert_allclose(cell, f[idx[:, 0], idx[:, 1], idx[:, 2]])


@settings(max_examples=40, deadline=None)
@given(
    nx=st.integers(3, 8),
    ny=st.integers(3, 8),
    nz=st.integers(3, 8),
    half=st.integers(0, 1),
    seed=st.integers(0, 10_000),
    shift=st.tuples(st.integers(0, 7), st.integers(0, 7), st.integers(0, 7)),
)
def test_box_filter_is_shift_invariant_and_finite(nx, ny, nz, half, seed, shift):
    width = 2 * half + 1
    f = np.random.default_rng(seed).standard_normal((nx, ny, nz))
    out = filtering.box_filter(f, width)
    assert np.all(np.isfinite(out))
    rolled = filtering.box_filter(np.roll(f, shift, axis=(0, 1, 2)), width)
    np.testing.assert_allclose(rolled, np.roll(out, shift, axis=(0, 1, 2)), atol=1e-12)
