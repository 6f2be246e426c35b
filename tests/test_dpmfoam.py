"""The DPMFoam case generator and reader, with the real OpenFOAM tools."""

import json
import subprocess

import numpy as np
import pytest

from coarsedrag import config, packing, physics, runner, snapshot, validation
from coarsedrag.cases import dpmfoam, plan
from coarsedrag.readers import openfoam

from .conftest import needs_openfoam

pytestmark = [needs_openfoam, pytest.mark.solver]


@pytest.fixture(scope="module")
def smoke():
    cfg = config.validate(config.load("smoke"))
    return cfg, config.cases(cfg)[0]


def test_plan_refuses_an_unstable_step(smoke):
    cfg, case = smoke
    with pytest.raises(plan.UnstableStepError, match="Courant"):
        plan.plan_case(case, cfg, dt=1e-2)
    p = plan.plan_case(case, cfg)
    v_t = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material)
    assert v_t < case.v_t  # the Stokes velocity overstates the settling speed
    assert p.dt * cfg["solver"]["impact_speed_vt"] * v_t / case.cell_size <= 0.3 + 1e-12
    assert p.collision_step < p.contact_time
    assert abs(p.steps_per_snapshot * p.dt - 0.004 * case.tau_p) < 1e-15


def test_generated_dictionaries_are_valid_openfoam(tmp_path, smoke):
    cfg, case = smoke
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    d = dpmfoam.write_case(case, cfg, p, tmp_path / "c", x)
    env = runner.foam_env()
    for f in [
        "system/controlDict",
        "system/fvSchemes",
        "system/fvSolution",
        "constant/kinematicCloudProperties",
        "constant/transportProperties",
        "0/p",
        "0/U.air",
    ]:
        r = subprocess.run(["foamDictionary", str(d / f)], capture_output=True, text=True, env=env)
        assert r.returncode == 0, (f, r.stdout[-500:], r.stderr[-500:])
    r = subprocess.run(
        ["foamDictionary", "-entry", "boundaryField.zmin.jump", str(d / "0/p")],
        capture_output=True,
        text=True,
        env=env,
    )
    assert f"{dpmfoam.pressure_jump(case):.6g}"[:6] in r.stdout
    alpha = subprocess.run(
        [
            "foamDictionary",
            "-entry",
            "subModels.pairCollisionCoeffs.pairSpringSliderDashpotCoeffs.alpha",
            "-value",
            str(d / "constant/kinematicCloudProperties"),
        ],
        capture_output=True,
        text=True,
        env=env,
    )
    assert physics.tsuji_restitution(float(alpha.stdout)) == pytest.approx(0.9, abs=1e-6)
    for tool in (["blockMesh"], ["checkMesh"]):
        r = subprocess.run(tool, cwd=d, capture_output=True, text=True, env=env)
        assert r.returncode == 0 and "FOAM FATAL" not in r.stdout, r.stdout[-1000:]
    assert "Mesh OK." in r.stdout


def test_dpmfoam_runs_and_converts(tmp_path, smoke):
    cfg, case = smoke
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", x)
    summary = runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    assert len(summary["written"]) >= p.snapshots
    meta = json.loads((tmp_path / "run" / "coarsedrag.json").read_text())
    snap = openfoam.read_snapshot(tmp_path / "run", meta["snapshot_times"][-1])
    assert snap.n_particles == case.n_particles
    assert np.array_equal(snap.ids, np.arange(case.n_particles))
    assert snap.shape == case.shape
    # the solver's phi conserves solid volume to its averaging's precision
    assert snap.phi.mean() == pytest.approx(
        case.n_particles * snap.particle_volume / case.box_volume, rel=1e-3
    )
    # the gas rises and the particles are still near rest after a few steps
    assert snap.u_g[..., 2].mean() > 0
    # the mean-gradient ramp is gone: no linear trend of p'' along z
    pz = snap.p_g.mean(axis=(0, 1))
    z = np.arange(len(pz))
    trend = np.polyfit(z, pz, 1)[0] * len(pz)
    ramp = abs(dpmfoam.pressure_jump(case)) * case.material.rho_g
    assert abs(trend) < 0.05 * ramp
    # phi mapped from the particles conserves their volume exactly (kernel, periodic)
    from coarsedrag import coarsening

    recomputed = coarsening.Convention(resolved_force="recomputed", mapping="kernel")
    mapped = coarsening.grid_state(snap, recomputed).phi
    exact = snap.n_particles * snap.particle_volume / case.box_volume
    assert mapped.mean() == pytest.approx(exact, rel=1e-12)
    # every particle inside the box
    assert np.all((snap.x >= 0) & (snap.x < case.lengths))
    path = snapshot.write(tmp_path / "s.h5", snap)
    back = snapshot.read(path)
    assert np.array_equal(back.x, snap.x) and np.array_equal(back.u_g, snap.u_g)
    # the per-step momentum series (gas function object, cloud log lines): every step once,
    # and at a written time the same momentum the snapshot holds
    series = openfoam.momentum_series(tmp_path / "run")
    assert series.t.size == p.snapshot_steps[-1]
    np.testing.assert_allclose(np.diff(series.t), p.dt, rtol=1e-6)
    k = int(np.argmin(abs(series.t - snap.time)))
    cell = float(np.prod(snap.spacing))
    gas = snap.rho_g * ((1 - snap.phi)[..., None] * snap.u_g).sum(axis=(0, 1, 2)) * cell
    particles = physics.particle_mass(snap.d_p, snap.rho_p) * snap.v.sum(axis=0)
    np.testing.assert_allclose(series.gas[k], gas, rtol=1e-6, atol=1e-9 * abs(gas[2]))
    np.testing.assert_allclose(
        series.particles[k], particles, rtol=1e-6, atol=1e-6 * abs(particles[2])
    )
    # the run's summary for the report: its per-step slip is the snapshot's mean slip
    report = runner.momentum_summary(tmp_path / "run")
    j = int(np.argmin(abs(np.asarray(report["t"]) - snap.time)))
    assert report["slip_z"][j] == pytest.approx(snap.mean_slip()[2], rel=1e-5)
    # DPMFoam's collision sub-cycles of the step after each written time are OpenFOAM's
    # pair-model count at that time's fastest particle (|U| + |omega| d/2), exactly
    _check_subcycles(tmp_path / "run", tmp_path / "log.txt", case, p, cfg)
    # rerunning a finished run does nothing and loses nothing
    again = runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    assert again["written"] == summary["written"]


def _check_subcycles(run, log, case, p, cfg) -> None:
    import re

    text = log.read_text()
    blocks = re.split(r"(?m)^Time = ", text)[1:]
    steps = {}
    for b in blocks:
        m = re.search(r"(?m)^\s*(\d+) move-collide subCycles", b)
        steps[float(b.split(None, 1)[0])] = int(m.group(1)) if m else 1
    times = sorted(steps)
    written = [t for t, _ in openfoam.time_directories(run) if 0 < t < times[-1]]
    assert written
    res = cfg["solver"]["collision_resolution_steps"]
    seen = []
    for t in written:
        base = run / openfoam.nearest_time(run, t, 1e-9).name / "lagrangian" / openfoam.CLOUD

        def vec(name, base=base):
            text = openfoam._body(base / name)
            m = re.search(r"\n(\d+)\{([^}]*)\}", text)  # uniform: N{(x y z)}
            if m:
                one = openfoam._numbers(m.group(2), base / name)
                return np.broadcast_to(one, (int(m.group(1)), 3))
            k, blk = openfoam._list_block(text, base / name)
            return openfoam._numbers(blk, base / name).reshape(k, 3)

        inertia = 0.1 * physics.particle_mass(case.d_p, case.material.rho_p) * case.d_p**2
        omega = np.linalg.norm(vec("angularMomentum"), axis=1) / inertia
        fastest = float((np.linalg.norm(vec("U"), axis=1) + omega * case.d_p / 2).max())
        after = min(times, key=lambda s: abs(s - (t + p.dt)))
        expected = physics.openfoam_subcycles(case.d_p, case.material, p.dt, fastest, res)
        seen.append((steps[after], expected))
    assert all(a == b for a, b in seen), seen
    # the runner's per-step record in the run directory (it outlives the job logs): every
    # step once, with the sub-cycles and the CPU and wall seconds the solver printed
    files = sorted((run / "postProcessing" / runner.STEPS).glob("*/steps.dat"))
    rec = np.concatenate([np.loadtxt(f, ndmin=2) for f in files])
    assert rec.shape == (len(times), 5)
    np.testing.assert_allclose(rec[:, 0], times, rtol=1e-9)
    assert [int(k) for k in rec[:, 3]] == [steps[t] for t in times]
    for f in files:  # CPU and wall seconds count from each solver start (a leg)
        one = np.loadtxt(f, ndmin=2)
        assert np.all(np.diff(one[:, 1]) >= 0) and np.all(np.diff(one[:, 2]) >= 0)
    assert np.all(rec[:, 4] >= 0) and rec[-1, 4] > 0  # Courant: 0 on the first step from rest
    cpu = [float(x) for x in re.findall(r"(?m)^ExecutionTime = (\S+) s", text)]
    np.testing.assert_allclose(rec[:, 1], cpu, rtol=1e-12)
    assert max(a for a, _ in seen) > 1  # the count is exercised, not the 1 of a cloud at rest
    # OpenFOAM's contact time is 1.87x shorter than the Hertz one at the same speed (R = d/4
    # and 2 U against the plan's m*, r*): the plan's DPMFoam count is that many Hertz steps
    assert 1.87 * 0.97 < p.foam_subcycles / p.collision_substeps < 1.87 * 1.03


def test_two_ranks_give_the_serial_solution(tmp_path, smoke):
    """decomposePar / mpirun / reconstructPar: same particles, same gas flow as in serial."""
    cfg, case = smoke
    cfg2 = {**cfg, "solver": {**cfg["solver"], "tasks": 2}}
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    snaps = []
    for name, c, tasks in (("serial", cfg, 1), ("parallel", cfg2, 2)):
        tmpl = dpmfoam.write_case(case, c, p, tmp_path / f"tmpl-{name}", x)
        runner.run_case(tmpl, tmp_path / name, tmp_path / f"{name}.log", tasks=tasks)
        snaps.append(openfoam.read_snapshot(tmp_path / name, p.snapshot_times[-1]))
    serial, parallel = snaps
    assert parallel.n_particles == serial.n_particles
    assert len(np.unique(parallel.ids)) == parallel.n_particles
    # the drive survives the decomposition (it would not if z were split)
    np.testing.assert_allclose(parallel.mean_slip(), serial.mean_slip(), rtol=1e-3, atol=1e-6)
    np.testing.assert_allclose(parallel.phi, serial.phi, atol=1e-9)
    assert dpmfoam.decomposition(case.shape, 2)[2] == 1
    # the decomposed case read directly gives the same snapshot as its reconstruction
    direct = openfoam.read_snapshot(tmp_path / "parallel", p.snapshot_times[-1], decomposed=True)
    for name in ("phi", "u_g", "p_g", "v", "ids"):
        np.testing.assert_array_equal(getattr(direct, name), getattr(parallel, name), err_msg=name)
    # reconstructPar recomputes positions from barycentric coordinates: the last written digit
    np.testing.assert_allclose(direct.x, parallel.x, rtol=0, atol=1e-13)


def test_mppic_variant_runs_from_the_same_generator(tmp_path, smoke):
    cfg, case = smoke
    cfg = {**cfg, "backend": "mppic", "solver": {**cfg["solver"], "tasks": 1}}
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", x, collisions=False)
    props = (tmpl / "constant/kinematicCloudProperties").read_text()
    assert "collisionModel  none" in props and "HarrisCrighton" in props
    # the collision surrogates of OpenFOAM's MPPIC tutorials, read by v1912 (the run below)
    assert "dampingModel    relaxation" in props and "isotropyModel   stochastic" in props
    assert "nonEquilibrium" in props and "eps             0.01" in props
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    snap = openfoam.read_snapshot(tmp_path / "run", p.snapshot_times[-1])
    assert snap.backend == "MPPICFoam"
    assert snap.n_particles == case.n_particles
    assert snap.u_g[..., 2].mean() > 0  # driven by the same pressure jump
    # the same momentum series (MPPICFoam's cloud prints the same lines), ready for the
    # drive correction that parcels need most (solver-notes: 7 % drift)
    series = openfoam.momentum_series(tmp_path / "run")
    assert series.t.size == p.snapshot_steps[-1]
    mass = physics.particle_mass(snap.d_p, snap.rho_p)
    assert series.particles[-1, 2] == pytest.approx(mass * snap.v[:, 2].sum(), rel=1e-6)
    # the drag recomputed from the written state (the snapshot's f_drag) is what MPPICFoam
    # transfers to the gas in the step that starts there (bench/drag_transfer.py: in a
    # clustered state, not in the step that ended there)
    found = validation.drag_against_transfer(
        tmp_path / "run", p.snapshot_times[-1], tmp_path / "again", steps=1
    )
    assert found["application"] == "MPPICFoam" and len(found["rows"]) == 2
    first = found["rows"][0]
    assert first["time"] == pytest.approx(p.snapshot_times[-1])
    assert first["next"]["total"] == pytest.approx(1.0, abs=0.01), first
    assert first["next"]["clean_cells"] > 0 and first["next"]["per_cell_clean"] < 0.03, first
    assert found["rows"][1]["next"] is None
    with pytest.raises(FileExistsError, match="again: exists"):
        validation.drag_against_transfer(tmp_path / "run", snap.time, tmp_path / "again")


def test_mppic_packing_limiter_is_the_force_that_is_neither_drag_nor_gravity(tmp_path, smoke):
    """The particles' momentum budget of MPPICFoam step by step (validation.momentum_budget):
    without the packing model it closes to round-off (drag + gravity = dP_p/dt, each from the
    solver's own output); the implicit packing model conserves the cloud's momentum with its
    limiter off (the stress of a periodic box has no net force) and not with it on (it keeps
    only the corrections that oppose the mean particle flux: in this start-up, +17 % of the
    buoyant weight); the collision surrogates add next to nothing."""
    cfg, case = smoke
    cfg = config.validate({**cfg, "backend": "mppic", "solver": {**cfg["solver"], "tasks": 1}})
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", x, collisions=False)
    assert "applyLimiting   yes" in (tmpl / "constant/kinematicCloudProperties").read_text()
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    t = p.snapshot_times[-1]
    other = {}
    for name, cloud in {
        "none": {"packingModel": "none", "dampingModel": "none", "isotropyModel": "none"},
        "no_limiting": {"applyLimiting": "no"},
        "base": {},
    }.items():
        budget = validation.momentum_budget(tmp_path / "run", t, tmp_path / name, 6, 2, cloud)
        assert len(budget["rows"]) == 2 and budget["cloud"] == cloud
        other[name] = [r["other"] for r in budget["rows"]]
    assert max(map(abs, other["none"])) < 1e-6, other
    assert max(map(abs, other["no_limiting"])) < 0.02, other
    assert min(other["base"]) > 0.1, other
    # the option that switches it off
    off = config.validate(
        {**cfg, "solver": {**cfg["solver"], "mppic": {**cfg["solver"]["mppic"], "limiting": False}}}
    )
    d = dpmfoam.write_case(case, off, p, tmp_path / "off", x, collisions=False)
    assert "applyLimiting   no" in (d / "constant/kinematicCloudProperties").read_text()
    with pytest.raises(ValueError, match="0 entries 'noSuchEntry'"):
        validation.run_on(tmp_path / "run", t, tmp_path / "bad", 2, cloud={"noSuchEntry": "x"})


def test_a_graded_mesh_is_refused_by_name(tmp_path, smoke):
    cfg, case = smoke
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    d = dpmfoam.write_case(case, cfg, p, tmp_path / "c", x)
    mesh = d / "system" / "blockMeshDict"
    mesh.write_text(mesh.read_text().replace("simpleGrading (1 1 1)", "simpleGrading (1 1 3)"))
    subprocess.run(["blockMesh"], cwd=d, capture_output=True, env=runner.foam_env(), check=True)
    with pytest.raises(openfoam.FoamReadError, match=r"points: the grid is not uniform along z"):
        openfoam.check_uniform_mesh(d, case.shape, np.asarray(case.lengths))


def test_binary_output_reads_as_the_ascii_run(tmp_path, smoke):
    """The same serial run written ascii (12 digits) and binary: the binary time is converted
    by foamFormatConvert and read to the same snapshot, to the ascii file's precision."""
    cfg, case = smoke
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    snaps = {}
    for fmt in ("ascii", "binary"):
        c = config.validate({**cfg, "solver": {**cfg["solver"], "write_format": fmt, "tasks": 1}})
        tmpl = dpmfoam.write_case(case, c, p, tmp_path / f"t-{fmt}", x)
        runner.run_case(tmpl, tmp_path / fmt, tmp_path / f"{fmt}.log")
        snaps[fmt] = openfoam.read_snapshot(tmp_path / fmt, p.snapshot_times[-1])
    tdir = openfoam.nearest_time(tmp_path / "binary", p.snapshot_times[-1], 0.5 * p.dt)
    assert openfoam.is_binary(tdir / "U.air")
    assert openfoam.is_binary(tdir / "lagrangian" / "kinematicCloud" / "positions")
    a, b = snaps["ascii"], snaps["binary"]
    assert "foamFormatConvert" in b.source and b.n_particles == a.n_particles
    np.testing.assert_array_equal(a.ids, b.ids)
    np.testing.assert_allclose(b.x, a.x, rtol=0, atol=1e-9 * case.d_p)
    np.testing.assert_allclose(b.v, a.v, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.u_g, a.u_g, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.phi, a.phi, rtol=1e-9, atol=1e-12)
    # the drive is read from, and corrected in, a binary p file (its boundary entries are text)
    p_file = tdir / "p"
    assert openfoam.pressure_jump_in(p_file) == pytest.approx(dpmfoam.pressure_jump(case))
    openfoam.set_pressure_jump(p_file, -1.25)
    assert openfoam.pressure_jump_in(p_file) == -1.25 and openfoam.is_binary(p_file)
    again = openfoam.read_snapshot(tmp_path / "binary", p.snapshot_times[-1])  # still OpenFOAM's
    np.testing.assert_array_equal(again.u_g, b.u_g)
    # a truncated binary list is refused by name
    origid = tdir / "lagrangian" / "kinematicCloud" / "origId"
    origid.write_bytes(origid.read_bytes()[:-200])
    with pytest.raises(openfoam.FoamReadError, match="origId: binary list of 660 entries"):
        openfoam.read_binary_list(origid, 1, "label")


def test_an_odd_cell_count_splits_into_whole_planes_and_keeps_the_drive(tmp_path, smoke):
    """3 x 3 x 6 cells over 2 ranks: whole planes (1 + 2 along x or y), never a piece of the
    z-cyclic pair turned into processorCyclic patches (``method simple`` did that: it gives
    each rank the same number of cells, splitting the middle plane along z, and the fixedJump
    is lost on those faces); the run's reconstructed jump reads back whatever form
    reconstructPar wrote it in."""
    cfg, case = smoke
    cfg = config.validate(
        {**cfg, "backend": "mppic", "domain": {"size_dp": [9, 9, 18], "cell_dp": 3},
         "solver": {**cfg["solver"], "tasks": 2}}
    )  # fmt: skip
    case = config.cases(cfg)[0]
    p = plan.plan_case(case, cfg)
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
    tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", x, collisions=False)
    ranks = dpmfoam.decomposition(case.shape, 2)
    assert ranks[2] == 1 and sorted(ranks) == [1, 1, 2]
    cells = dpmfoam.cell_decomposition(case.shape, ranks).reshape(case.shape[::-1])
    assert np.ptp(cells, axis=0).max() == 0  # the same rank all along z
    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt", tasks=2)
    for proc in (tmp_path / "run").glob("processor*"):
        names = (proc / "constant" / "polyMesh" / "boundary").read_text()
        assert "throughz" not in names, names
    t = p.snapshot_times[-1]
    jump = openfoam.pressure_jump_in(openfoam.nearest_time(tmp_path / "run", t, p.dt) / "p")
    assert jump == pytest.approx(dpmfoam.pressure_jump(case), rel=1e-9)
    snap = openfoam.read_snapshot(tmp_path / "run", t)
    assert snap.u_g[..., 2].mean() > 0  # driven


def test_two_ranks_on_an_odd_cell_count_grow_no_band_at_the_jump_over_tau_p(tmp_path, smoke):
    """MPPICFoam, 50 um at <phi> = 0.1, 9 x 9 x 36 cells (27 x 27 x 108 d_p, 15,034
    particles) for 3 tau_p on one rank and on two (9 cells split 4/5): neither mean-phi
    profile is pinned to the jump patch (with ``method simple`` the two-rank run of a
    15-cell box lost the drive on part of the z-cyclic pair and its end layers fell from
    0.10 to 0.056 by 3 tau_p)."""
    from coarsedrag import structure

    cfg, _ = smoke
    base = {
        **cfg,
        "backend": "mppic",
        "cases": [{"d_p": 50e-6, "phi": 0.1}],
        "domain": {"size_dp": [27, 27, 108], "cell_dp": 3},
        "schedule": {"warmup_tau": 1, "snapshot_every_tau": 1, "snapshots": 2,
                     "baseline_snapshots": 0},
    }  # fmt: skip
    found = {}
    for tasks in (1, 2):
        c = config.validate({**base, "solver": {**cfg["solver"], "tasks": tasks}})
        case = config.cases(c)[0]
        p = plan.plan_case(case, c)
        x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=1)
        tmpl = dpmfoam.write_case(case, c, p, tmp_path / f"tmpl{tasks}", x, collisions=False)
        runner.run_case(tmpl, tmp_path / f"run{tasks}", tmp_path / f"log{tasks}", tasks=tasks)
        snap = openfoam.read_snapshot(tmp_path / f"run{tasks}", p.snapshot_times[-1])
        found[tasks] = structure.heterogeneity(snap)
    for tasks, h in found.items():
        assert not h["pinned_to_jump"], (tasks, h["end_layers_z"])
    # the same suspension on one rank and two: the same slip within a few per cent
    assert found[2]["slip_over_wen_yu"] == pytest.approx(found[1]["slip_over_wen_yu"], rel=0.05)
