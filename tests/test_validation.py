"""Physics validation of the DPMFoam set-up against the drag law it is configured with."""

import numpy as np
import pytest

from coarsedrag import config, drive, physics, runner
from coarsedrag.cases import dpmfoam, plan
from coarsedrag.readers import openfoam

from .conftest import needs_openfoam, smoke_template

pytestmark = [needs_openfoam, pytest.mark.solver]


def _wen_yu_slip(case, phi: float) -> float:
    """The slip at which DPMFoam's drag (model B) carries one particle's buoyant weight
    (gas buoyancy: its ``gravity`` force)."""
    return physics.wen_yu_terminal_velocity(case.d_p, phi, case.material, model="B")


def test_single_particle_settles_at_the_wen_yu_terminal_velocity(tmp_path):
    """One 75 um particle in a periodic box of 80 d_p, cells of 20 d_p, for 6 tau_p.

    DPMFoam's particle feels WenYuDrag (model B: beta_i / eps, eps of its cell) with the gas
    velocity of its cell (``cell`` interpolation) and gravity with gas buoyancy, so its slip
    against the gas of its cell must settle at the speed where that drag balances
    m g (1 - rho_g/rho_p). (It falls about six box lengths on the way: through the periodic
    z faces again and again.)
    """
    d = 75e-6
    cfg = config.load("smoke")
    vp = physics.particle_volume(d)
    cfg["cases"] = [{"d_p": d, "phi": vp / (80 * d) ** 3}]
    cfg["domain"] = {"size_dp": [80, 80, 80], "cell_dp": 20}
    cfg["analysis"]["filter_cells"] = [1]
    cfg["analysis"]["parcel_sizes"] = [1]
    cfg["solver"]["tasks"] = 1
    cfg["schedule"] = {"warmup_tau": 5.0, "snapshot_every_tau": 0.5, "snapshots": 3}
    cfg = config.validate(cfg)
    case = config.cases(cfg)[0]
    assert case.n_particles == 1
    p = plan.plan_case(case, cfg)
    start = np.array([[0.5, 0.5, 0.5]]) * np.asarray(case.lengths)
    tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", start)
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    # model B at the voidage of the particle's own cell
    expected = physics.wen_yu_terminal_velocity(d, vp / case.cell_size**3, case.material, model="B")
    slips, snaps = [], []
    for t in p.snapshot_times:
        s = openfoam.read_snapshot(tmp_path / "run", t)
        snaps.append(s)
        ijk = np.floor(s.x[0] / s.spacing).astype(int)
        slips.append(s.u_g[tuple(ijk)][2] - s.v[0, 2])
        assert s.n_particles == 1 and np.all((s.x >= 0) & (s.x < s.lengths))
    assert slips[-1] == pytest.approx(expected, rel=0.005)  # README: 0.2 % (seen)
    assert slips[0] == pytest.approx(slips[-1], rel=0.02)  # settled, not still accelerating
    # Schiller-Naumann with the voidage of one particle: a little below the Stokes value
    assert expected < case.v_t
    # the per-case checks see a steady state and a closed momentum budget: the drag
    # recomputed as the solver computes it carries the particle's buoyant weight
    from coarsedrag import checks

    result = checks.case_checks(snaps, "cell")
    assert result.steady, result.message
    assert abs(result.budget_error) < 0.01, result.message


def test_homogeneous_suspension_slip_and_momentum_budget(tmp_path):
    """660 particles at <phi> = 0.1 in the smoke box, 2 ranks, to 2 tau_p.

    The slip the particles see (gas of their cell minus their velocity, what DPMFoam's drag
    uses) lies between the Wen-Yu (model-B) slip at their own cells' phi and the one at <phi>:
    within 5 % of the former, within 7 % of the latter. (The particles sit in denser than mean
    cells: with ~5 particles per 3 d_p cell the particle-weighted cell phi is ~0.13, not 0.1;
    seen 4-6 % below Wen-Yu at <phi>, varying by 1.5 % between snapshots.) The total drag
    carries the buoyant weight of the solids within 1 %, and the mixture momentum is
    balanced within 1 % of it after the drive correction at the end of the warm-up. The
    domain-mean slip is larger (about 25 % here): particles drag the gas of their own 3 d_p
    cells with them -- the self-induced velocity of point-particle CFD-DEM on fine grids,
    worth knowing when reading corrections.
    """
    from coarsedrag import checks, filtering

    schedule = {"warmup_tau": 1.5, "snapshot_every_tau": 0.25, "snapshots": 2}
    schedule["baseline_snapshots"] = 0  # this test is about the steady slip
    _, case, p, tmpl = smoke_template(tmp_path / "tmpl", tasks=2, schedule=schedule)
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt", tasks=2)
    expected = _wen_yu_slip(case, case.phi)
    snaps = [openfoam.read_snapshot(tmp_path / "run", t) for t in p.snapshot_times]
    local = np.mean(
        [(filtering.interpolate(s.u_g, s.x, s.spacing, "cell") - s.v)[:, 2].mean() for s in snaps]
    )

    own = []
    for s in snaps:
        phi_cell = np.round(filtering.interpolate(s.phi, s.x, s.spacing, "cell"), 8)
        values, inverse = np.unique(phi_cell, return_inverse=True)
        own.append(np.array([_wen_yu_slip(case, v) for v in values])[inverse].mean())
    own_slip = float(np.mean(own))
    assert own_slip < local < expected
    assert local == pytest.approx(own_slip, rel=0.05)
    assert local == pytest.approx(expected, rel=0.07)
    budget = checks.case_checks(snaps, "cell")
    # the momentum budget over the steady window, both ways: the drag carries the solids'
    # buoyant weight, and the mixture momentum is balanced (the drive was corrected at the
    # end of the warm-up: seen +1.0 % of the weight before, +0.1 % after)
    assert np.mean(budget.drag_over_weight) == pytest.approx(1.0, abs=0.01)
    corrections = drive.read_log(tmp_path / "run")
    warm = p.warmup_intervals * p.steps_per_snapshot * p.dt
    assert [c["time"] for c in corrections] == [pytest.approx(warm)]
    rate = runner.mixture_rate(tmp_path / "run")
    assert rate is not None and rate.t0 >= corrections[0]["time"] and abs(rate.rate) < 0.01
    assert np.mean([s.mean_slip()[2] for s in snaps]) > local  # the self-induced velocity
    # the drag recomputed from the snapshot as the solver computes it matches what the solver
    # itself transferred to the gas in that step (kinematicCloud:UTrans), in total and per cell,
    # in both snapshots
    for t, s in zip(p.snapshot_times, snaps, strict=True):
        transfer = -openfoam.read_momentum_transfer(tmp_path / "run", t)[..., 2] / p.dt
        drag = checks.solver_drag(s, "cell")[:, 2]
        assert drag.sum() == pytest.approx(transfer.sum(), rel=0.01)
        every, clean, n_clean = _per_cell_mismatch(s, drag, transfer, p.dt)
        # Per cell, the mismatch comes from particles that change cells during the step's ~100
        # collision sub-cycles (the solver applies each sub-cycle's drag in the cell the
        # particle is in then; the snapshot knows only where it ended): over every cell it was
        # 9.5-12.6 % rms in four snapshots of two runs, over the cells no particle can have
        # entered or left in the step 3.1-3.9 % (57-60 of 128 cells). README quotes both.
        assert every < 0.2, every
        assert n_clean >= 20 and clean < 0.06, (clean, n_clean)
        assert clean < every


def _per_cell_mismatch(s, drag, transfer, dt):
    """rms of (drag summed per cell - the solver's transfer) / rms transfer, over every cell
    and over the cells that no particle can have entered or left during the step (no particle
    within 1.5 |v| dt of a face of the cell, on either side); and how many such cells."""
    ijk = np.floor(s.x / s.spacing).astype(int)
    per_cell = np.zeros(s.shape)
    np.add.at(per_cell, tuple(ijk.T), drag)
    reach = 1.5 * np.abs(s.v) * dt
    touched = np.zeros(s.shape, bool)
    for corner in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3):
        other = np.floor((s.x + corner * reach) / s.spacing).astype(int) % np.array(s.shape)
        near = np.any(other != ijk, axis=1)
        touched[tuple(other[near].T)] = True
        touched[tuple(ijk[near].T)] = True

    def rms(mask):
        return float(
            np.sqrt(np.mean((per_cell - transfer)[mask] ** 2) / np.mean(transfer[mask] ** 2))
        )

    everywhere = np.ones(s.shape, bool)
    return rms(everywhere), rms(~touched), int((~touched).sum())


# The corners of the parameter space run through the whole chain in tests/test_extremes.py.


@pytest.mark.parametrize("cell_dp", [6, 3])
def test_homogeneous_suspension_initial_slip_is_wen_yu_at_its_phi(tmp_path, cell_dp):
    """2640 particles at <phi> = 0.1 in a 24^3 d_p box, DPMFoam with the collisions switched
    off (a random suspension barely collides in its first half tau_p; it isolates the drag
    law and the drive, and makes the run take seconds instead of the ~20 min the collision
    search costs on coarse cells). Snapshots at 0.25 and 0.5 tau_p.

    On cells of 6 d_p (~41 particles each) the particles see the mean voidage: the
    particle-weighted cell phi stays within 2 % of <phi>, and the initial slip -- both the
    one the particles see and the domain-mean one -- is Wen & Yu's at <phi> (seen 0.04 % and
    1 %). On cells of 3 d_p (~5 each) the particles gather into cells within half a tau_p
    (weighted phi 0.11 -> 0.12): the slip they see falls 2 -> 5 % below Wen & Yu at <phi> and
    the domain-mean slip rises 11 -> 25 % above (the self-induced velocity of fine grids, see
    the test above)."""
    import re

    from coarsedrag import checks, filtering

    schedule = {"warmup_tau": 0.0, "snapshot_every_tau": 0.25, "snapshots": 2}
    domain = {"size_dp": [24, 24, 24], "cell_dp": cell_dp}
    _, case, p, tmpl = smoke_template(tmp_path / "tmpl", tasks=1, schedule=schedule, domain=domain)
    assert case.n_particles == 2640
    props = tmpl / "constant" / "kinematicCloudProperties"
    text, n = re.subn(r"collisionModel\s+pairCollision;", "collisionModel none;", props.read_text())
    assert n == 1
    props.write_text(text)
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    expected = _wen_yu_slip(case, case.phi)
    snaps = [openfoam.read_snapshot(tmp_path / "run", t) for t in p.snapshot_times]
    seen, domain, weighted = [], [], []
    for s in snaps:
        seen.append((filtering.interpolate(s.u_g, s.x, s.spacing, "cell") - s.v)[:, 2].mean())
        domain.append(s.mean_slip()[2])
        weighted.append(filtering.interpolate(s.phi, s.x, s.spacing, "cell").mean())
    # relaxed: the drag carries the buoyant weight already at 0.25 tau_p
    ratios = checks.case_checks(snaps, "cell").drag_over_weight
    np.testing.assert_allclose(ratios, 1.0, atol=0.01)
    if cell_dp == 6:
        np.testing.assert_allclose(weighted, case.phi, rtol=0.02)
        np.testing.assert_allclose(seen, expected, rtol=0.01)
        np.testing.assert_allclose(domain, expected, rtol=0.05)
    else:
        assert weighted[0] > 1.05 * case.phi and weighted[1] > weighted[0]
        assert seen[1] < seen[0] < expected and seen[1] < 0.97 * expected
        assert domain[1] > domain[0] > 1.05 * expected
