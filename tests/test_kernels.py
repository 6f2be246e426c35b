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


CONVENTIONS = {
    "solver": coarsening.Convention(),
    "solver-trilinear-gas": coarsening.Convention(interpolation="trilinear"),
    "solver-trilinear-filtered": coarsening.Convention(filtered_interpolation="trilinear"),
    "recomputed": coarsening.Convention(resolved_force="recomputed"),
    "recomputed-trilinear": coarsening.Convention(resolved_force="recomputed", mapping="trilinear"),
    "model-A": coarsening.Convention(solver_form="A", interpolation="trilinear"),
}


def _reference_tables(s, widths, edges, conv):
    st_ = coarsening.grid_state(s, conv)
    return pd.concat(
        [binning.bin_samples(coarsening.lagrangian(s, w, state=st_), edges, 3.0) for w in widths],
        ignore_index=True,
    )


@pytest.mark.parametrize("name", sorted(CONVENTIONS))
def test_fast_lagrangian_matches_reference_and_parcel_one_is_lagrangian(name):
    conv = CONVENTIONS[name]
    s = random_snapshot(seed=11, shape=(6, 5, 8), n=1500)
    edges = binning.bin_edges(0.02, 0.64)
    st_ = coarsening.grid_state(s, conv)
    fast = coarsening.lagrangian_tables(s, [1, 3, 5], edges, parcel_sizes=(1, 8), state=st_)
    lag = fast[fast["method"] == "lagrangian"].sort_values(binning.KEYS).reset_index(drop=True)
    ref = _reference_tables(s, [1, 3, 5], edges, conv).sort_values(binning.KEYS)
    ref = ref.reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            lag[col], ref[col], rtol=1e-11, atol=1e-11 * ref[col].abs().max(), err_msg=col
        )
    p1 = fast[(fast["method"] == "parcel") & (fast["n_p"] == 1)].sort_values(binning.KEYS)
    assert np.array_equal(p1[binning.SUMS].to_numpy(), lag[binning.SUMS].to_numpy())


def _gather(f, x, spacing, scheme):
    """One point, written out: the containing cell, or the 8 trilinear neighbours."""
    shape = f.shape[:3]
    if scheme == "cell":
        i = np.floor(x / spacing).astype(int) % shape
        return f[i[0], i[1], i[2]]
    u = x / spacing - 0.5
    base = np.floor(u).astype(int)
    t = u - base
    out = 0.0
    for c in np.ndindex(2, 2, 2):
        w = np.prod([t[m] if c[m] else 1 - t[m] for m in range(3)])
        out = out + w * f[tuple((base[m] + c[m]) % shape[m] for m in range(3))]
    return out


@pytest.mark.parametrize(
    ("n_p", "width", "name"), [(8, 3, "solver"), (27, 5, "model-A"), (8, 1, "solver")]
)
def test_parcels_match_a_brute_force_reference(n_p, width, name):
    """Eq. 16 written out with cKDTree neighbours and explicit unwrapping."""
    conv = CONVENTIONS[name]
    s = random_snapshot(seed=12, shape=(5, 5, 6), n=800)
    axis = 2
    edges = binning.bin_edges(0.02, 0.64)
    st_ = coarsening.grid_state(s, conv)
    fast = coarsening.lagrangian_tables(s, [width], edges, parcel_sizes=(n_p,), state=st_)
    fast = fast[fast["method"] == "parcel"].sort_values(["form", "phi_lo"]).reset_index(drop=True)
    L, vp = s.lengths, s.particle_volume
    a = coarsening.resolved_particle_force(s, st_, axis)
    _, nbr = cKDTree(s.x, boxsize=L).query(s.x, k=n_p)
    rel = s.x[nbr] - s.x[:, None, :]
    rel -= L * np.round(rel / L)
    centre = np.mod(s.x + rel.mean(axis=1), L)
    vbar = s.v[nbr].mean(axis=1)
    _, ug_f = filtering.favre_filter(1 - st_.phi, st_.u_g, width)
    phi_f = filtering.box_filter(st_.phi, width)
    dpf = filtering.box_filter(st_.grad_p[..., axis], width)
    ug_c = np.array([_gather(ug_f, c, s.spacing, conv.gather_u) for c in centre])
    phi_c = np.array([_gather(phi_f, c, s.spacing, conv.gather_phi) for c in centre])
    force = a[nbr].mean(axis=1)
    if conv.pressure_terms:
        force = force + vp * np.array([_gather(dpf, c, s.spacing, conv.gather_u) for c in centre])
    slip = ug_c - vbar
    from coarsedrag import physics

    beta = physics.wen_yu_beta_particle(phi_c, np.linalg.norm(slip, axis=1), s.d_p, 1.3, 1.8e-5)
    betas = {"A": beta, "B": beta / (1 - phi_c)}
    samples = coarsening.Samples(
        "parcel", width, n_p, phi_c, {"z": force}, {"z": slip[:, 2]}, betas
    )
    ref = binning.bin_samples(samples, edges, 3.0)
    ref = ref.sort_values(["form", "phi_lo"]).reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            fast[col], ref[col], rtol=1e-10, atol=1e-10 * ref[col].abs().max(), err_msg=col
        )


def test_seed_subset_is_an_unbiased_sample():
    s = random_snapshot(seed=13, shape=(6, 6, 6), n=3000)
    edges = binning.bin_edges(0.64, 0.64)  # one bin: the global ratio
    full = coarsening.lagrangian_tables(s, [3], edges, parcel_sizes=(8,))
    part = coarsening.lagrangian_tables(s, [3], edges, parcel_sizes=(8,), seed_fraction=0.3, seed=1)
    f = binning.corrections(full[(full["method"] == "parcel") & (full["form"] == "B")])
    p = binning.corrections(part[(part["method"] == "parcel") & (part["form"] == "B")])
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
    t.f_drag = s.f_drag  # the same particles felt the same drag
    b = coarsening.lagrangian_tables(t, [3], edges, parcel_sizes=(8,))
    ka, kb = a.sort_values(binning.KEYS), b.sort_values(binning.KEYS)
    assert np.array_equal(ka["count"].to_numpy(), kb["count"].to_numpy())
    np.testing.assert_allclose(ka["sum_num"], kb["sum_num"], rtol=1e-9, atol=1e-12)
    assert np.all(np.isfinite(ka[binning.SUMS].to_numpy()))


def _lagrangian_brute_force(s, width, model_a, a=2):
    """Eq. 15 with every filtered value summed directly over its box and gathered by explicit
    loops: the solver's f_drag as the resolved force; model B (DPMFoam): the filtered values
    of the particle's cell, no pressure term; model A (CFDEM, trilinear gas): trilinear gas
    values, phi of the cell, -V_p dp|i + V_p d<p>|i. No library filter or gather involved."""
    nx, ny, nz = s.shape
    h = width // 2
    phi, ug, p = s.phi, s.u_g, s.p_g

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
    from coarsedrag import physics

    scheme = "trilinear" if model_a else "cell"
    vp = s.particle_volume
    force, slip, phis, beta_model = [], [], [], []
    for xi, vi, fi in zip(s.x, s.v, s.f_drag, strict=True):
        ugf_i, phif_i = _gather(ug_f, xi, s.spacing, scheme), _gather(phi_f, xi, s.spacing, "cell")
        f = fi[a]
        if model_a:
            f += -vp * _gather(dp, xi, s.spacing, scheme) + vp * _gather(dpf, xi, s.spacing, scheme)
        force.append(f)
        slip.append(ugf_i[a] - vi[a])
        phis.append(phif_i)
        beta_model.append(
            physics.wen_yu_beta_particle(phif_i, np.linalg.norm(ugf_i - vi), s.d_p, 1.3, 1.8e-5)
        )
    phis, beta_model = np.array(phis), np.array(beta_model)
    return phis, np.array(force), np.array(slip), {"A": beta_model, "B": beta_model / (1 - phis)}


@pytest.mark.parametrize("width", [1, 3, 5])
@pytest.mark.parametrize("model_a", [False, True])
def test_lagrangian_matches_an_independent_brute_force(width, model_a):
    s = random_snapshot(seed=21, shape=(5, 6, 5), n=150)
    edges = binning.bin_edges(0.02, 0.64)
    phi, force, slip, beta = _lagrangian_brute_force(s, width, model_a)
    samples = coarsening.Samples("lagrangian", width, 1, phi, {"z": force}, {"z": slip}, beta)
    keys = ["form", "phi_lo"]
    ref = binning.bin_samples(samples, edges, 3.0).sort_values(keys).reset_index(drop=True)
    conv = CONVENTIONS["model-A" if model_a else "solver"]
    st_ = coarsening.grid_state(s, conv)
    fast = coarsening.lagrangian_tables(s, [width], edges, state=st_)
    fast = fast[fast["method"] == "lagrangian"].sort_values(keys).reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            fast[col], ref[col], rtol=1e-10, atol=1e-10 * ref[col].abs().max(), err_msg=col
        )


@pytest.mark.parametrize(("n_p", "width", "name"), [(8, 3, "solver"), (27, 3, "model-A")])
def test_parcel_samples_repeat_the_compiled_parcel_tables(n_p, width, name):
    """coarsening.parcels (the samples the two-marker tables bin) gives the compiled path's
    binned parcel rows, and its centres are inside the box."""
    conv = CONVENTIONS[name]
    s = random_snapshot(seed=14, shape=(5, 5, 6), n=700)
    edges = binning.bin_edges(0.02, 0.64)
    st_ = coarsening.grid_state(s, conv)
    fast = coarsening.lagrangian_tables(s, [width], edges, parcel_sizes=(n_p,), state=st_)
    fast = fast[fast["method"] == "parcel"].sort_values(["form", "phi_lo"]).reset_index(drop=True)
    samples, centres, nbr = coarsening.parcels(s, width, n_p, state=st_)
    again, _, _ = coarsening.parcels(s, width, n_p, state=st_, neighbours=nbr)
    np.testing.assert_array_equal(again.force["z"], samples.force["z"])
    # over a neighbour budget (here 64 parcels at a time, 11 chunks) the seeds go in chunks
    # and the indices are not kept: the same samples, in the same order
    budget = 64 * 8 * n_p
    chunked, where, none = coarsening.parcels(
        s, width, n_p, ("x", "z"), state=st_, max_neighbour_bytes=budget
    )
    assert none is None and nbr is not None and nbr.shape == (s.n_particles, n_p)
    np.testing.assert_array_equal(where, centres)
    np.testing.assert_array_equal(chunked.force["z"], samples.force["z"])
    np.testing.assert_array_equal(chunked.phi_f, samples.phi_f)
    np.testing.assert_array_equal(chunked.slip["z"], samples.slip["z"])
    whole, _, _ = coarsening.parcels(s, width, n_p, ("x", "z"), state=st_)
    np.testing.assert_array_equal(chunked.force["x"], whole.force["x"])
    assert samples.n_p == n_p and len(centres) == s.n_particles
    assert ((centres >= 0) & (centres < s.lengths)).all()
    ref = binning.bin_samples(samples, edges, 3.0)
    ref = ref.sort_values(["form", "phi_lo"]).reset_index(drop=True)
    for col in binning.SUMS:
        np.testing.assert_allclose(
            fast[col], ref[col], rtol=1e-10, atol=1e-10 * ref[col].abs().max(), err_msg=col
        )
