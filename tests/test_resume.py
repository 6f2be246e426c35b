"""Kill the solver mid-run, run the workflow again: it resumes and loses nothing."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest

from coarsedrag import config, runner, snapshot

from .conftest import needs_openfoam

ROOT = config.ROOT
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
LONGER = (
    "schedule:\n  warmup_tau: 0.004\n  snapshot_every_tau: 0.004\n  snapshots: 4\n"
    "solver:\n  drive_correction: false\n"  # compared with an uninterrupted run (test_drive.py)
)
pytestmark = [needs_openfoam, pytest.mark.solver, pytest.mark.workflow]


def command(workdir: Path, *targets: str) -> list[str]:
    return [
        SNAKEMAKE,
        "-s",
        str(ROOT / "Snakefile"),
        "-d",
        str(workdir),
        "--configfile",
        str(ROOT / "config/scenes/smoke.yaml"),
        str(workdir / "longer.yaml"),
        "-c1",
        *targets,
    ]


def solver_processes(rundir: Path) -> list[psutil.Process]:
    found = []
    for p in psutil.process_iter(["name", "cwd"]):
        try:
            if p.info["name"] == "DPMFoam" and Path(p.info["cwd"] or "/") == rundir.resolve():
                found.append(p)
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
    return found


def written_times(rundir: Path) -> list[float]:
    """Times written by the (possibly decomposed) run."""
    where = rundir / "processor0" if (rundir / "processor0").is_dir() else rundir
    out = []
    for d in where.glob("[0-9]*"):
        try:
            out.append(float(d.name))
        except ValueError:
            pass
    return sorted(out)


ENV = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam")


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    """An uninterrupted run of the longer smoke case, in one chunk."""
    d = tmp_path_factory.mktemp("whole")
    (d / "longer.yaml").write_text(LONGER)
    r = subprocess.run(command(d, "snapshots"), env=ENV, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    return d


def assert_same_run(a_dir: Path, b_dir: Path) -> None:
    """Snapshots agree to the reproducibility of the solver itself: parallel DEM is not
    bitwise reproducible (~1e-4 d_p after a few steps) and a DPMFoam restart is not exact
    either (seen: the first fluid step after a restart differs by ~1 % rms in the gas, the
    particles by 1e-10 d_p; the difference decays), so the gas is compared in rms and
    through the domain-mean slip."""
    for k in ("001", "004"):
        a = snapshot.read(a_dir / f"results/smoke/snapshots/d75_phi0.100/{k}.h5")
        b = snapshot.read(b_dir / f"results/smoke/snapshots/d75_phi0.100/{k}.h5")
        assert a.n_particles == b.n_particles and a.time == pytest.approx(b.time)
        np.testing.assert_allclose(a.x, b.x, atol=2e-3 * a.d_p)
        rms = np.sqrt(((a.u_g - b.u_g) ** 2).mean() / (b.u_g**2).mean())
        assert rms < 0.02, (k, rms)
        slip_a, slip_b = a.mean_slip(), b.mean_slip()
        assert np.linalg.norm(slip_a - slip_b) < 1e-3 * np.linalg.norm(slip_b), (k, slip_a)


def test_restart_chunks_give_the_uninterrupted_run(tmp_path, whole):
    """A queue wall limit far below the run's cost splits it into one chunk per interval."""
    d = tmp_path / "chunked"
    d.mkdir()
    (d / "longer.yaml").write_text(LONGER + "cost:\n  max_runtime_h: 1.0e-9\n")
    r = subprocess.run(command(d, "snapshots"), env=ENV, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    sim = d / "results/smoke/simulate"
    chunks = sorted(
        sim.glob("d75_phi0.100.chunk*.json"), key=lambda p: int(p.stem.split("chunk")[1])
    )
    assert len(chunks) == 5  # 1 warm-up + 4 snapshot intervals
    ends = [json.loads(c.read_text())["end_time"] for c in chunks]
    assert ends == sorted(ends) and len(set(ends)) == 5
    final = json.loads((sim / "d75_phi0.100.json").read_text())
    assert final["complete"] and final["chunks"] == 5
    assert_same_run(d, whole)


def test_kill_and_resume_loses_and_duplicates_nothing(tmp_path, whole):
    env = ENV
    killed = tmp_path / "killed"
    for d in (killed,):
        d.mkdir()
        (d / "longer.yaml").write_text(LONGER)
    rundir = killed / "results" / "smoke" / "runs" / "d75_phi0.100"
    proc = subprocess.Popen(
        command(killed, "snapshots"),
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    victim = None
    while time.monotonic() < deadline and victim is None:
        if rundir.exists() and len(written_times(rundir)) >= 3:  # 0 and two written times
            victims = solver_processes(rundir)
            if victims:
                victim = victims[0]
                victim.send_signal(signal.SIGKILL)
        time.sleep(0.02)
    _, err = proc.communicate(timeout=120)
    assert victim is not None, "the solver finished before it could be killed"
    assert proc.returncode != 0 and "died" in err
    before = written_times(rundir)
    assert 3 <= len(before) < 6
    # run the workflow again: it resumes from the latest complete time
    again = subprocess.run(command(killed, "snapshots"), env=env, capture_output=True, text=True)
    assert again.returncode == 0, again.stderr[-2000:]
    after = written_times(rundir)
    reconstructed = sorted(float(d.name) for d in rundir.glob("[0-9]*"))
    assert np.allclose(reconstructed, after)
    assert after[: len(before) - 1] == before[: len(before) - 1]  # nothing lost
    assert len(after) == len(set(np.round(after, 12))) == 6  # 0 + 1 warm-up + 4, no duplicate
    # the per-step momentum series: the steps a killed run wrote past its latest complete
    # time are superseded by the resumed ones, so no step appears twice. One step can be
    # missing: the time the run resumed from, when the kill came after the solver wrote that
    # time's fields but before its function object wrote that step's gas momentum (the
    # resumed run starts after it). Nothing else may be missing.
    from coarsedrag.readers import openfoam

    series = openfoam.momentum_series(rundir)
    dt = json.loads((rundir / "coarsedrag.json").read_text())["dt"]
    steps = np.diff(series.t) / dt
    gaps = np.flatnonzero(np.abs(steps - 1.0) > 1e-6)
    assert len(gaps) <= 1, steps
    if len(gaps):
        assert steps[gaps[0]] == pytest.approx(2.0, rel=1e-6), steps
        missing = series.t[gaps[0]] + dt
        assert any(abs(missing - t) < 0.5 * dt for t in before), (missing, before)
    assert series.t[-1] == pytest.approx(after[-1])
    log = (killed / "results/smoke/logs/simulate/d75_phi0.100.chunk1.log").read_text()
    assert log.count("DPMFoam -parallel") == 2 or log.count("$ DPMFoam") == 2
    assert_same_run(killed, whole)


def test_a_solver_that_stops_advancing_is_stopped_and_named(tmp_path):
    """A stand-in process that prints two time steps and then hangs (as MPPICFoam did at
    100 % CPU when clumps formed at Courant 1.1): stopped after the stall limit, reported
    with the case directory, the time and the last Courant number."""
    import io

    script = tmp_path / "hang.py"
    script.write_text(
        "import sys, time\n"
        "for t in (0.1, 0.2):\n"
        "    print(f'Time = {t}'); print('Courant Number mean: 0.31 max: 1.1')\n"
        "    sys.stdout.flush()\n"
        "    time.sleep(0.05)\n"
        "time.sleep(120)\n"
    )
    log = io.StringIO()
    start = time.monotonic()
    with pytest.raises(
        runner.SolverFailed,
        match=r"stalled in .*t = 0\.2 s; last Courant number mean 0\.31, max 1\.1",
    ) as caught:
        runner._stream(
            [sys.executable, str(script)], tmp_path, log, 1.0, io.StringIO(), stall=(1.0, 5.0)
        )
    assert caught.value.kind == "stalled"
    assert time.monotonic() - start < 30
    assert "stopped a stalled solver" in log.getvalue()
    assert str(caught.value).endswith("shorten solver.cfl")  # Courant 1.1: the step's length


def test_a_stall_with_over_packed_parcels_says_so(tmp_path):
    """MPPICFoam without its collision surrogates stalled in the `clusters` box at Courant 0.5
    with a cell at solid fraction 0.81 (2026-12-24): the message names the packing, not the
    step."""
    import io

    script = tmp_path / "hang.py"
    script.write_text(
        "import sys, time\n"
        "for t, f in ((0.1, 0.55), (0.2, 0.814486984264)):\n"
        "    print(f'Time = {t}'); print('Courant Number mean: 0.16 max: 0.51')\n"
        "    print(f'    Max cell volume fraction        = {f}')\n"
        "    sys.stdout.flush()\n"
        "    time.sleep(0.05)\n"
        "time.sleep(120)\n"
    )
    with pytest.raises(runner.SolverFailed) as caught:
        runner._stream(
            [sys.executable, str(script)], tmp_path, io.StringIO(), 1.0, io.StringIO(),
            stall=(1.0, 5.0),
        )  # fmt: skip
    text = str(caught.value)
    assert "last Courant number mean 0.16, max 0.51; densest cell's solid fraction 0.814." in text
    assert "above random close packing (0.64) holds over-packed parcels" in text
    assert "without its isotropy model, solver.mppic.isotropy" in text
    assert "shorten solver.cfl" not in text


@pytest.mark.parametrize(
    ("code", "failed"), [("import os; os.abort()", True), ("raise SystemExit(3)", True),
                         ("import os, signal; os.kill(os.getpid(), signal.SIGTERM)", False)],
)  # fmt: skip
def test_a_solver_that_dies_of_itself_is_told_from_one_killed_from_outside(tmp_path, code, failed):
    """SIGABRT or an error exit is the solver's own failure (a tradeoff records it as the
    setting's result); SIGTERM (a time limit, Ctrl-C) is not: it stays a plain SolverError."""
    import io

    script = tmp_path / "die.py"
    script.write_text(f"print('Time = 0.1', flush=True)\n{code}\n")
    with pytest.raises(runner.SolverError, match="died in") as caught:
        runner._stream([sys.executable, str(script)], tmp_path, io.StringIO(), 1.0, io.StringIO())
    assert isinstance(caught.value, runner.SolverFailed) is failed


def test_the_largest_courant_number_printed_is_returned(tmp_path):
    import io

    script = tmp_path / "steps.py"
    script.write_text(
        "for t, co in ((0.1, 0.4), (0.2, 1.3), (0.3, 0.9)):\n"
        "    print(f'Courant Number mean: 0.2 max: {co}'); print(f'Time = {t}')\n"
    )
    got = runner._stream([sys.executable, str(script)], tmp_path, io.StringIO(), 0.3, io.StringIO())
    assert got == 1.3


@needs_openfoam
@pytest.mark.solver
def test_baseline_snapshots_are_written_across_a_chunk_that_ends_before_them(tmp_path):
    """The smoke case with 3 baseline snapshots every 3 steps (steps 3, 6, 9), a warm-up of
    10 steps and a snapshot interval of 2: a restart chunk ending at step 2 (before the
    baseline ends, and not one of its multiples) still writes its end, and the resumed run
    writes every baseline time, the warm-up's end and the snapshot, each once."""
    from .conftest import smoke_template

    schedule = {"warmup_tau": 0.05, "snapshot_every_tau": 0.01, "snapshots": 1}
    schedule |= {"baseline_snapshots": 3, "baseline_until_tau": 0.3}
    _, case, p, tmpl = smoke_template(tmp_path / "tmpl", tasks=1, schedule=schedule)
    assert (p.baseline_every, p.baseline_count, p.steps_per_snapshot) == (3, 3, 2)
    run, log = tmp_path / "run", tmp_path / "log.txt"
    first = runner.run_case(tmpl, run, log, until=2 * p.dt)
    assert any(abs(t - 2 * p.dt) < 0.5 * p.dt for t in first["written"]), first["written"]
    done = runner.run_case(tmpl, run, log)
    steps = sorted(round(t / p.dt) for t in done["written"])
    for wanted in [*p.baseline_steps, p.warmup_intervals * p.steps_per_snapshot, *p.snapshot_steps]:
        assert steps.count(wanted) == 1, (wanted, steps)
    from coarsedrag import stages

    cfg = config.load("smoke")
    cfg["schedule"] = schedule
    assert stages.baseline_keys(config.validate(cfg), case) == ["b01", "b02", "b03"]


def test_legs_of_the_adjustable_step_start_on_their_write_grid():
    """adjustableRunTime counts writes from the time a run starts at: a leg that would start
    off its grid (a chunk end inside the baseline, the last baseline time) first goes to the
    grid's next time. Baseline every 3, snapshots every 2, warm-up end 10, end 12."""
    assert runner._stops(0, 10, 12, [3, 6, 9]) == [9, 10, 12]  # the fixed step: unchanged
    assert runner._stops(0, 10, 12, [3, 6, 9], (3, 2)) == [9, 10, 12]
    assert runner._stops(2, 10, 12, [3, 6, 9], (3, 2)) == [3, 9, 10, 12]
    assert runner._stops(0, 0, 11, [3, 6, 9], (3, 2)) == [9, 10, 11]  # 10 -> 11: one write
    assert runner._stops(0, 0, 15, [3, 6, 9], (3, 2)) == [9, 10, 14, 15]  # the end off the grid
    assert runner._stops(12, 10, 12, [3, 6, 9], (3, 2)) == []


def test_restarts_for_the_cost_fall_on_every_kth_write_of_a_leg():
    """solver.restart_every: a restart at every k-th write inside the legs that write on the
    snapshot grid (interval 2 here) and start on it; a leg ending on a baseline time (3, 6, 9)
    is not split, and the legs' own ends stay. k = 0: unchanged."""
    assert runner._restarts(0, [9, 10, 30], 2, 3, [3, 6, 9]) == (
        [9, 10, 16, 22, 28, 30],
        {16, 22, 28},
    )
    assert runner._restarts(9, [10, 30], 2, 1, [3, 6, 9])[0] == [10, *range(12, 31, 2)]
    assert runner._restarts(0, [9, 10, 30], 2, 0, [3, 6, 9]) == ([9, 10, 30], set())
    assert runner._restarts(11, [16], 2, 2)[0] == [14, 16]  # a start off the grid: 10 + 4
    assert runner._restarts(16, [16.5], 2, 1)[0] == [16.5]  # shorter than one interval


@pytest.mark.parametrize(("scene", "steps"), [("clusters", 218), ("clusters-2l", 218),
                                              ("clusters-fr88", 338)])  # fmt: skip
def test_the_scenes_restart_every_legs_are_what_the_readme_says(scene, steps):
    """restart_every 200: every 2nd write at the plan's 109 steps per write, every write at
    clusters-fr88's 338 (README, Benchmarks "Restarts")."""
    from coarsedrag import config
    from coarsedrag.cases import plan

    cfg = config.validate(config.load(scene))
    per = plan.plan_case(config.cases(cfg)[0], cfg).steps_per_snapshot
    assert runner.restart_writes(cfg["solver"]["restart_every"], per) * per == steps
    assert runner.restart_writes(0, per) == 0 and runner.restart_writes(1, per) == 1


@needs_openfoam
@pytest.mark.solver
def test_restarts_for_the_cost_write_every_planned_time_and_leave_the_drive(tmp_path):
    """A run on two ranks restarted at every write (solver.restart_every = one write
    interval): every planned time is written once, the solver starts once per write, and
    the drive is measured only where the run stops anyway (the warm-up's end), never at a
    restart made for the cost."""
    from coarsedrag.readers import openfoam

    from .conftest import smoke_template

    schedule = {"warmup_tau": 0.03, "snapshot_every_tau": 0.01, "snapshots": 3}
    schedule |= {"baseline_snapshots": 0}
    _, case, p, tmpl = smoke_template(
        tmp_path / "tmpl", tasks=2, schedule=schedule, solver={"restart_every": 1}
    )
    run, log = tmp_path / "run", tmp_path / "log.txt"
    done = runner.run_case(tmpl, run, log, tasks=2)
    warm = p.warmup_intervals * p.steps_per_snapshot * p.dt
    wanted = sorted({*(k * p.steps_per_snapshot * p.dt for k in range(1, p.warmup_intervals)),
                     warm, *p.snapshot_times})  # fmt: skip
    written = [t for t in done["written"] if t > 0]
    np.testing.assert_allclose(written, wanted, rtol=1e-9)
    text = log.read_text()
    assert len(re.findall(r"(?m)^\$ .*DPMFoam -parallel$", text)) == len(wanted) > 4
    measured = [float(t) for t in re.findall(r"(?m)^drive at t = (\S+) s", text)]
    assert measured == [pytest.approx(warm, rel=1e-5)], measured
    snap = openfoam.read_snapshot(run, p.snapshot_times[-1])
    assert snap.n_particles == case.n_particles and np.isfinite(snap.u_g).all()


@needs_openfoam
@pytest.mark.solver
def test_a_decomposed_run_ahead_of_its_reconstruction_is_reconstructed_not_rerun(tmp_path):
    """A kill between the solver's last write and reconstructPar leaves the processor
    directories ahead of the case: the runner resumes from the processors' time, so a run
    already at its end only reconstructs (no solver start), and the time is there again."""
    import shutil

    from .conftest import smoke_template

    schedule = {"warmup_tau": 0.02, "snapshot_every_tau": 0.01, "snapshots": 2}
    schedule |= {"baseline_snapshots": 0}
    _, _, p, tmpl = smoke_template(tmp_path / "tmpl", tasks=2, schedule=schedule)
    run, log = tmp_path / "run", tmp_path / "log.txt"
    first = runner.run_case(tmpl, run, log, tasks=2)
    last = max(run.glob("[0-9]*"), key=lambda d: float(d.name))
    assert float(last.name) == pytest.approx(p.snapshot_times[-1])
    shutil.rmtree(last)  # as if killed before reconstructPar
    starts = len(re.findall(r"(?m)^\$ .*DPMFoam -parallel$", log.read_text()))
    again = runner.run_case(tmpl, run, log, tasks=2)
    assert len(re.findall(r"(?m)^\$ .*DPMFoam -parallel$", log.read_text())) == starts
    assert again["written"] == first["written"] and again["complete"]
    assert (run / last.name / "lagrangian").is_dir()


@needs_openfoam
@pytest.mark.solver
def test_the_adjustable_step_writes_every_planned_time_exactly(tmp_path):
    """solver.max_courant: OpenFOAM adjusts the step (never above the plan's) to hold the
    Courant number at the limit, and every planned time -- a chunk end inside the baseline,
    the baseline times (every 3 plan steps), the warm-up's end, the snapshots (every 2) --
    is written once, at its exact time, on two ranks. (Seen: maxCo 0.05 holds the printed
    maximum at 0.050-0.061 once the gas has started; the one step after the first restart
    prints 0.097, the Courant number of the plan's step before OpenFOAM shrinks it.)"""
    from coarsedrag.readers import openfoam

    from .conftest import smoke_template

    schedule = {"warmup_tau": 0.05, "snapshot_every_tau": 0.01, "snapshots": 2}
    schedule |= {"baseline_snapshots": 3, "baseline_until_tau": 0.3}
    _, case, p, tmpl = smoke_template(
        tmp_path / "tmpl", tasks=2, schedule=schedule, solver={"max_courant": 0.05}
    )
    assert (p.baseline_every, p.steps_per_snapshot) == (3, 2)
    run, log = tmp_path / "run", tmp_path / "log.txt"
    runner.run_case(tmpl, run, log, tasks=2, until=2 * p.dt)
    done = runner.run_case(tmpl, run, log, tasks=2)
    warm = p.warmup_intervals * p.steps_per_snapshot * p.dt
    wanted = sorted({2 * p.dt, *p.baseline_times, warm, *p.snapshot_times})
    written = [t for t in done["written"] if t > 0]
    assert len(written) == len(wanted), (written, wanted)
    np.testing.assert_allclose(written, wanted, rtol=1e-9)
    text = log.read_text()
    steps = [float(v) for v in re.findall(r"(?m)^deltaT = (\S+)", text)]
    courant = [float(v) for v in re.findall(r"(?m)^Courant Number mean: \S+ max: (\S+)", text)]
    assert max(steps) <= p.dt * (1 + 1e-9)
    assert len(steps) > 2 * round(p.snapshot_times[-1] / p.dt)  # the step was cut, often
    assert max(courant[4:]) < 0.05 * 1.3, courant
    assert done["courant_max"] == pytest.approx(max(courant))
    # the legs' per-step records hold every printed step of both invocations
    assert runner.run_courant_max(run) == pytest.approx(max(courant))
    snap = openfoam.read_snapshot(run, p.snapshot_times[-1])
    assert snap.n_particles == case.n_particles and np.isfinite(snap.u_g).all()


@needs_openfoam
@pytest.mark.solver
def test_sorted_restarts_read_every_parcel_in_cell_order(tmp_path):
    """solver.sort_parcels: at every solver start from a written time both ranks' clouds are
    rewritten in cell order (DPMFoam's collision records included) before the solver reads
    them, and the run goes on with every particle: the same identities, all times written."""
    from coarsedrag import cloud_order
    from coarsedrag.readers import openfoam

    from .conftest import smoke_template

    schedule = {"warmup_tau": 0.02, "snapshot_every_tau": 0.01, "snapshots": 2}
    schedule |= {"baseline_snapshots": 0}
    _, case, p, tmpl = smoke_template(
        tmp_path / "tmpl", tasks=2, schedule=schedule,
        solver={"restart_every": 1, "sort_parcels": True},
    )  # fmt: skip
    run, log = tmp_path / "run", tmp_path / "log.txt"
    done = runner.run_case(tmpl, run, log, tasks=2)
    text = log.read_text()
    assert "not reordered" not in text
    starts = len(re.findall(r"(?m)^\$ .*DPMFoam -parallel$", text))
    done_sorts = re.findall(r"(?m)^parcels of (\S+) put in cell order: (\d+) parcels", text)
    assert starts > 2 and len(done_sorts) == 2 * (starts - 1)  # both ranks, all but the first
    assert sum(int(n) for _, n in done_sorts[:2]) == case.n_particles
    # a restart time's clouds, as the solver read them, are in cell order on both ranks
    first_restart = Path(done_sorts[0][0]).parent.parent.name
    for rank in ("processor0", "processor1"):
        cloud = run / rank / first_restart / "lagrangian" / "kinematicCloud"
        cells = cloud_order.parcel_cells(cloud)
        assert np.all(np.diff(cells) >= 0)
    written = [t for t in done["written"] if t > 0]
    np.testing.assert_allclose(written[-len(p.snapshot_times) :], p.snapshot_times, rtol=1e-9)
    end = openfoam.read_snapshot(run, p.snapshot_times[-1])
    assert end.n_particles == case.n_particles and np.isfinite(end.u_g).all()
    first, last = (openfoam.read_cloud(openfoam.nearest_time(run, t, 1e-6 * p.dt))
                   for t in (written[0], written[-1]))  # fmt: skip
    assert first.ids.size == case.n_particles
    assert np.array_equal(np.sort(first.ids), np.sort(last.ids))


def test_a_resumed_run_reports_the_largest_courant_number_of_every_leg(tmp_path):
    """The run's summary (and so the case check's Courant warning) takes every leg's
    per-step record, not only this invocation's: an extended run met 1.13 in its first
    legs, run in an earlier invocation, and 0.95 after its resume."""
    steps = tmp_path / "postProcessing" / runner.STEPS
    head = "# Time  ExecutionTime [CPU-s]  ClockTime [s]  collision sub-cycles  Courant max\n"
    (steps / "0").mkdir(parents=True)
    # the first step printed none (nan): it must not swallow the maximum after it
    (steps / "0" / "steps.dat").write_text(
        head + "0.05 0.1 0 1 nan\n0.1 0.5 0 1 0.3\n0.2 0.9 1 1 1.13\n"
    )
    (steps / "0.347").mkdir()
    # a step that printed no Courant number (nan), and a line cut short by a kill
    (steps / "0.347" / "steps.dat").write_text(head + "0.35 1.0 1 1 0.9\n0.36 1.2 2 1 nan\n0.37 1")
    assert runner.run_courant_max(tmp_path, [0.95]) == pytest.approx(1.13)
    assert runner.run_courant_max(tmp_path) == pytest.approx(1.13)
    assert runner.run_courant_max(tmp_path / "elsewhere", [0.95]) == pytest.approx(0.95)
    assert runner.run_courant_max(tmp_path / "elsewhere") is None
