"""Identities of the filtered coefficients, and a brute-force Eulerian reference."""

import numpy as np
import pytest

from coarsedrag import binning, coarsening, filtering, physics

from .conftest import random_snapshot


def consistent(s):
    """The snapshot made self-consistent as a model-B solver's: phi the cell count, f_drag
    Wen & Yu model B at the particle's cell."""
    from coarsedrag import checks

    ijk = np.floor(s.x / s.spacing).astype(int)
    counts = np.zeros(s.shape)
    np.add.at(counts, tuple(ijk.T), 1.0)
    s.phi = counts * s.particle_volume / np.prod(s.spacing)
    s.f_drag = checks.solver_drag(s, "cell", "B")
    return s


def _uniform_snapshot():
    s = random_snapshot(seed=5, shape=(6, 6, 6), n=216)
    # one particle at every cell centre: every mapping gives a uniform phi
    centres = (np.indices(s.shape).reshape(3, -1).T + 0.5) * s.spacing
    s.x = centres
    s.v = np.tile([0.0, 0.0, -0.1], (len(centres), 1))
    s.ids = np.arange(len(centres))
    s.u_g = np.zeros((*s.shape, 3))
    s.u_g[..., 2] = 0.4
    s.p_g = np.zeros(s.shape)
    return consistent(s)


SOLVER = coarsening.Convention()
RECOMPUTED = coarsening.Convention(resolved_force="recomputed")


@pytest.mark.parametrize("width", [1, 3, 5])
@pytest.mark.parametrize(("conv", "form"), [(SOLVER, "B"), (RECOMPUTED, "A")])
def test_uniform_suspension_gives_one_at_every_width(width, conv, form):
    s = _uniform_snapshot()
    st = coarsening.grid_state(s, conv)
    for method in (coarsening.eulerian, coarsening.lagrangian):
        sm = method(s, width, state=st)
        num = sm.force["z"] / sm.slip["z"]
        np.testing.assert_allclose(num / sm.beta_model[form], 1.0, rtol=1e-12)
        # the other form differs by the filtered voidage exactly
        other = "A" if form == "B" else "B"
        eps = 1 - sm.phi_f
        np.testing.assert_allclose(
            sm.beta_model[other] / sm.beta_model[form], eps if other == "A" else 1 / eps
        )


@pytest.mark.parametrize(("conv", "form"), [(SOLVER, "B"), (RECOMPUTED, "A")])
def test_lagrangian_width_one_gives_exactly_one(snap, conv, form):
    sm = coarsening.lagrangian(snap, 1, ("x", "y", "z"), state=coarsening.grid_state(snap, conv))
    for d in "xyz":
        ratio = sm.force[d] / sm.slip[d] / sm.beta_model[form]
        np.testing.assert_allclose(ratio, 1.0, rtol=1e-12)


def test_trilinear_filtered_values_break_the_one_cell_identity(snap):
    conv = coarsening.Convention(filtered_interpolation="trilinear")
    sm = coarsening.lagrangian(snap, 1, state=coarsening.grid_state(snap, conv))
    ratio = sm.force["z"] / sm.slip["z"] / sm.beta_model["B"]
    assert np.abs(ratio - 1).max() > 1e-3  # cell-resolved drag, trilinear filtered gas


def test_eulerian_width_one_differs_from_one_by_the_sub_cell_spread_only():
    """Per cell: sum_i beta_B(phi_c, |u_c - v_i|) (u_c - v_i) against N beta_B(phi_c, |u_c -
    <v>|) (u_c - <v>), computed here cell by cell without the library's filters."""
    s = consistent(random_snapshot(seed=3, shape=(4, 5, 6), n=600))
    sm = coarsening.eulerian(s, 1, ("z",))
    ijk = np.floor(s.x / s.spacing).astype(int)
    flat = np.ravel_multi_index(tuple(ijk.T), s.shape)
    expected = np.full(np.prod(s.shape), np.nan)
    for c in np.unique(flat):
        i, j, k = np.unravel_index(c, s.shape)
        members = flat == c
        ug = s.u_g[i, j, k]
        phi = s.phi[i, j, k]
        rel = ug - s.v[members]
        each = physics.wen_yu_beta_openfoam(phi, np.linalg.norm(rel, axis=1), s.d_p, 1.3, 1.8e-5)
        mean_rel = ug - s.v[members].mean(axis=0)
        whole = members.sum() * physics.wen_yu_beta_openfoam(
            phi, np.linalg.norm(mean_rel), s.d_p, 1.3, 1.8e-5
        )
        expected[c] = (each * rel[:, 2]).sum() / (whole * mean_rel[2])
    live = np.isfinite(expected)
    got = sm.force["z"] / (sm.beta_model["B"] * sm.slip["z"])
    np.testing.assert_allclose(got[live], expected[live], rtol=1e-10)
    assert np.all(sm.phi_f[~live] == 0)  # empty cells: no solids, no sample
    assert np.abs(got[live] - 1).max() > 1e-4  # the spread is there, and it is all there is


def test_box_wide_filter_sums_to_the_total_drag():
    s = consistent(random_snapshot(seed=8, shape=(5, 5, 5), n=500))
    total = s.f_drag.sum(axis=0)
    cell = np.prod(s.spacing)
    for conv in (SOLVER, RECOMPUTED):
        st = coarsening.grid_state(s, conv)
        eul = coarsening.eulerian(s, 5, ("x", "y", "z"), state=st)
        lag = coarsening.lagrangian(s, 5, ("x", "y", "z"), state=st)
        for a, d in enumerate("xyz"):
            if conv is SOLVER:
                # every cell holds the domain mean: sum over cells x V_cell / cells = total
                assert eul.force[d].mean() * cell * s.phi.size == pytest.approx(total[a], rel=1e-12)
                assert lag.force[d].sum() == pytest.approx(total[a], rel=1e-12)
            assert np.ptp(eul.force[d]) <= 1e-12 * np.abs(eul.force[d]).max()


def test_solver_convention_needs_the_solver_drag(snap):
    snap.f_drag = None
    with pytest.raises(coarsening.MissingDragError, match="f_drag"):
        coarsening.grid_state(snap)
    coarsening.grid_state(snap, RECOMPUTED)  # the authors' convention does not


def _eulerian_brute_force(s, width, a=2, pressure=False):
    """Direct sums over each filter box, written independently of the library's filters:
    the resolved force density is sum f_drag / V_cell per cell, u_s the cell's particle mean,
    phi the solver's; model A (``pressure``) adds -<phi dp> + phi_f d<p>."""
    h = width // 2
    nx, ny, nz = s.shape
    cell = np.prod(s.spacing)
    ijk = np.floor(s.x / s.spacing).astype(int)
    fcell = np.zeros((*s.shape, 3))
    vsum = np.zeros((*s.shape, 3))
    count = np.zeros(s.shape)
    for p in range(s.n_particles):
        fcell[tuple(ijk[p])] += s.f_drag[p] / cell
        vsum[tuple(ijk[p])] += s.v[p]
        count[tuple(ijk[p])] += 1
    us = np.where(count[..., None] > 0, vsum / np.maximum(count, 1)[..., None], 0.0)
    grad = np.zeros(s.shape)
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                up, dn = [i, j, k], [i, j, k]
                up[a] = (up[a] + 1) % s.shape[a]
                dn[a] = (dn[a] - 1) % s.shape[a]
                grad[i, j, k] = (s.p_g[tuple(up)] - s.p_g[tuple(dn)]) / (2 * s.spacing[a])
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
                phi = s.phi[idx]
                phi_f = phi.mean()
                ug = ((1 - phi)[:, None] * s.u_g[idx]).mean(0) / (1 - phi_f)
                usf = (phi[:, None] * us[idx]).mean(0) / phi_f
                f = fcell[idx][:, a].mean()
                if pressure:
                    f += -(phi * grad[idx]).mean() + phi_f * grad[idx].mean()
                out_force.append(f)
                out_phi.append(phi_f)
                out_slip.append(ug[a] - usf[a])
    return np.array(out_force), np.array(out_phi), np.array(out_slip)


@pytest.mark.parametrize("width", [3, 5])
@pytest.mark.parametrize("backend", ["DPMFoam", "cfdemSolverPimple"])
def test_eulerian_matches_brute_force(width, backend):
    s = random_snapshot(seed=7, shape=(5, 6, 5), n=400)
    s.backend = backend
    sm = coarsening.eulerian(s, width)
    f, phi, slip = _eulerian_brute_force(s, width, pressure=backend.startswith("cfdem"))
    np.testing.assert_allclose(sm.phi_f, phi, rtol=1e-12)
    np.testing.assert_allclose(sm.slip["z"], slip, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(sm.force["z"], f, rtol=1e-10, atol=1e-10 * np.abs(f).max())


def test_binning_counts_add_up_and_tables_combine(snap):
    edges = binning.bin_edges(0.02, 0.64)
    t1 = binning.bin_samples(coarsening.eulerian(snap, 3), edges, 3.0)
    assert set(t1["form"]) == {"A", "B"}
    for _, one in t1.groupby("form"):
        assert one["count"].sum() + one["n_empty"].sum() == np.prod(snap.shape)
    a, b = (t1[t1["form"] == f].reset_index(drop=True) for f in "AB")
    np.testing.assert_array_equal(a["sum_force"], b["sum_force"])  # one numerator, two forms
    assert np.all(a["sum_model_force"].abs() <= b["sum_model_force"].abs())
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
    t = t[t["form"] == "B"]
    assert t["n_small_slip"].sum() >= 5
    assert t["count"].sum() == np.prod(snap.shape) - t["n_empty"].sum()


def test_recomputed_convention_maps_with_the_kernel_and_conserves_volume(snap):
    st = coarsening.grid_state(snap, RECOMPUTED)
    rel = snap.u_g - st.u_s
    beta = physics.wen_yu_beta_volume(st.phi, np.linalg.norm(rel, axis=-1), snap.d_p, 1.3, 1.8e-5)
    np.testing.assert_allclose(st.force, beta[..., None] * rel, rtol=1e-13, atol=1e-300)
    vp = snap.particle_volume
    assert st.phi.sum() * np.prod(snap.spacing) == pytest.approx(snap.n_particles * vp, rel=1e-12)
    assert filtering.box_filter(st.phi, 3).mean() == pytest.approx(st.phi.mean(), rel=1e-12)
    assert not np.allclose(st.phi, coarsening.grid_state(snap, SOLVER).phi)
