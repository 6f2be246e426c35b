"""The filtered coefficients measure the force the solver applied (issue: definitions), on
real DPMFoam and MPPICFoam output: a homogeneous suspension at <phi> = 0.1 in a 21^3 d_p box
on 3 d_p cells (7^3 cells, 1769 particles), six snapshots in its first 0.3 tau_p.

DPMFoam runs with its collisions switched off, as in tests/test_validation.py (a random
suspension barely collides this early; with them the neighbour search on 3 d_p cells makes
the run minutes instead of seconds); the drag, the coupling and the drive are the solver's.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from coarsedrag import binning, coarsening, fitting, physics, runner, snapshot, stages
from coarsedrag.cases import dpmfoam

from .conftest import needs_openfoam, smoke_template

pytestmark = [needs_openfoam, pytest.mark.solver]

SCHEDULE = {"warmup_tau": 0.0, "snapshot_every_tau": 0.05, "snapshots": 6}
DOMAIN = {"size_dp": [21, 21, 21], "cell_dp": 3}
ONE_BIN = np.array([0.0, 0.64])


def _run(tmp_path, backend: str) -> list[snapshot.Snapshot]:
    cfg, case, p, tmpl = smoke_template(
        tmp_path / "tmpl", tasks=1, schedule=SCHEDULE, domain=DOMAIN
    )
    if backend == "mppic":
        import shutil

        from coarsedrag import packing

        shutil.rmtree(tmpl)
        cfg = {**cfg, "backend": "mppic"}
        x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
        tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", x, collisions=False)
    else:
        props = tmpl / "constant" / "kinematicCloudProperties"
        text, n = re.subn(
            r"collisionModel\s+pairCollision;", "collisionModel none;", props.read_text()
        )
        assert n == 1
        props.write_text(text)
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    return [
        snapshot.read(stages.convert(tmp_path / "run", k, tmp_path / f"{k:03d}.h5", scene="t"))
        for k in range(1, SCHEDULE["snapshots"] + 1)
    ]


@pytest.fixture(scope="module", params=["dpmfoam", "mppic"])
def run(request, tmp_path_factory):
    return request.param, _run(tmp_path_factory.mktemp(request.param), request.param)


SOLVER = coarsening.Convention()
RECOMPUTED = coarsening.Convention(resolved_force="recomputed")


def _cell_counts(s):
    ijk = np.floor(s.x / s.spacing).astype(int)
    counts = np.zeros(s.shape)
    np.add.at(counts, tuple(ijk.T), 1.0)
    return ijk, counts


def test_the_snapshot_carries_what_the_solver_used(run):
    backend, snaps = run
    s = snaps[-1]
    assert coarsening.solver_form(s) == "B" and s.extra_attrs["interpolation"] == "cell"
    _, counts = _cell_counts(s)
    # the solver's phi is its cell count (DPMFoam and MPPICFoam alike)
    np.testing.assert_allclose(s.phi, counts * s.particle_volume / np.prod(s.spacing), atol=1e-9)


@pytest.mark.parametrize(("conv", "form"), [(SOLVER, "B"), (RECOMPUTED, "A")])
def test_one_cell_lagrangian_correction_is_exactly_one(run, conv, form):
    _, snaps = run
    s = snaps[-1]
    st = coarsening.grid_state(s, conv)
    sm = coarsening.lagrangian(s, 1, ("x", "y", "z"), state=st)
    for d in "xyz":  # per particle, to round-off of the largest force
        model = sm.slip[d] * sm.beta_model[form]
        scale = np.abs(sm.force[d]).max()
        np.testing.assert_allclose(sm.force[d], model, rtol=1e-12, atol=1e-12 * scale)
    table = coarsening.lagrangian_tables(s, [1], ONE_BIN, parcel_sizes=(1,), state=st)
    t = table[table["form"] == form]
    np.testing.assert_allclose(t["sum_force"] / t["sum_model_force"], 1.0, rtol=1e-12)
    np.testing.assert_allclose(t["sum_ratio"] / t["n_used"], 1.0, rtol=1e-12)


def test_one_cell_eulerian_correction_is_the_sub_cell_velocity_spread(run):
    """Cell by cell, independently of the library: sum_i beta_B(phi_c, |u_c - v_i|)(u_c - v_i)
    over N beta_B(phi_c, |u_c - <v>_c|)(u_c - <v>_c): Wen & Yu's Re-dependence acting on the
    spread of the particle velocities in the cell."""
    _, snaps = run
    s = snaps[-1]
    ijk, counts = _cell_counts(s)
    flat = np.ravel_multi_index(tuple(ijk.T), s.shape)
    num = np.zeros(counts.size)
    den = np.zeros(counts.size)
    for c in np.unique(flat):
        members = flat == c
        i, j, k = np.unravel_index(c, s.shape)
        ug, phi = s.u_g[i, j, k], s.phi[i, j, k]
        rel = ug - s.v[members]
        beta = physics.wen_yu_beta_openfoam(
            phi, np.linalg.norm(rel, axis=1), s.d_p, s.rho_g, s.mu_g
        )
        mean = ug - s.v[members].mean(axis=0)
        whole = physics.wen_yu_beta_openfoam(phi, np.linalg.norm(mean), s.d_p, s.rho_g, s.mu_g)
        num[c] = (beta * rel[:, 2]).sum()
        den[c] = members.sum() * whole * mean[2]
    sm = coarsening.eulerian(s, 1, ("z",))
    live = counts.ravel() > 0
    got = sm.force["z"][live] / (sm.beta_model["B"][live] * sm.slip["z"][live])
    np.testing.assert_allclose(got, num[live] / den[live], rtol=1e-9)
    total = binning.bin_samples(sm, ONE_BIN, 3.0)
    t = total[total["form"] == "B"].iloc[0]
    spread = t["sum_force"] / t["sum_model_force"] - 1
    assert spread == pytest.approx(num.sum() / den.sum() - 1, rel=1e-6)
    assert 1e-6 < abs(spread) < 1e-2  # small, and not zero


def test_box_wide_filter_sums_to_the_solver_drag(run):
    _, snaps = run
    s = snaps[-1]
    total = s.f_drag.sum(axis=0)
    eul = coarsening.eulerian(s, 7, ("x", "y", "z"))
    lag = coarsening.lagrangian(s, 7, ("x", "y", "z"))
    for a, d in enumerate("xyz"):
        assert eul.force[d].sum() * np.prod(s.spacing) == pytest.approx(total[a], rel=1e-12)
        assert lag.force[d].sum() == pytest.approx(total[a], rel=1e-12)
    weight = physics.gas_buoyant_weight(s.n_particles, s.d_p, s.rho_p, s.rho_g, 9.81)
    assert total[2] / weight == pytest.approx(1.0, abs=0.02)  # the momentum budget


def _merged(snaps, conv):
    """Per-snapshot tables with every sample in one phi bin, Eulerian and Lagrangian."""
    tables = []
    for s in snaps:
        st = coarsening.grid_state(s, conv)
        parts = [
            binning.bin_samples(coarsening.eulerian(s, w, state=st), ONE_BIN, 3.0)
            for w in (1, 3, 5, 7)
        ]
        parts.append(coarsening.lagrangian_tables(s, [1, 3, 5, 7], ONE_BIN, state=st))
        tables.append(pd.concat(parts, ignore_index=True))
    corr, _ = fitting.correction_table(fitting.stack({"case": tables}), n_boot=200, min_count=1)
    return corr


def test_early_homogeneous_eulerian_and_lagrangian_agree_within_their_intervals(run):
    backend, snaps = run
    corr = _merged(snaps, SOLVER)
    corr = corr[corr["form"] == "B"].set_index(["method", "filter_cells"])
    # one cell: the Lagrangian is exactly 1, the Eulerian 1 up to the sub-cell spread (above)
    assert abs(corr.loc[("eulerian", 1), "ratio"] - 1) < 1e-2
    for w in (3, 5, 7):
        e, lg = corr.loc[("eulerian", w)], corr.loc[("lagrangian", w)]
        half = (e["ratio_hi"] - e["ratio_lo"]) / 2 + (lg["ratio_hi"] - lg["ratio_lo"]) / 2
        assert abs(e["ratio"] - lg["ratio"]) <= half, (backend, w, e["ratio"], lg["ratio"], half)
    # the self-induced baseline: below 1 once the filter is wider than a cell
    assert corr.loc[("lagrangian", 1), "ratio"] == pytest.approx(1.0, rel=1e-12)
    # (README: 0.90 for DPMFoam, 0.96 for MPPICFoam at 9-21 d_p, within 0.03)
    expected = {"dpmfoam": 0.90, "mppic": 0.96}[backend]
    for w in (3, 5, 7):
        for method in ("eulerian", "lagrangian"):
            assert corr.loc[(method, w), "ratio"] == pytest.approx(expected, abs=0.03)
