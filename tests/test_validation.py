"""Physics validation of the DPMFoam set-up against the drag law it is configured with.

The cases and their measurements are ``coarsedrag.validation``'s; ``bench/validation.py``
runs the same ones and prints the figures the README quotes (``bench/figures/
validation.txt``); these tests assert the tolerances the README states for them."""

import numpy as np
import pytest

from coarsedrag import validation

from .conftest import needs_openfoam, random_snapshot


@needs_openfoam
@pytest.mark.solver
def test_single_particle_settles_at_the_wen_yu_terminal_velocity(tmp_path):
    """One 75 um particle, periodic box of 80 d_p, cells of 20 d_p, 6 tau_p: its slip against
    the gas of its cell settles where model-B drag at its cell's voidage carries its buoyant
    weight (README: within 0.5 %), and the per-case checks see a steady state and a momentum
    budget closed within 1 %."""
    m = validation.single_particle(tmp_path)
    assert m["n_particles"] == 1 and m["inside"]
    slips = m["slips"]
    assert slips[-1] == pytest.approx(m["expected"], rel=0.005)
    assert slips[0] == pytest.approx(slips[-1], rel=0.02)  # settled, not still accelerating
    # Schiller-Naumann with the voidage of one particle: a little below the Stokes value
    assert m["expected"] < m["v_t"]
    assert m["steady"], m["message"]
    assert abs(m["budget_error"]) < 0.01, m["message"]


@needs_openfoam
@pytest.mark.solver
def test_homogeneous_suspension_slip_and_momentum_budget(tmp_path):
    """660 particles at <phi> = 0.1 in the smoke box, 2 ranks, to 2 tau_p.

    The slip the particles see lies between the Wen-Yu (model-B) slip at their own cells'
    phi and the one at <phi>: within 5 % of the former, within 12 % of the latter (the
    particles sit in denser than mean cells). The total drag carries the buoyant weight of
    the solids within 1 %, the mixture momentum is balanced within 1 % of it after the drive
    correction at the end of the warm-up, and the domain-mean slip is larger than the seen one
    (the self-induced velocity of point-particle CFD-DEM on fine grids). The drag recomputed
    from each snapshot as the solver computes it matches what the solver transferred to the
    gas in that step within 1 % in total; per cell below 20 % rms over every cell and below
    6 % over the cells no particle can have entered or left in the step (the README's
    tolerances; particles change cells during the step's ~100 collision sub-cycles)."""
    m = validation.homogeneous_suspension(tmp_path, tasks=2)
    local, own, expected = np.mean(m["seen"]), np.mean(m["own"]), m["expected"]
    assert own < local < expected
    assert local == pytest.approx(own, rel=0.05)
    assert local == pytest.approx(expected, rel=0.12)
    assert np.mean(m["drag_over_weight"]) == pytest.approx(1.0, abs=0.01)
    assert [c["time"] for c in m["corrections"]] == [pytest.approx(m["warmup_end"])]
    rate = m["rate"]
    assert rate is not None and rate["t0"] >= m["corrections"][0]["time"]
    assert abs(rate["rate"]) < 0.01
    assert np.mean(m["domain"]) > local  # the self-induced velocity
    np.testing.assert_allclose(m["drag_over_transfer"], 1.0, rtol=0.01)
    for every, clean, n_clean in zip(
        m["per_cell_every"], m["per_cell_clean"], m["clean_cells"], strict=True
    ):
        assert every < 0.2, every
        assert n_clean >= 20 and clean < 0.06, (clean, n_clean)
        assert clean < every


def test_per_cell_mismatch_sees_a_misplaced_drag(tmp_path):
    """The per-cell comparison can fail: a transfer equal to the drag summed per cell gives
    zero, the same transfer shifted by one cell does not."""
    s = random_snapshot(seed=3, shape=(6, 6, 6), n=400)
    drag = np.ones(s.n_particles)
    ijk = np.floor(s.x / s.spacing).astype(int)
    transfer = np.zeros(s.shape)
    np.add.at(transfer, tuple(ijk.T), drag)
    every, clean, _ = validation.per_cell_mismatch(s, drag, transfer, dt=1e-12)
    assert every == pytest.approx(0.0, abs=1e-12) and clean == pytest.approx(0.0, abs=1e-12)
    every, _, _ = validation.per_cell_mismatch(s, drag, np.roll(transfer, 1, axis=0), dt=1e-12)
    assert every > 0.3


# The corners of the parameter space run through the whole chain in tests/test_extremes.py.


@needs_openfoam
@pytest.mark.solver
@pytest.mark.parametrize("cell_dp", [6, 3])
def test_homogeneous_suspension_initial_slip_is_wen_yu_at_its_phi(tmp_path, cell_dp):
    """2640 particles at <phi> = 0.1 in a 24^3 d_p box, collisions off, snapshots at 0.25 and
    0.5 tau_p. On cells of 6 d_p (~41 particles each) the particles see the mean voidage:
    the particle-weighted cell phi stays within 2 % of <phi>, the slip they see is Wen &
    Yu's at <phi> within 1 % and the domain-mean one within 5 % (the README's tolerances).
    On cells of 3 d_p (~5 each) the particles gather into cells within half a tau_p: the
    weighted phi rises above 1.05 <phi>, the slip they see falls below Wen & Yu at <phi>
    (by more than 3 % at 0.5 tau_p) and the domain-mean slip rises above it (by more than
    5 %): the self-induced velocity of fine grids."""
    m = validation.initial_slip(tmp_path, cell_dp)
    assert m["n_particles"] == 2640
    seen, domain, weighted, expected = m["seen"], m["domain"], m["weighted_phi"], m["expected"]
    # the drag carries the buoyant weight already at 0.25 tau_p
    np.testing.assert_allclose(m["drag_over_weight"], 1.0, atol=0.01)
    if cell_dp == 6:
        np.testing.assert_allclose(weighted, m["phi"], rtol=0.02)
        np.testing.assert_allclose(seen, expected, rtol=0.01)
        np.testing.assert_allclose(domain, expected, rtol=0.05)
    else:
        assert weighted[0] > 1.05 * m["phi"] and weighted[1] > weighted[0]
        assert seen[1] < seen[0] < expected and seen[1] < 0.97 * expected
        assert domain[1] > domain[0] > 1.05 * expected
