"""Physics validation of the DPMFoam set-up against the drag law it is configured with."""

import numpy as np
import pytest

from coarsedrag import config, physics, runner
from coarsedrag.cases import dpmfoam, plan
from coarsedrag.readers import openfoam

from .conftest import needs_openfoam

pytestmark = [needs_openfoam, pytest.mark.solver]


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
    vp = np.pi / 6 * d**3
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
    m = case.material
    v_cell = case.cell_size**3
    eps = 1 - vp / v_cell
    weight = vp * (m.rho_p - m.rho_g) * m.gravity

    def residual(w):
        return physics.wen_yu_beta_openfoam(1 - eps, w, d, m.rho_g, m.mu_g) * w - weight

    from scipy.optimize import brentq

    expected = brentq(residual, 1e-6, 5.0)
    slips, snaps = [], []
    for t in p.snapshot_times:
        s = openfoam.read_snapshot(tmp_path / "run", t)
        snaps.append(s)
        ijk = np.floor(s.x[0] / s.spacing).astype(int)
        slips.append(s.u_g[tuple(ijk)][2] - s.v[0, 2])
        assert s.n_particles == 1 and np.all((s.x >= 0) & (s.x < s.lengths))
    assert slips[-1] == pytest.approx(expected, rel=0.02)
    assert slips[0] == pytest.approx(slips[-1], rel=0.02)  # settled, not still accelerating
    # Schiller-Naumann with the voidage of one particle: a little below the Stokes value
    assert expected < case.v_t
    # the per-case checks see a steady state and a closed momentum budget: the drag
    # recomputed as the solver computes it carries the particle's buoyant weight
    from coarsedrag import checks

    result = checks.case_checks(snaps, "cell")
    assert result.steady, result.message
    assert abs(result.budget_error) < 0.02, result.message
