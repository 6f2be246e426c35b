"""Faults: writes killed midway, a full or read-only disk, two workflow runs on one results/,
a workflow killed mid-stage and rerun. Nothing partial is ever accepted, nothing already
computed is lost, and the errors name the file."""

from __future__ import annotations

import errno
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import psutil
import pytest

from coarsedrag import atomic, config, snapshot, stages

from .conftest import needs_openfoam, random_snapshot

ROOT = config.ROOT
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
WRITER = """
import sys
from coarsedrag import snapshot
from tests.conftest import random_snapshot
snap = random_snapshot(seed=3, shape=(40, 40, 80), n=1_500_000, d_p=1e-4)
print("ready", flush=True)
snapshot.write(sys.argv[1], snap)
"""


def _kill_tree(proc: subprocess.Popen) -> None:
    try:
        parent = psutil.Process(proc.pid)
    except psutil.NoSuchProcess:
        return
    for p in [*parent.children(recursive=True), parent]:
        try:
            p.send_signal(signal.SIGKILL)
        except psutil.NoSuchProcess:
            pass
    proc.wait(timeout=30)


def test_a_snapshot_write_killed_midway_is_never_accepted(tmp_path):
    target = tmp_path / "s.h5"
    outcomes = []
    for delay in (0.3, 0.8, 1.5):
        proc = subprocess.Popen(
            [sys.executable, "-c", WRITER, str(target)],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(delay)
        _kill_tree(proc)
        outcomes.append(target.exists())
        if target.exists():  # the kill came after the rename: then the file is whole
            snapshot.read(target)
            target.unlink()
    assert not all(outcomes), "every kill came too late to test anything"
    # a rerun writes the same content as an uninterrupted write
    subprocess.run([sys.executable, "-c", WRITER, str(target)], cwd=ROOT, check=True)
    a = snapshot.read(target)
    b = random_snapshot(seed=3, shape=(40, 40, 80), n=1_500_000, d_p=1e-4)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u_g, b.u_g)


def test_output_errors_name_the_file_and_keep_the_old_result(tmp_path, monkeypatch):
    out = tmp_path / "table.parquet"
    stages._write_table(pd.DataFrame({"a": [1.0]}), out)
    before = out.read_bytes()

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    import pyarrow.parquet as pq

    monkeypatch.setattr(pq, "write_table", full)  # the writer stages._write_table calls
    with pytest.raises(atomic.OutputError, match=r"table.parquet: no space left on the device"):
        stages._write_table(pd.DataFrame({"a": [2.0]}), out)
    assert out.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["table.parquet"]  # no temporary left

    # a writer that turns the full disk into another error while handling it (matplotlib's
    # PDF backend: AttributeError 'Stream' object has no attribute 'pos')
    def pdf_backend(path):
        try:
            raise OSError(errno.ENOSPC, "No space left on device")
        except OSError:
            raise AttributeError("'Stream' object has no attribute 'pos'") from None

    with pytest.raises(atomic.OutputError, match=r"fig.pdf: no space left on the device"):
        with atomic.output(tmp_path / "fig.pdf") as tmp:
            pdf_backend(tmp)
    with pytest.raises(ValueError, match="not about the disk"):  # other errors pass unchanged
        with atomic.output(tmp_path / "fig.pdf"):
            raise ValueError("not about the disk")
    assert not (tmp_path / "fig.pdf").exists()
    blocker = tmp_path / "results"
    blocker.write_text("a file where a directory should be")
    with pytest.raises(atomic.OutputError, match="results/x.json: .*not a directory"):
        atomic.write_json(blocker / "x.json", {})


@pytest.fixture
def tiny_mount(tmp_path):
    """A 4 MB tmpfs (root only; skipped where mounting is not allowed)."""
    where = tmp_path / "tiny"
    where.mkdir()
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(where)], capture_output=True
    )
    if r.returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    yield where
    subprocess.run(["umount", "-l", str(where)], check=False)


FULL_DISK = """
import sys
from pathlib import Path
from coarsedrag import atomic, snapshot
from tests.conftest import random_snapshot
where, step = Path(sys.argv[1]), sys.argv[2]
try:
    if step == "keep":
        snapshot.write(where / "keep.h5", random_snapshot(n=50))
    elif step == "big":
        snapshot.write(where / "big.h5", random_snapshot(n=200_000))
    else:
        snapshot.write(where / "keep.h5", random_snapshot(n=50))
except atomic.OutputError as err:
    print("OutputError:", err)
    sys.exit(3)
print("written")
"""


def _write_on(where: Path, step: str) -> subprocess.CompletedProcess:
    """Each write in its own process, as each workflow job is (a write that fails on a full
    disk leaves the HDF5 library's state unusable for the rest of that process)."""
    return subprocess.run(
        [sys.executable, "-c", FULL_DISK, str(where), step],
        cwd=ROOT, capture_output=True, text=True,
    )  # fmt: skip


def test_a_full_and_a_read_only_disk_are_reported_clearly(tiny_mount):
    assert _write_on(tiny_mount, "keep").returncode == 0
    full = _write_on(tiny_mount, "big")
    assert full.returncode == 3, full.stderr[-1000:]
    assert "big.h5: no space left on the device" in full.stdout
    assert "nothing was overwritten" in full.stdout
    assert not (tiny_mount / "big.h5").exists()
    assert snapshot.read(tiny_mount / "keep.h5").n_particles == 50  # untouched
    subprocess.run(["mount", "-o", "remount,ro", str(tiny_mount)], check=True)
    ro = _write_on(tiny_mount, "again")
    assert ro.returncode == 3 and "keep.h5: the file system is read-only" in ro.stdout
    assert snapshot.read(tiny_mount / "keep.h5").n_particles == 50


def _smoke(workdir: Path, *targets: str) -> list[str]:
    return [
        SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "-d", str(workdir), "--configfile",
        str(ROOT / "config/scenes/smoke.yaml"), "-c1", "--rerun-incomplete", *targets,
    ]  # fmt: skip


@needs_openfoam
@pytest.mark.solver
@pytest.mark.workflow
def test_workflow_faults(tmp_path):
    """Two runs on one results/ (the second is refused by Snakemake's lock); a run killed
    mid-stage and rerun gives exactly the uninterrupted results; a full disk under the
    figures is reported by name."""
    env = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam")
    first = subprocess.Popen(
        _smoke(tmp_path, "corrections"), env=env, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip
    time.sleep(3)
    second = subprocess.run(_smoke(tmp_path, "corrections"), env=env, capture_output=True,
                            text=True)  # fmt: skip
    assert second.returncode != 0 and "cannot be locked" in second.stderr
    # kill the first run as soon as post-processing is under way
    snaps = tmp_path / "results/smoke/snapshots/d75_phi0.100"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not list(snaps.glob("*.h5")):
        time.sleep(0.05)
    _kill_tree(first)
    # a killed Snakemake leaves its lock; it says so and how to remove it (--unlock)
    locked = subprocess.run(_smoke(tmp_path, "corrections"), env=env, capture_output=True,
                            text=True)  # fmt: skip
    assert locked.returncode != 0 and "--unlock" in locked.stderr
    subprocess.run([*_smoke(tmp_path, "corrections"), "--unlock"], env=env, check=True,
                   capture_output=True)  # fmt: skip
    again = subprocess.run(_smoke(tmp_path, "corrections"), env=env, capture_output=True,
                           text=True)  # fmt: skip
    assert again.returncode == 0, again.stderr[-2000:]
    cfg = config.validate(config.load("smoke"))
    for k in ("001", "002"):
        s = tmp_path / f"results/smoke/snapshots/d75_phi0.100/{k}.h5"
        snapshot.read(s)  # whole and valid
        got = pd.read_parquet(tmp_path / f"results/smoke/corrections/d75_phi0.100/{k}.parquet")
        want = stages.filter_snapshot(s, cfg, tmp_path / f"direct-{k}.parquet")
        pd.testing.assert_frame_equal(got, want)
    # a full disk where the figures go
    figures = tmp_path / "results/smoke/figures"
    figures.mkdir(parents=True, exist_ok=True)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", str(figures)],
                      capture_output=True).returncode != 0:  # fmt: skip
        pytest.skip("the kill-and-unlock part passed; its full-disk part needs a tmpfs mount, "
                    "which this machine does not allow")  # fmt: skip
    try:
        full = subprocess.run(_smoke(tmp_path, "figures"), env=env, capture_output=True,
                              text=True)  # fmt: skip
        text = full.stderr + "".join(
            p.read_text() for p in (tmp_path / "results/smoke/logs").rglob("*.log")
        )
        assert full.returncode != 0
        assert "figures/" in text and "no space left on the device" in text
    finally:
        subprocess.run(["umount", "-l", str(figures)], check=False)
    shutil.rmtree(tmp_path / "results", ignore_errors=True)
