"""The compiled paths against their straightforward references."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from coarsedrag import binning, coarsening, filtering, kernels

from .conftest import random_snapshot


@pytest.mark.parametrize("scheme", ["kernel", "trilinear"])
def test_scatter_matches_reference(scheme):
    rng = np.random.default_rng(0)
    shape, h = (5, 6, 7), np.array([0.2, 0.1, 0.3])
    x = rng.random((3000, 3)) * h * shape
    v = rng.standard_normal((3000, 2))
    np.testing.assert_allclose(
        kernels.scatter(x, v, shape, h, scheme),
        filtering.map_to_grid(x, v, shape, h, scheme),
        rtol=1e-12,
        atol=1e-12,
    )


@pytest.mark.parametrize("scheme", ["trilinear", "cell"])
def test_gather_matches_reference(scheme):
    rng = np.random.default_rng(1)
    shape, h = (4, 5, 6), np.array([1.0, 2.0, 0.5])
    f = rng.standard_normal((3, *shape))
    x = rng.random((500, 3)) * h * shape
    ref = np.stack([filtering.interpolate(f[i], x, h, scheme) for i in range(3)], axis=1)
    np.testing.assert_allclose(kernels.gather(f, x, h, scheme), ref, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize(("n", "k"), [(4000, 27), (300, 64), (40, 40)])
def test_knn_matches_ckdtree_including_tiny_boxes(n, k):
    rng = np.random.default_rng(n)
    L = np.array([1.0, 0.7, 1.3])
    x = rng.random((n, 3)) * L
    got = kernels.NeighbourIndex(x, L, k).query(x)
    _, ref = cKDTree(x, boxsize=L).query(x, k=k)
    assert np.array_equal(np.sort(got, axis=1), np.sort(ref.reshape(n, k), axis=1))
    assert np.array_equal(got[:, 0], np.arange(n))  # each particle is its own nearest
    d = np.linalg.norm((x[got] - x[:, None] + L / 2) % L - L / 2, axis=2)
    assert np.all(np.diff(d, axis=1) >= -1e-15)  # sorted by distance


def _reference_tables(s, widths, edges, resolved):
    return pd.concat(
        [
            binning.bin_samples(coarsening.lagrangian(s, w, resolved=resolved), edges, 3.0)
            for w in widths
        ],
        ignore_index=True,
    )


@pytest.mark.parametrize("resolved", ["trilinear", "cell"])
def test_fast_lagrangian_matches_reference_and_parcel_one_is_lagrangian(resolved):
    s = random_snapshot(seed=11, shape=(6, 5, 8), n=1500)
    edges = binning.bin_edges(0.02, 0.64)
    fast = coarsening.lagrangian_tables(s, [1, 3, 5], edges, parcel_sizes=(1, 8), resolved=resolved)
    lag = fast[fast["method"] == "lagrangian"].sort_values(binning.KEYS).reset_index(drop=True)
    ref = _reference_tables(s, [1, 3, 5], edges, resolved).sort_values(binning.KEYS)
    ref = ref.reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            lag[col], ref[col], rtol=1e-11, atol=1e-11 * ref[col].abs().max()
        )
    p1 = fast[(fast["method"] == "parcel") & (fast["n_p"] == 1)].sort_values(binning.KEYS)
    assert np.array_equal(p1[binning.SUMS].to_numpy(), lag[binning.SUMS].to_numpy())


@pytest.mark.parametrize(("n_p", "width"), [(8, 3), (27, 5), (8, 1)])
def test_parcels_match_a_brute_force_reference(n_p, width):
    """Eq. 16 written out with cKDTree neighbours and explicit unwrapping."""
    s = random_snapshot(seed=12, shape=(5, 5, 6), n=800)
    axis = 2
    edges = binning.bin_edges(0.02, 0.64)
    fast = coarsening.lagrangian_tables(
        s, [width], edges, parcel_sizes=(n_p,), resolved="trilinear"
    )
    fast = fast[fast["method"] == "parcel"].sort_values("phi_lo").reset_index(drop=True)
    L, vp = s.lengths, s.particle_volume
    st_ = coarsening.grid_state(s)
    a = coarsening.resolved_force(s, st_, axis, "trilinear")
    _, nbr = cKDTree(s.x, boxsize=L).query(s.x, k=n_p)
    rel = s.x[nbr] - s.x[:, None, :]
    rel -= L * np.round(rel / L)
    centre = np.mod(s.x + rel.mean(axis=1), L)
    vbar = s.v[nbr].mean(axis=1)
    _, ug_f = filtering.favre_filter(1 - st_.phi, st_.u_g, width)
    phi_f = filtering.box_filter(st_.phi, width)
    dpf = filtering.box_filter(st_.grad_p[..., axis], width)
    ug_c = filtering.interpolate(ug_f, centre, s.spacing)
    force = a[nbr].mean(axis=1) + vp * filtering.interpolate(dpf, centre, s.spacing)
    slip = ug_c - vbar
    from coarsedrag import physics

    phi_c = filtering.interpolate(phi_f, centre, s.spacing)
    beta = physics.wen_yu_beta_particle(phi_c, np.linalg.norm(slip, axis=1), s.d_p, 1.3, 1.8e-5)
    samples = coarsening.Samples("parcel", width, n_p, phi_c, {"z": force}, {"z": slip[:, 2]}, beta)
    ref = binning.bin_samples(samples, edges, 3.0).sort_values("phi_lo").reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            fast[col], ref[col], rtol=1e-10, atol=1e-10 * ref[col].abs().max()
        )


def test_seed_subset_is_an_unbiased_sample():
    s = random_snapshot(seed=13, shape=(6, 6, 6), n=3000)
    edges = binning.bin_edges(0.64, 0.64)  # one bin: the global ratio
    full = coarsening.lagrangian_tables(s, [3], edges, parcel_sizes=(8,))
    part = coarsening.lagrangian_tables(s, [3], edges, parcel_sizes=(8,), seed_fraction=0.3, seed=1)
    f = binning.corrections(full[full["method"] == "parcel"])
    p = binning.corrections(part[part["method"] == "parcel"])
    assert int(p["count"].sum() + p["n_empty"].sum()) == 900
    assert p["ratio"].iloc[0] == pytest.approx(f["ratio"].iloc[0], rel=0.05)


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 1000),
    shift=st.tuples(st.integers(0, 5), st.integers(0, 5), st.integers(0, 5)),
)
def test_tables_invariant_under_periodic_shift_of_the_snapshot(seed, shift):
    s = random_snapshot(seed=seed, shape=(6, 6, 6), n=400)
    edges = binning.bin_edges(0.02, 0.64)
    a = coarsening.lagrangian_tables(s, [3], edges, parcel_sizes=(8,))
    t = random_snapshot(seed=seed, shape=(6, 6, 6), n=400)
    t.phi = np.roll(s.phi, shift, axis=(0, 1, 2))
    t.u_g = np.roll(s.u_g, shift, axis=(0, 1, 2))
    t.p_g = np.roll(s.p_g, shift, axis=(0, 1, 2))
    t.x = np.mod(s.x + np.asarray(shift) * s.spacing, s.lengths)
    t.v = s.v
    b = coarsening.lagrangian_tables(t, [3], edges, parcel_sizes=(8,))
    ka, kb = a.sort_values(binning.KEYS), b.sort_values(binning.KEYS)
    assert np.array_equal(ka["count"].to_numpy(), kb["count"].to_numpy())
    np.testing.assert_allclose(ka["sum_num"], kb["sum_num"], rtol=1e-9, atol=1e-12)
    assert np.all(np.isfinite(ka[binning.SUMS].to_numpy()))


def _lagrangian_brute_force(s, width, a=2):
    """Eq. 15 with every filtered value summed directly over its box and interpolated by an
    explicit trilinear loop: no library filter or interpolation involved."""
    nx, ny, nz = s.shape
    h = width // 2
    st_ = coarsening.grid_state(s)  # mapped phi (its own tests check it) and the resolved state
    phi, ug, p = st_.phi, st_.u_g, s.p_g

    def box_mean(f, i, j, k):
        acc = 0.0
        for di in range(-h, h + 1):
            for dj in range(-h, h + 1):
                for dk in range(-h, h + 1):
                    acc = acc + f[(i + di) % nx, (j + dj) % ny, (k + dk) % nz]
        return acc / width**3

    phi_f = np.zeros(s.shape)
    ug_f = np.zeros((*s.shape, 3))
    p_f = np.zeros(s.shape)
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                phi_f[i, j, k] = box_mean(phi, i, j, k)
                ug_f[i, j, k] = box_mean((1 - phi)[..., None] * ug, i, j, k) / (1 - phi_f[i, j, k])
                p_f[i, j, k] = box_mean(p, i, j, k)
    dpf = (np.roll(p_f, -1, axis=a) - np.roll(p_f, 1, axis=a)) / (2 * s.spacing[a])
    dp = (np.roll(p, -1, axis=a) - np.roll(p, 1, axis=a)) / (2 * s.spacing[a])

    def trilinear(f, x):
        u = x / s.spacing - 0.5
        base = np.floor(u).astype(int)
        t = u - base
        out = 0.0
        for c in np.ndindex(2, 2, 2):
            w = np.prod([t[m] if c[m] else 1 - t[m] for m in range(3)])
            out = out + w * f[(base[0] + c[0]) % nx, (base[1] + c[1]) % ny, (base[2] + c[2]) % nz]
        return out

    from coarsedrag import physics

    vp = s.particle_volume
    force, slip, phis, beta_model = [], [], [], []
    for xi, vi in zip(s.x, s.v, strict=True):
        ug_i, phi_i, dp_i = trilinear(ug, xi), trilinear(phi, xi), trilinear(dp, xi)
        rel = ug_i - vi
        beta_i = physics.wen_yu_beta_particle(phi_i, np.linalg.norm(rel), s.d_p, 1.3, 1.8e-5)
        ugf_i, phif_i, dpf_i = trilinear(ug_f, xi), trilinear(phi_f, xi), trilinear(dpf, xi)
        force.append(beta_i * rel[a] - vp * dp_i + vp * dpf_i)
        slip.append(ugf_i[a] - vi[a])
        phis.append(phif_i)
        beta_model.append(
            physics.wen_yu_beta_particle(phif_i, np.linalg.norm(ugf_i - vi), s.d_p, 1.3, 1.8e-5)
        )
    return np.array(phis), np.array(force), np.array(slip), np.array(beta_model)


@pytest.mark.parametrize("width", [1, 3, 5])
def test_lagrangian_matches_an_independent_brute_force(width):
    s = random_snapshot(seed=21, shape=(5, 6, 5), n=150)
    edges = binning.bin_edges(0.02, 0.64)
    phi, force, slip, beta = _lagrangian_brute_force(s, width)
    samples = coarsening.Samples("lagrangian", width, 1, phi, {"z": force}, {"z": slip}, beta)
    ref = binning.bin_samples(samples, edges, 3.0).sort_values("phi_lo").reset_index(drop=True)
    fast = coarsening.lagrangian_tables(s, [width], edges, resolved="trilinear")
    fast = fast[fast["method"] == "lagrangian"].sort_values("phi_lo").reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            fast[col], ref[col], rtol=1e-10, atol=1e-10 * ref[col].abs().max()
        )
