"""The drive correction: its rate fit and decision on synthetic series, its log, and (real
DPMFoam) a wrong drive corrected between restart chunks."""

import json

import numpy as np
import pytest

from coarsedrag import config, cost, drive, physics, runner
from coarsedrag.cases import dpmfoam
from coarsedrag.readers import openfoam

from .conftest import needs_openfoam, smoke_template

SMOKE = config.cases(config.validate(config.load("smoke")))[0]
# the smoke box's solids' buoyant weight [N] and cross-section [m^2]: realistic magnitudes
W = physics.gas_buoyant_weight(
    SMOKE.n_particles, SMOKE.d_p, SMOKE.material.rho_p, SMOKE.material.rho_g, SMOKE.material.gravity
)
AREA = SMOKE.lengths[0] * SMOKE.lengths[1]


def test_the_rate_of_a_straight_line_is_its_slope_in_units_of_the_weight():
    t = np.linspace(0.01, 0.02, 60)
    rng = np.random.default_rng(3)
    p = 1e-7 + 0.031 * W * t + 1e-4 * W * 1e-3 * rng.standard_normal(t.size)
    r = drive.momentum_rate(t, p, W)
    assert r is not None and r.rate == pytest.approx(0.031, rel=1e-2)
    assert r.steady and r.steps == 60
    # only the window after t_from counts: a start-up bend before it is ignored
    bent = np.where(t < 0.012, p - 5 * W * (0.012 - t), p)
    assert not drive.momentum_rate(t, bent, W).steady
    assert drive.momentum_rate(t, bent, W, t_from=0.012).rate == pytest.approx(0.031, rel=2e-2)
    assert drive.momentum_rate(t, p, W, t_from=0.03) is None


def test_a_bending_series_is_not_steady_and_keeps_the_drive():
    """The start-up transient: the rate halves from one half of the window to the next."""
    t = np.linspace(0.0, 0.01, 40)
    p = -0.25 * W * 0.002 * (1 - np.exp(-t / 0.002))
    r = drive.momentum_rate(t, p, W)
    assert not r.steady
    d = drive.decide(r, -2.0, W, 1.2, 1e-6)
    assert not d.changed and "not steady" in d.reason


def test_the_decision_shifts_the_jump_to_cancel_a_steady_drift_and_clamps_a_wild_one():
    rho_g, area = SMOKE.material.rho_g, AREA
    jump = -2.05
    t = np.linspace(0.0, 0.01, 50)
    for frac in (0.05, -0.03):
        r = drive.momentum_rate(t, frac * W * t, W)
        d = drive.decide(r, jump, W, rho_g, area)
        assert d.changed
        # the new jump's force on the gas, -jump rho_g A, is smaller by the drift
        assert -(d.new_jump - jump) * rho_g * area == pytest.approx(-frac * W, rel=1e-9)
    small = drive.decide(drive.momentum_rate(t, 0.001 * W * t, W), jump, W, rho_g, area)
    assert not small.changed and "within" in small.reason
    few = drive.decide(drive.momentum_rate(t[:5], 0.1 * W * t[:5], W), jump, W, rho_g, area)
    assert not few.changed and "steps" in few.reason
    wild = drive.decide(drive.momentum_rate(t, 1e4 * W * t, W), jump, W, rho_g, area)
    assert wild.new_jump == pytest.approx(jump * (1 - drive.MAX_CHANGE)) and "set-up" in wild.reason
    with pytest.raises(ValueError, match="not finite"):
        drive.momentum_rate(t, np.full_like(t, np.nan), W)


def test_the_log_says_which_jump_made_each_time(tmp_path):
    t = np.linspace(0.0, 0.01, 50)
    r = drive.momentum_rate(t, 0.05 * W * t, W)
    d1 = drive.decide(r, -2.0, W, 1.2, 1e-6)
    drive.record(tmp_path, 0.01, d1)
    d2 = drive.Decision(r, d1.new_jump, -1.9, "again")
    drive.record(tmp_path, 0.02, d2)
    dt = 1e-4
    assert drive.jump_at(tmp_path, 0.005, -2.0, dt) == -2.0
    assert drive.jump_at(tmp_path, 0.01, -2.0, dt) == -2.0  # written before the correction
    assert drive.jump_at(tmp_path, 0.0101, -2.0, dt) == d1.new_jump
    assert drive.jump_at(tmp_path, 0.03, -2.0, dt) == -1.9
    assert drive.last_correction(tmp_path) == 0.02
    assert [e["time"] for e in drive.read_log(tmp_path)] == [0.01, 0.02]
    (tmp_path / drive.DRIVE_LOG).write_text(json.dumps({"nothing": 1}))
    with pytest.raises(ValueError, match="coarsedrag.drive.json: not a coarsedrag drive log"):
        drive.read_log(tmp_path)


def test_series_rows_keep_each_time_once_across_restarts(tmp_path):
    """A run killed after t = 0.5 restarts from 0.3: the restarted rows supersede."""
    root = tmp_path / "cloudMomentum"
    (root / "0").mkdir(parents=True)
    (root / "0.3").mkdir()
    (root / "0" / "m.dat").write_text(
        "# header\n" + "".join(f"{k / 10:g} ({k} 0 {k})\n" for k in range(1, 6))
    )
    (root / "0.3" / "m.dat").write_text("".join(f"{k / 10:g} 0 0 {-k}\n" for k in range(4, 8)))
    t, v = openfoam._series_rows(root, "*.dat")
    np.testing.assert_allclose(t, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7])
    np.testing.assert_allclose(v[:, 2], [1, 2, 3, -4, -5, -6, -7])
    (root / "0.3" / "m.dat").write_text("0.4 oops\n")
    with pytest.raises(openfoam.FoamReadError, match="m.dat: cannot read the row"):
        openfoam._series_rows(root, "*.dat")


@needs_openfoam
@pytest.mark.solver
def test_a_wrong_drive_is_corrected_between_restart_chunks(tmp_path, capsys):
    """The smoke case set up with a drive 5 % too strong (as if from a wrong mixture
    density), run in 5 restart chunks of 0.1 tau_p on 2 ranks: the mixture momentum rises
    at ~5 % of the solids' buoyant weight; the restart at the end of the warm-up sees that
    over the warm-up's second half, shifts the fixedJump back to within 1 % of the designed
    one, and over the snapshots the
    mixture momentum is balanced within 1 % of the weight. The snapshot reader uses the
    corrected jump: the periodic pressure part has no ramp after the correction."""
    schedule = {"warmup_tau": 0.2, "snapshot_every_tau": 0.1, "snapshots": 3}
    schedule["baseline_snapshots"] = 0  # the restarts counted below are the chunks' own
    _, case, p, tmpl = smoke_template(tmp_path / "tmpl", tasks=2, schedule=schedule)
    designed = dpmfoam.pressure_jump(case)
    meta = json.loads((tmpl / "coarsedrag.json").read_text())
    meta["pressure_jump"] = 1.05 * designed
    (tmpl / "coarsedrag.json").write_text(json.dumps(meta))
    openfoam.set_pressure_jump(tmpl / "0" / "p", 1.05 * designed)
    run, log = tmp_path / "run", tmp_path / "log.txt"
    for end in cost.chunk_end_times(p, 5):
        runner.run_case(tmpl, run, log, until=end, tasks=2, progress=open(tmp_path / "p", "w"))
    corrections = drive.read_log(run)
    assert corrections, log.read_text()[-3000:]
    first = corrections[0]
    warm = meta["warmup_end"]
    # measured over the second half of the warm-up, corrected before the first snapshot
    assert first["time"] == pytest.approx(warm) and first["window"][0] >= 0.5 * warm * (1 - 1e-9)
    # the too-strong drive, measured: 5 % of the mixture weight, in units of the solids'
    excess = 0.05 * physics.mixture_density(case.phi, case.material.rho_p, case.material.rho_g)
    excess /= case.phi * (case.material.rho_p - case.material.rho_g)
    assert first["rate_over_weight"] == pytest.approx(excess, abs=0.01)
    assert corrections[-1]["new_jump"] == pytest.approx(designed, rel=0.01)
    after = runner.mixture_rate(run)
    assert after is not None and after.steps >= 12
    assert abs(after.rate) < 0.01, after
    # the reader removes the ramp of the jump in effect at each time
    t_last = p.snapshot_times[-1]
    assert drive.jump_at(run, t_last, meta["pressure_jump"], p.dt) == corrections[-1]["new_jump"]
    snap = openfoam.read_snapshot(run, t_last)
    pz = snap.p_g.mean(axis=(0, 1))
    trend = np.polyfit(np.arange(pz.size), pz, 1)[0] * pz.size
    # (with the uncorrected jump a ramp of the correction's size, 0.13 Pa, would remain; the
    # fitted trend of the growing fluctuations is ~0.03 Pa at this time)
    assert abs(trend) < 0.4 * abs(corrections[-1]["new_jump"] - meta["pressure_jump"]) * snap.rho_g
    # every restart said what it did with the drive, and why
    assert log.read_text().count("drive at t = ") == 4
    # and the command line shows the balance of a run, running or finished
    from coarsedrag import cli

    assert cli.main(["balance", str(run)]) == 0
    out = capsys.readouterr().out
    assert "drive corrected at t = " in out and "% of the solids' buoyant weight" in out
    assert cli.main(["balance", str(tmp_path / "tmpl")]) == 2  # never run: said so
    assert "no gasMomentum or cloudMomentum series" in capsys.readouterr().err


P_FILE = """FoamFile { version 2.0; format ascii; class volScalarField; object p; }
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    zmin { type fixedJump; patchType cyclic; jump uniform -2.0; value uniform 0; }
    zmax { type fixedJump; patchType cyclic; value uniform 0; }
}
"""


def test_a_restart_killed_between_the_log_and_the_p_files_is_repaired(tmp_path):
    """The log says the jump became -1.9 at t = 0.01, the p files still say -2.0 (a kill
    between the two writes): the next restart makes the files follow the log, case and
    processor directories alike, and leaves an untouched run untouched."""
    meta = {"pressure_jump": -2.0, "dt": 1e-4, "warmup_end": 0.005, "n_particles": 660,
            "d_p": 7.5e-5, "lengths": [9e-4, 9e-4, 1.8e-3],
            "material": {"rho_p": 1500.0, "rho_g": 1.3, "gravity": 9.81}}  # fmt: skip
    (tmp_path / "coarsedrag.json").write_text(json.dumps(meta))
    files = [tmp_path / "0.01" / "p", tmp_path / "processor0" / "0.01" / "p"]
    for f in files:
        f.parent.mkdir(parents=True)
        f.write_text(P_FILE)
    log = tmp_path / "log.txt"
    with open(log, "w") as fh:  # no series here: nothing to measure, and no log yet
        assert not runner.correct_drive(tmp_path, 0.01, fh).changed
    assert all(openfoam.pressure_jump_in(f) == -2.0 for f in files)
    t = np.linspace(0.005, 0.01, 50)
    r = drive.momentum_rate(t, 0.05 * W * t, W)
    drive.record(tmp_path, 0.01, drive.Decision(r, -2.0, -1.9, "test"))
    with open(log, "a") as fh:
        assert not runner.correct_drive(tmp_path, 0.01, fh).changed
    assert all(openfoam.pressure_jump_in(f) == -1.9 for f in files)
    assert "set to the logged fixedJump" in log.read_text()
    assert "boundaryField" in files[0].read_text() and "zmax" in files[0].read_text()


P_TEMPLATE = """FoamFile
{{
    version     2.0;
    format      {fmt};
    class       volScalarField;
    object      p;
}}
dimensions      [0 2 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{{
    zmin
    {{
        type            fixedJump;
        patchType       cyclic;
        jump            {jump}
        value           uniform 0;
    }}
    zmax
    {{
        type            fixedJump;
        patchType       cyclic;
        value           uniform 0;
    }}
}}
"""


@pytest.mark.parametrize("form", ["uniform", "list", "multiline", "binary"])
def test_every_form_of_the_written_jump_is_read_and_rewritten(tmp_path, form):
    """reconstructPar writes the jump of an odd cell count split over two ranks as a list of
    equal values (seen: 225 values on a 15 x 15 patch); ascii, multi-line or binary."""
    from coarsedrag.readers import openfoam

    n, j = 225, -10.2667686923
    entry = {
        "uniform": f"uniform {j};",
        "list": f"nonuniform List<scalar> {n}(" + " ".join([repr(j)] * n) + ");",
        "multiline": f"nonuniform List<scalar> \n{n}\n(\n" + "\n".join([repr(j)] * n) + "\n)\n;",
    }
    path = tmp_path / "p"
    if form == "binary":
        head, tail = P_TEMPLATE.format(fmt="binary", jump="@@").split("@@")
        body = np.full(n, j).astype("<f8").tobytes()
        path.write_bytes(
            head.encode() + f"nonuniform List<scalar> {n}(".encode() + body + b");" + tail.encode()
        )
    else:
        path.write_text(P_TEMPLATE.format(fmt="ascii", jump=entry[form]))
    assert openfoam.pressure_jump_in(path) == j
    openfoam.set_pressure_jump(path, -9.5)
    assert openfoam.pressure_jump_in(path) == -9.5
    assert b"zmax" in path.read_bytes() and b"uniform -9.5;" in path.read_bytes()


def test_a_varying_jump_is_refused_by_name(tmp_path):
    from coarsedrag.readers import openfoam

    values = " ".join(["-10.2"] * 4 + ["-10.3"])
    path = tmp_path / "p"
    path.write_text(P_TEMPLATE.format(fmt="ascii", jump=f"nonuniform List<scalar> 5({values});"))
    with pytest.raises(openfoam.FoamReadError, match=r"p: the zmin fixedJump is not uniform"):
        openfoam.pressure_jump_in(path)
