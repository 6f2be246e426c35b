"""Identities of the filtered coefficients, and a brute-force Eulerian reference."""

import numpy as np
import pytest

from coarsedrag import binning, coarsening, filtering, physics

from .conftest import random_snapshot


def _uniform_snapshot():
    s = random_snapshot(seed=5, shape=(6, 6, 6), n=216)
    # one particle at every cell centre: kernel mapping gives a uniform phi
    centres = (np.indices(s.shape).reshape(3, -1).T + 0.5) * s.spacing
    s.x = centres
    s.v = np.tile([0.0, 0.0, -0.1], (len(centres), 1))
    s.ids = np.arange(len(centres))
    s.u_g = np.zeros((*s.shape, 3))
    s.u_g[..., 2] = 0.4
    s.p_g = np.zeros(s.shape)
    return s


@pytest.mark.parametrize("width", [1, 3, 5])
def test_uniform_suspension_gives_one_at_every_width(width):
    s = _uniform_snapshot()
    for method in (coarsening.eulerian, coarsening.lagrangian):
        sm = method(s, width)
        num = sm.force["z"] / sm.slip["z"]
        np.testing.assert_allclose(num / sm.beta_model, 1.0, rtol=1e-12)


def test_width_one_gives_exactly_one_for_both_methods(snap):
    for method in (coarsening.eulerian, coarsening.lagrangian):
        sm = method(snap, 1, ("x", "y", "z"))
        live = sm.phi_f > 0
        for d in "xyz":
            ratio = sm.force[d][live] / sm.slip[d][live] / sm.beta_model[live]
            np.testing.assert_allclose(ratio, 1.0, rtol=1e-12)


def test_lagrangian_with_cell_resolved_values_differs_at_width_one(snap):
    sm = coarsening.lagrangian(snap, 1, resolved="cell")
    ratio = sm.force["z"] / sm.slip["z"] / sm.beta_model
    assert np.abs(ratio - 1).max() > 1e-6  # documented: cell vs trilinear interpolation


def _eulerian_brute_force(s, width, a=2):
    """Direct sums over each filter box, written independently of the library's filters."""
    h = width // 2
    st = coarsening.grid_state(s)
    nx, ny, nz = s.shape
    out_force, out_phi, out_slip = [], [], []
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                box = [
                    (ii % nx, jj % ny, kk % nz)
                    for ii in range(i - h, i + h + 1)
                    for jj in range(j - h, j + h + 1)
                    for kk in range(k - h, k + h + 1)
                ]
                idx = tuple(np.array(box).T)
                phi = st.phi[idx]
                phi_f = phi.mean()
                eps_f = 1 - phi_f
                ug = (((1 - phi)[:, None]) * st.u_g[idx]).mean(0) / eps_f
                us = ((phi[:, None]) * st.u_s[idx]).mean(0) / phi_f

                # gradient of the filtered pressure by differencing box means of neighbours
                def pbox(ci, cj, ck):
                    return np.mean(
                        [
                            s.p_g[(ii % nx, jj % ny, kk % nz)]
                            for ii in range(ci - h, ci + h + 1)
                            for jj in range(cj - h, cj + h + 1)
                            for kk in range(ck - h, ck + h + 1)
                        ]
                    )

                plus, minus = [i, j, k], [i, j, k]
                plus[a] += 1
                minus[a] -= 1
                dpf = (pbox(*plus) - pbox(*minus)) / (2 * s.spacing[a])
                drag = (st.beta[idx] * (st.u_g[idx][:, a] - st.u_s[idx][:, a])).mean()
                f = drag - (phi * st.grad_p[idx][:, a]).mean() + phi_f * dpf
                out_force.append(f)
                out_phi.append(phi_f)
                out_slip.append(ug[a] - us[a])
    return np.array(out_force), np.array(out_phi), np.array(out_slip)


@pytest.mark.parametrize("width", [3, 5])
def test_eulerian_matches_brute_force(width):
    s = random_snapshot(seed=7, shape=(5, 6, 5), n=400)
    sm = coarsening.eulerian(s, width)
    f, phi, slip = _eulerian_brute_force(s, width)
    np.testing.assert_allclose(sm.phi_f, phi, rtol=1e-12)
    np.testing.assert_allclose(sm.slip["z"], slip, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(sm.force["z"], f, rtol=1e-10, atol=1e-10 * np.abs(f).max())


def test_binning_counts_add_up_and_tables_combine(snap):
    edges = binning.bin_edges(0.02, 0.64)
    t1 = binning.bin_samples(coarsening.eulerian(snap, 3), edges, 3.0)
    assert t1["count"].sum() + t1["n_empty"].sum() == np.prod(snap.shape)
    assert (t1["n_used"] + t1["n_small_slip"] == t1["count"]).all()
    both = binning.combine([t1, t1])
    np.testing.assert_allclose(
        both["sum_num"].to_numpy(), 2 * t1.sort_values(binning.KEYS)["sum_num"].to_numpy()
    )
    corr = binning.corrections(both)
    live = corr[corr["n_used"] > 0]
    assert np.all(np.isfinite(live["ratio"]))


def test_near_zero_slip_is_counted_not_dropped(snap):
    edges = binning.bin_edges(0.02, 0.64)
    sm = coarsening.eulerian(snap, 3)
    sm.slip["z"][:5] = 0.0
    t = binning.bin_samples(sm, edges, 3.0, min_slip=1e-6)
    assert t["n_small_slip"].sum() >= 5
    assert t["count"].sum() == np.prod(snap.shape) - t["n_empty"].sum()


def test_wen_yu_per_cell_matches_physics(snap):
    st = coarsening.grid_state(snap)
    slip = np.linalg.norm(snap.u_g - st.u_s, axis=-1)
    np.testing.assert_allclose(
        st.beta, physics.wen_yu_beta_volume(st.phi, slip, snap.d_p, 1.3, 1.8e-5), rtol=1e-14
    )
    vp = snap.particle_volume
    assert st.phi.sum() * np.prod(snap.spacing) == pytest.approx(snap.n_particles * vp, rel=1e-12)
    assert filtering.box_filter(st.phi, 3).mean() == pytest.approx(st.phi.mean(), rel=1e-12)
