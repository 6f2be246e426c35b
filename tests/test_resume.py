"""Kill the solver mid-run, run the workflow again: it resumes and loses nothing."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil
import pytest

from coarsedrag import config, snapshot

from .conftest import needs_openfoam

ROOT = config.ROOT
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
LONGER = "schedule:\n  warmup_tau: 0.004\n  snapshot_every_tau: 0.004\n  snapshots: 8\n"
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


def test_kill_and_resume_loses_and_duplicates_nothing(tmp_path):
    env = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam")
    killed, whole = tmp_path / "killed", tmp_path / "whole"
    for d in (killed, whole):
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
        if rundir.exists() and len(written_times(rundir)) >= 4:  # 0 and three written times
            victims = solver_processes(rundir)
            if victims:
                victim = victims[0]
                victim.send_signal(signal.SIGKILL)
        time.sleep(0.02)
    _, err = proc.communicate(timeout=120)
    assert victim is not None, "the solver finished before it could be killed"
    assert proc.returncode != 0 and "died" in err
    before = written_times(rundir)
    assert 4 <= len(before) < 10
    # run the workflow again: it resumes from the latest complete time
    again = subprocess.run(command(killed, "snapshots"), env=env, capture_output=True, text=True)
    assert again.returncode == 0, again.stderr[-2000:]
    after = written_times(rundir)
    reconstructed = sorted(float(d.name) for d in rundir.glob("[0-9]*"))
    assert np.allclose(reconstructed, after)
    assert after[: len(before) - 1] == before[: len(before) - 1]  # nothing lost
    assert len(after) == len(set(np.round(after, 12))) == 10  # 0 + 1 warm-up + 8, no duplicate
    log = (killed / "results/smoke/logs/simulate/d75_phi0.100.log").read_text()
    assert log.count("DPMFoam -parallel") == 2 or log.count("$ DPMFoam") == 2
    # the resumed run agrees with an uninterrupted one to the reproducibility of the solver
    # itself (parallel DEM is not bitwise reproducible: ~1e-4 d_p after a few steps)
    whole_run = subprocess.run(command(whole, "snapshots"), env=env, capture_output=True, text=True)
    assert whole_run.returncode == 0, whole_run.stderr[-2000:]
    for k in ("001", "008"):
        a = snapshot.read(killed / f"results/smoke/snapshots/d75_phi0.100/{k}.h5")
        b = snapshot.read(whole / f"results/smoke/snapshots/d75_phi0.100/{k}.h5")
        assert a.n_particles == b.n_particles and a.time == pytest.approx(b.time)
        np.testing.assert_allclose(a.x, b.x, atol=2e-3 * a.d_p)
        np.testing.assert_allclose(a.u_g, b.u_g, rtol=1e-3, atol=1e-4)
