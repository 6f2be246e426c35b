"""Running a generated OpenFOAM case: resume, progress, clear failure.

The run directory lives outside Snakemake's declared outputs (Snakemake deletes
outputs before a rerun), so an interrupted run resumes from its latest complete
time: ``startFrom latestTime``. A time directory left half-written by a kill is
moved aside to ``incomplete/`` (never deleted) before the restart.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

from . import atomic, cloud_order, drive
from .readers import openfoam

TIME_LINE = re.compile(r"^Time = ([0-9.eE+-]+)\s*$")
MOMENTUM_LINE = re.compile(r"^\s*Linear momentum\s*=\s*\(([^)]*)\)")
COURANT_LINE = re.compile(r"^Courant Number mean:\s*(\S+)\s+max:\s*(\S+)")
# MPPICFoam's cloud summary, each step: the densest cell's solid fraction
PACKING_LINE = re.compile(r"^\s*Max cell volume fraction\s*=\s*(\S+)")
# random close packing of monodisperse spheres: a cell above it holds over-packed parcels
CLOSE_PACKING = 0.64
EXEC_LINE = re.compile(r"^ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s")
SUBCYCLE_LINE = re.compile(r"^\s*(\d+) move-collide subCycles")
STEPS = "coarsedrag.steps"  # postProcessing/<this>/<start>/steps.dat: the per-step record
# A solver that prints no new time step for max(STALL_MIN_S, STALL_STEPS x its slowest step
# so far) is stalled (seen: MPPICFoam at 100 % CPU, no step for 12 minutes, as clumps formed
# at a Courant number of 1.1) and is stopped; writes of big clouds take many steps' time.
STALL_MIN_S = 600.0
STALL_STEPS = 100.0


class SolverError(RuntimeError):
    pass


class SolverFailed(SolverError):
    """The solver itself stalled or died (not an external kill, not a set-up error): what a
    setting can cause, so a tradeoff records it as that setting's result. ``kind``:
    ``"stalled"`` or ``"died"``."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


# exits that mean the solver was killed from outside (Ctrl-C, SIGTERM from Slurm's time
# limit or the stall watch's caller, SIGKILL from the OOM killer), directly or via mpirun
_KILLED = {-signal.SIGINT, -signal.SIGTERM, -signal.SIGKILL, 130, 137, 143}


class _StallWatch:
    """Stops ``proc`` when no new time step has come for the stall limit (a thread)."""

    def __init__(self, proc: subprocess.Popen, min_s: float, steps: float) -> None:
        import threading

        self.proc, self.min_s, self.steps = proc, min_s, steps
        self.last: float | None = None
        self.slowest = 0.0
        self.stalled_for: float | None = None
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True)
        self._thread.start()

    @property
    def limit(self) -> float:
        return max(self.min_s, self.steps * self.slowest)

    def step(self) -> None:
        now = time.monotonic()
        if self.last is not None:
            self.slowest = max(self.slowest, now - self.last)
        self.last = now

    def _watch(self) -> None:
        while not self._done.wait(min(5.0, self.min_s / 4)):
            if self.last is None or self.proc.poll() is not None:
                continue
            idle = time.monotonic() - self.last
            if idle > self.limit:
                self.stalled_for = idle
                self.proc.terminate()  # mpirun forwards it to the ranks
                if not self._done.wait(10.0) and self.proc.poll() is None:
                    self.proc.kill()
                return

    def stop(self) -> None:
        self._done.set()
        self._thread.join(timeout=15.0)


def foam_env() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    return env


def _run(cmd: Sequence[str], cwd: Path, log: TextIO) -> None:
    log.write(f"$ {' '.join(cmd)}\n")
    log.flush()
    proc = subprocess.run(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, env=foam_env())
    if proc.returncode != 0:
        raise SolverError(f"{cmd[0]} failed in {cwd} (exit {proc.returncode}); see the log")


FOOTER = b"// ************************************************************************* //"
FIELDS = ("U.air", "p", "alpha.air", "phi.air")
CFDEM_FIELDS = ("U", "p", "voidfraction")


def _file_complete(path: Path) -> bool:
    """OpenFOAM ends every file it writes with a footer line: a file without one was cut."""
    try:
        with open(path, "rb") as fh:
            fh.seek(max(0, path.stat().st_size - 200))
            return FOOTER in fh.read()
    except OSError:
        return False


def time_complete(tdir: Path, fields: Sequence[str] = FIELDS) -> bool:
    """All fields and cloud files of a written time are there and whole."""
    if not all(_file_complete(tdir / name) for name in fields):
        return False
    cloud = tdir / "lagrangian" / openfoam.CLOUD
    return all(_file_complete(f) for f in cloud.glob("*")) if cloud.is_dir() else True


def _set_aside(tdir: Path, rundir: Path, log: TextIO) -> None:
    aside = rundir / "incomplete" / tdir.relative_to(rundir)
    aside.parent.mkdir(parents=True, exist_ok=True)
    if aside.exists():
        shutil.rmtree(aside)
    shutil.move(str(tdir), str(aside))
    log.write(f"moved incomplete time {tdir.relative_to(rundir)} to {aside}\n")


def drop_incomplete_times(rundir: Path, log: TextIO, fields: Sequence[str] = FIELDS) -> None:
    """Set aside (never delete) written times that a kill left incomplete: in the case, and
    in the processor directories every time not complete on *all* ranks."""
    for t, tdir in reversed(openfoam.time_directories(rundir)):
        if t == 0.0 or time_complete(tdir, fields):
            break
        _set_aside(tdir, rundir, log)
    procs = sorted(rundir.glob("processor*"))
    if not procs:
        return
    per_rank = [{t: d for t, d in openfoam.time_directories(p)} for p in procs]
    common = set.intersection(*(set(r) for r in per_rank))
    good = {t for t in common if t == 0.0 or all(time_complete(r[t], fields) for r in per_rank)}
    latest = max(good) if good else 0.0
    for ranks in per_rank:
        for t, d in ranks.items():
            if t > latest:
                _set_aside(d, rundir, log)


# what a longer (or shorter) schedule changes in a case's metadata: a run directory that
# differs from its template only in these resumes under the new schedule (``_reschedule``)
SCHEDULE_KEYS = frozenset({"snapshot_times", "snapshot_steps", "warmup_end", "plan"})

# how the runner runs a case, not what it computes: a run directory made under another value
# resumes under the template's
RUNNER_KEYS = frozenset({"restart_every", "sort_parcels"})


# written by the runner (end time, write interval) or only the initial condition
RUNNER_OWNED = frozenset({"system/controlDict", "constant/kinematicCloudPositions"})


def setup_files_differ(template: Path, rundir: Path) -> list[str]:
    """The template's constant/ and system/ files whose content differs from the run
    directory's (or that it lacks), but for those the runner owns (``RUNNER_OWNED``)."""
    out = []
    for sub in ("constant", "system"):
        for f in sorted((template / sub).rglob("*")) if (template / sub).is_dir() else []:
            name = str(f.relative_to(template))
            if not f.is_file() or name in RUNNER_OWNED:
                continue
            mine = rundir / name
            if not mine.is_file() or mine.read_bytes() != f.read_bytes():
                out.append(name)
    return out


def _reschedule(old: dict, new: dict, foam: Path, log: TextIO) -> None:
    """Accept a new schedule for a run directory (more snapshots, a longer warm-up): every
    snapshot time of the new schedule that the run has already passed must be among its
    written times (it cannot be written afterwards); the old metadata is kept beside."""
    written = [t for t, _ in openfoam.time_directories(foam)]
    if (foam / "processor0").is_dir():  # a decomposed run may be ahead of its reconstruction
        written = sorted(
            {*written, *(t for t, _ in openfoam.time_directories(foam / "processor0"))}
        )
    latest, dt = written[-1], float(new["dt"])
    passed = [t for t in new["snapshot_times"] if t < latest - 0.5 * dt]
    lost = [t for t in passed if not any(abs(t - w) <= 0.5 * dt for w in written)]
    rundir = foam.parent if foam.name == "CFD" else foam
    if lost:
        raise SolverError(
            f"{rundir}: the new schedule puts snapshots at t = "
            f"{', '.join(f'{t:.6g}' for t in lost)} s, which the run (now at "
            f"t = {latest:.6g} s) passed without writing; "
            "refusing to resume under it. Keep the old schedule, or move the run directory "
            "away to start afresh."
        )
    k = 1
    while (rundir / f"coarsedrag.json.{k}").exists():
        k += 1
    shutil.copy2(rundir / "coarsedrag.json", rundir / f"coarsedrag.json.{k}")
    atomic.write_json(rundir / "coarsedrag.json", new)  # a kill leaves the old or the new
    same = all(old.get(key) == new.get(key) for key in SCHEDULE_KEYS - {"plan"})
    what = (
        "the plan's description changed (the schedule did not)"
        if same
        else f"schedule changed: snapshots {len(old['snapshot_times'])} -> "
        f"{len(new['snapshot_times'])}, end {old['snapshot_times'][-1]:.6g} -> "
        f"{new['snapshot_times'][-1]:.6g} s"
    )
    log.write(
        f"{what}; resuming from t = {latest:.6g} s (old metadata kept as coarsedrag.json.{k})\n"
    )


def prepare(template: Path, rundir: Path, log: TextIO, mesh: bool = True) -> dict[str, object]:
    """Copy the template into ``rundir`` (first run) or check it matches (resume)."""
    meta = json.loads((template / "coarsedrag.json").read_text())
    if rundir.exists():
        old = json.loads((rundir / "coarsedrag.json").read_text())
        # a key one side lacks counts as null: a setting added later with a null default
        # (solver.max_courant) does not make an older run directory a different set-up
        differ = sorted(
            k for k in (old.keys() | meta.keys()) - RUNNER_KEYS if old.get(k) != meta.get(k)
        )
        # the physics a run uses lives in its dictionaries too (collision steps, particle
        # stress, decomposition): any of the template's that differs is a different set-up
        differ += setup_files_differ(template, rundir) if mesh else []
        if differ and set(differ) <= SCHEDULE_KEYS:
            drop_incomplete_times(
                rundir if mesh else rundir / "CFD", log, FIELDS if mesh else CFDEM_FIELDS
            )
            _reschedule(old, meta, rundir if mesh else rundir / "CFD", log)
            differ = []
        if differ:
            raise SolverError(
                f"{rundir} holds a run of a different case set-up than {template} (differing: "
                f"{', '.join(differ)}); refusing to overwrite it. Move it away (or delete it) "
                "to start afresh."
            )
        if mesh:
            drop_incomplete_times(rundir, log)
        else:  # cfdem: the OpenFOAM side lives in CFD/
            drop_incomplete_times(rundir / "CFD", log, CFDEM_FIELDS)
    else:
        shutil.copytree(template, rundir)
        if mesh:
            _run(["blockMesh"], rundir, log)
    return dict(meta)


def _series_file(rundir: Path, start: float) -> Path:
    """Where the cloud momentum of a run started at ``start`` goes: next to the gas
    function object's output, in OpenFOAM's postProcessing/<name>/<start time>/ layout."""
    d = rundir / "postProcessing" / drive.CLOUD_MOMENTUM / f"{start:.12g}"
    d.mkdir(parents=True, exist_ok=True)
    return d / "momentum.dat"


def _steps_file(rundir: Path, start: float) -> Path:
    """Where the per-step record of a run started at ``start`` goes (beside the momentum
    series): it outlives the workflow's logs, which Snakemake replaces when a job reruns."""
    d = rundir / "postProcessing" / STEPS / f"{start:.12g}"
    d.mkdir(parents=True, exist_ok=True)
    return d / "steps.dat"


def run_courant_max(rundir: Path, seen: Sequence[float] = ()) -> float | None:
    """The largest Courant number the solver printed over the whole run: this invocation's
    (``seen``) and every leg's per-step record (``postProcessing/coarsedrag.steps``), so that
    a run resumed, extended or rerun in chunks still reports what its earlier legs met
    (None: none printed)."""
    values = [float(c) for c in seen]
    for f in sorted((rundir / "postProcessing" / STEPS).glob("*/steps.dat")):
        for line in f.read_text(errors="replace").splitlines():
            fields = line.split()
            if len(fields) != 5 or line.startswith("#"):
                continue  # the header, or a line cut short by a kill
            try:
                co = float(fields[4])
            except ValueError:
                continue
            if math.isfinite(co):
                values.append(co)
    return max(values) if values else None


def _stream(
    cmd: Sequence[str],
    cwd: Path,
    log: TextIO,
    end_time: float,
    progress: TextIO,
    series: Path | None = None,
    since: tuple[float, float] | None = None,
    stall: tuple[float, float] = (STALL_MIN_S, STALL_STEPS),
    steps: Path | None = None,
) -> float | None:
    """Run ``cmd``, copying its output to ``log``, reporting progress, and (``series``)
    keeping the cloud's per-step "Linear momentum" as rows ``t px py pz``. ``since``
    (simulated time, monotonic clock) is where the ETA counts from when one chunk runs in
    several legs (the warm-up stop); else from this command's first step. A solver that
    stops advancing (``stall``: at least seconds, times its slowest step) is stopped and
    reported with its time and last Courant number; what it wrote stays. Returns the
    largest Courant number the solver printed (None: none printed)."""
    log.write(f"$ {' '.join(cmd)}\n")
    log.flush()
    t0, start = since if since is not None else (None, time.monotonic())
    t: float | None = None
    courant = "not printed"
    courant_max: float | None = None
    last_report = 0.0
    rows = open(series, "a", buffering=1) if series is not None else None
    if rows is not None and rows.tell() == 0:
        rows.write("# Time  cloud linear momentum (x y z) [kg m/s]\n")
    record = open(steps, "a", buffering=1) if steps is not None else None
    if record is not None and record.tell() == 0:
        record.write(
            "# Time  ExecutionTime [CPU-s]  ClockTime [s]  collision sub-cycles  Courant max\n"
        )
    subcycles, co_max = 1, float("nan")
    packed: float | None = None  # the densest cell's solid fraction MPPICFoam last printed
    with subprocess.Popen(
        cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=foam_env(), text=True
    ) as proc:
        assert proc.stdout is not None
        watch = _StallWatch(proc, *stall)
        for line in proc.stdout:
            log.write(line)
            if record is not None and t is not None:
                ex = EXEC_LINE.match(line)
                if ex:
                    record.write(f"{t!r} {ex.group(1)} {ex.group(2)} {subcycles} {co_max!r}\n")
                    subcycles = 1
                    continue
                sc = SUBCYCLE_LINE.match(line)
                if sc:
                    subcycles = int(sc.group(1))
                    continue
            if rows is not None and t is not None:
                mom = MOMENTUM_LINE.match(line)
                if mom:
                    rows.write(f"{t!r} {mom.group(1)}\n")
                    continue
            pk = PACKING_LINE.match(line)
            if pk:
                try:
                    packed = float(pk.group(1))
                except ValueError:
                    pass
                continue
            co = COURANT_LINE.match(line)
            if co:
                courant = f"mean {co.group(1)}, max {co.group(2)}"
                try:
                    co_max = float(co.group(2))
                    courant_max = max(courant_max or 0.0, co_max)
                except ValueError:
                    pass
                continue
            m = TIME_LINE.match(line)
            if not m:
                continue
            watch.step()
            t = float(m.group(1))
            t0 = t if t0 is None else t0
            now = time.monotonic()
            if now - last_report > 10.0 or t >= end_time * (1 - 1e-9):
                last_report = now
                frac = (t - t0) / max(end_time - t0, 1e-300)
                left = max(0.0, (now - start) * (1 - frac) / frac) if frac > 0 else None
                eta = f"{left:.0f} s" if left is not None else "unknown yet"
                progress.write(
                    f"[{cmd[-1] if cmd[-1] != '-parallel' else cmd[-2]}] simulated "
                    f"{t:.5g} / {end_time:.5g} s ({100 * t / end_time:.1f} %), ETA {eta}\n"
                )
                progress.flush()
        proc.wait()
        watch.stop()
    if rows is not None:
        rows.close()
    if record is not None:
        record.close()
    if watch.stalled_for is not None:
        log.write(f"coarsedrag: stopped a stalled solver after {watch.stalled_for:.0f} s\n")
        log.flush()
        raise SolverFailed(
            "stalled",
            f"{cmd[0]} stalled in {cwd}: no new time step for {watch.stalled_for:.0f} s "
            f"(limit {watch.limit:.0f} s: {stall[1]:g} x its slowest step, at least "
            f"{stall[0]:g} s) after t = {t} s; last Courant number {courant}"
            + ("" if packed is None else f"; densest cell's solid fraction {packed:.3g}")
            + ". Stopped; the written times are kept. "
            + _stall_advice(co_max, packed),
        )
    if proc.returncode != 0:
        message = (
            f"{cmd[0]} died in {cwd} (exit {proc.returncode}); the run directory is kept, "
            "rerun the workflow to resume from the latest complete time"
        )
        if proc.returncode in _KILLED:  # killed from outside: not the solver's doing
            raise SolverError(message)
        raise SolverFailed("died", message)
    return courant_max


def _stall_advice(courant_max: float, packed: float | None) -> str:
    """What a stall's last printed state points to: parcels packed beyond random close
    packing (MPPICFoam without its stochastic isotropy, with or without the damping, in the
    `clusters` boxes), or a step too long for the flow (a Courant number near 1)."""
    if packed is not None and packed > CLOSE_PACKING:
        return (
            f"A cell above random close packing ({CLOSE_PACKING:g}) holds over-packed "
            "parcels: the particle-phase models did not keep them apart (MP-PIC without its "
            "isotropy model, solver.mppic.isotropy, or with a weak packing stress: "
            "solver.mppic)"
        )
    from . import checks

    if courant_max >= 0.8 * checks.COURANT_LIMIT:  # near the scheme's limit, or above it
        return (
            "A Courant number near or above 1 means the step is too long for the flow "
            "(clusters raise the slip): shorten solver.cfl"
        )
    return (
        "Neither the Courant number nor the packing points to a cause; the solver's log "
        "holds its last step"
    )


def _set_entry(control: Path, key: str, value: str) -> None:
    text = control.read_text()
    new, n = re.subn(rf"(?m)^{key}\s+[^;]+;", f"{key:<16}{value};", text)
    if n != 1:
        raise SolverError(f"{control}: no single {key} entry to set")
    if new != text:
        control.write_text(new)


def _set_end_time(control: Path, end_time: float) -> None:
    """Point the run's controlDict at ``end_time`` (one restart chunk, or the whole run)."""
    _set_entry(control, "endTime", repr(end_time))


def _set_write_interval(control: Path, steps: int) -> None:
    """Write every ``steps`` steps (OpenFOAM counts them from the run's first step, also
    across restarts, so the snapshot steps stay multiples of the snapshot interval)."""
    _set_entry(control, "writeInterval", str(int(steps)))


def _run_cfdem(
    rundir: Path, log: TextIO, end_time: float, tasks: int, mpi: str, progress: TextIO
) -> None:
    """The case's own Allrun (mesh, LIGGGHTS packing, decompose, cfdemSolverPimple)."""
    missing = [
        exe for exe in ("cfdemSolverPimple", "liggghts", "blockMesh") if shutil.which(exe) is None
    ]
    if missing:
        raise SolverError(
            f"{rundir}: the cfdem backend needs {', '.join(missing)} on PATH. CFDEMcoupling "
            "is a cluster install: run with --profile profiles/slurm and the site's modules "
            "or container (profiles/slurm/README.md); nothing was changed in the run directory"
        )
    launcher = f"{mpi} -n {tasks}" if mpi.endswith("srun") else f"{mpi} -np {tasks}"
    env_cmd = ["env", f"COARSEDRAG_MPI={launcher}", "bash", "Allrun"]
    _stream(env_cmd, rundir, log, end_time, progress)


def solids_weight(meta: dict[str, object]) -> float:
    """The weight a case's drag carries at steady state [N] (``physics.gas_buoyant_weight``)."""
    from .physics import gas_buoyant_weight

    mat = meta["material"]
    assert isinstance(mat, dict)
    return gas_buoyant_weight(
        float(meta["n_particles"]),  # type: ignore[arg-type]
        float(meta["d_p"]),  # type: ignore[arg-type]
        float(mat["rho_p"]),
        float(mat["rho_g"]),
        float(mat["gravity"]),
    )


def mixture_rate(
    rundir: Path,
    meta: dict[str, object] | None = None,
    warmup_fraction: float = 1.0,
    series: openfoam.MomentumSeries | None = None,
) -> drive.Rate | None:
    """The mixture-momentum rate (/ solids' buoyant weight) over the run's steady window:
    after ``warmup_fraction`` of the warm-up (the whole of it for the report, the second
    half of it for a correction) and after the latest drive correction. ``series``: the
    run's momentum series when the caller has read it already."""
    meta = meta if meta is not None else openfoam.case_metadata(rundir)
    series = series if series is not None else openfoam.momentum_series(rundir)
    warm = warmup_fraction * float(meta.get("warmup_end", 0.0))  # type: ignore[arg-type]
    t_from = max(warm, drive.last_correction(rundir))
    return drive.momentum_rate(series.t, series.mixture[:, 2], solids_weight(meta), t_from)


def momentum_summary(rundir: Path, points: int = 400) -> dict[str, object]:
    """The mixture-momentum balance of a run for its report: the rate over the steady window
    (/ solids' buoyant weight), the drive corrections, and the series (at most ``points``
    samples) as (P(t) - P(t_0)) / W [s]."""
    import numpy as np

    rundir = Path(rundir)
    meta = openfoam.case_metadata(rundir)
    if meta.get("backend") == "cfdem":
        return {"measured": False, "why": "cfdem: no per-step momentum series is kept"}
    try:
        series = openfoam.momentum_series(rundir)
        rate = mixture_rate(rundir, meta, series=series)
    except openfoam.FoamReadError as err:
        return {"measured": False, "why": str(err)}
    from .physics import particle_mass, particle_volume

    weight = solids_weight(meta)
    pz = series.mixture[:, 2]
    pick = np.unique(np.linspace(0, series.t.size - 1, min(points, series.t.size)).astype(int))
    # the domain-mean slip every step: gas averaged with its volume fraction, minus the mean
    # particle velocity (the snapshot's mean_slip, between the snapshots too)
    mat = meta["material"]
    assert isinstance(mat, dict)
    n = float(meta["n_particles"])  # type: ignore[arg-type]
    d_p = float(meta["d_p"])  # type: ignore[arg-type]
    box = float(np.prod([float(v) for v in meta["lengths"]]))  # type: ignore[union-attr]
    gas_volume = box - n * particle_volume(d_p)
    u_gas = series.gas[:, 2] / (float(mat["rho_g"]) * gas_volume)
    v_particles = series.particles[:, 2] / (n * particle_mass(d_p, float(mat["rho_p"])))
    out: dict[str, object] = {
        "measured": True,
        "weight_N": weight,
        "corrections": drive.read_log(rundir),
        "t": series.t[pick].tolist(),
        "p_over_weight": ((pz[pick] - pz[0]) / weight).tolist(),
        "slip_z": (u_gas - v_particles)[pick].tolist(),
    }
    out["window"] = rate.to_dict() if rate is not None else None
    return out


def correct_drive(rundir: Path, latest: float, log: TextIO) -> drive.Decision:
    """At a restart from ``latest``: measure the mixture-momentum rate over the steady
    window and, where ``drive.decide`` says so, shift the fixedJump in the p files the
    solver restarts from (case and processor directories); recorded in the drive log
    first, and the files made to follow the log at every restart (which also repairs a
    restart killed between the two writes)."""
    meta = openfoam.case_metadata(rundir)
    designed = float(meta["pressure_jump"])  # type: ignore[arg-type]
    dt = float(meta["dt"])  # type: ignore[arg-type]
    jump = drive.jump_at(rundir, latest + dt, designed, dt)
    try:
        rate = mixture_rate(rundir, meta, warmup_fraction=0.5)
    except openfoam.FoamReadError as err:
        decision = drive.Decision(None, jump, None, f"kept ({err})")
    else:
        mat = meta["material"]
        assert isinstance(mat, dict)
        lengths = [float(v) for v in meta["lengths"]]  # type: ignore[union-attr]
        area = lengths[0] * lengths[1]
        decision = drive.decide(rate, jump, solids_weight(meta), float(mat["rho_g"]), area)
    log.write(f"drive at t = {latest:.6g} s: {decision.reason}\n")
    if decision.changed:
        drive.record(rundir, latest, decision)
    target = decision.new_jump if decision.new_jump is not None else jump
    files = [d / "p" for d in _time_dirs_at(rundir, latest, dt)]
    if decision.changed and not files:
        raise SolverError(f"{rundir}: no p file at t = {latest:.6g} s to correct the drive")
    for f in files:
        if abs(openfoam.pressure_jump_in(f) - target) > 1e-9 * abs(target):
            openfoam.set_pressure_jump(f, target)
            if not decision.changed:
                log.write(f"drive: {f} set to the logged fixedJump {target:.10g}\n")
    log.flush()
    return decision


def _time_dirs_at(rundir: Path, t: float, dt: float) -> list[Path]:
    """The time directories of ``t`` in the case and in every processor directory."""
    found = []
    for where in [rundir, *sorted(rundir.glob("processor*"))]:
        for tt, d in openfoam.time_directories(where):
            if abs(tt - t) <= 0.5 * dt and (d / "p").exists():
                found.append(d)
    return found


def sort_clouds(where: Path, latest: float, dt: float, log: TextIO) -> None:
    """``solver.sort_parcels``: the clouds a solver start reads (``where``: the case, or each
    processor directory of ``where``'s parent) put in cell order (``cloud_order``). Sorting
    only changes the parcels' order; where a cloud cannot be reordered, the log says why and
    the run goes on with it as written."""
    roots = (
        sorted(where.parent.glob("processor*")) if where.name.startswith("processor") else [where]
    )
    for root in roots:
        for tt, tdir in openfoam.time_directories(root):
            if abs(tt - latest) > 0.5 * dt:
                continue
            for cloud in sorted(p for p in (tdir / "lagrangian").glob("*") if p.is_dir()):
                try:
                    n, was, now = cloud_order.sort_by_cell(cloud)
                except openfoam.FoamReadError as exc:
                    log.write(f"parcels not reordered: {exc}\n")
                    continue
                log.write(
                    f"parcels of {cloud} put in cell order: {n} parcels, consecutive ones a "
                    f"median {was:g} -> {now:g} cells apart\n"
                )
    log.flush()


def _stops(
    latest: float,
    warm: float,
    end_time: float,
    baseline: Sequence[float] = (),
    grids: tuple[float, float] | None = None,
) -> list[float]:
    """Where the solver, now at ``latest``, stops on the way to ``end_time``: there, first at
    the last baseline snapshot it reaches (``baseline``: their times; they are written more
    often, so that leg ends on one of them) and at the end of the warm-up ``warm`` (when the
    run is before them), so that the drive is corrected before the first snapshot. Nothing
    when the run is already at ``end_time``.

    With ``grids`` (the baseline and the snapshot interval in seconds, for the adjustable
    step: OpenFOAM's adjustableRunTime counts write times from the time a run starts at),
    also wherever a leg would start off its write grid: at the next time on that grid, so
    that the leg there writes once, at its end, and the next starts on the grid; and before
    an end off the grid, at its last grid time (the leg from there writes once, at the end)."""
    if latest >= end_time * (1 - 1e-9):
        return []
    reached = [t for t in baseline if t <= end_time * (1 + 1e-9)]
    out: list[float] = []
    for t in (reached[-1] if reached else 0.0, warm):
        if 0 < t and latest < t * (1 - 1e-9) and t < end_time * (1 - 1e-9) and t not in out:
            out.append(t)
    out.append(end_time)
    if grids is None:
        return out
    aligned: list[float] = []
    cur = latest
    for stop in out:
        grid = _write_grid(stop, baseline, grids)
        if not _on_grid(cur, grid):
            nxt = math.ceil(cur / grid - 1e-9) * grid
            if nxt < stop * (1 - 1e-9):
                aligned.append(nxt)
                cur = nxt
        if not _on_grid(stop, grid):  # an end off the grid: its last grid time first
            before = math.floor(stop / grid + 1e-9) * grid
            if cur * (1 + 1e-9) < before < stop * (1 - 1e-9):
                aligned.append(before)
        aligned.append(stop)
        cur = stop
    return aligned


def _restarts(
    latest: float,
    stops: Sequence[float],
    interval: float,
    every: int,
    baseline: Sequence[float] = (),
) -> tuple[list[float], set[float]]:
    """``stops`` with a restart at every ``every``-th write (``interval``: the snapshot write
    interval in seconds) inside each leg that writes on that grid and starts on it (a leg
    ending on a baseline time writes more often: it is not split; an adjustable-step leg
    that starts off the grid is shorter than one interval, see ``_stops``); and the restarts
    added. A restart costs a start-up (about a second of CPU at 70 k parcels, and the
    solver's launch); MPPICFoam's cost per step rises within a leg on two ranks and falls
    back at a restart (bench/restart_cost.py)."""
    if every <= 0 or interval <= 0:
        return list(stops), set()
    out: list[float] = []
    added: set[float] = set()
    cur = latest
    for stop in stops:
        on_baseline = any(abs(stop - t) <= 1e-6 * interval for t in baseline)
        if not on_baseline:
            t = (math.floor(cur / interval + 1e-6) + every) * interval
            while t < stop - 1e-6 * interval:
                out.append(t)
                added.add(t)
                t += every * interval
        out.append(stop)
        cur = stop
    return out, added


def restart_writes(restart_every: int, steps_per_write: int) -> int:
    """Writes per leg for ``solver.restart_every`` steps: the nearest whole number, at least
    one, so that every leg ends on a write (0: no restart for the cost)."""
    return max(round(restart_every / steps_per_write), 1) if restart_every > 0 else 0


def _on_grid(t: float, interval: float) -> bool:
    """Whether ``t`` is a whole number of ``interval`` (to round-off)."""
    return abs(t / interval - round(t / interval)) < 1e-6


def _write_grid(stop: float, baseline: Sequence[float], grids: tuple[float, float]) -> float:
    """The write interval of a leg ending at ``stop``: the baseline one where ``stop`` is a
    baseline time, else the snapshot one."""
    early = any(abs(stop - t) <= 1e-6 * grids[1] for t in baseline)
    return grids[0] if early and grids[0] > 0 else grids[1]


def run_case(
    template: Path,
    rundir: Path,
    log_path: Path,
    *,
    tasks: int = 1,
    mpi: str = "mpirun",
    until: float | None = None,
    progress: TextIO = sys.stderr,
) -> dict[str, object]:
    """Run (or resume) the case to its end time, or to ``until`` (the end of one restart
    chunk, a written snapshot time); returns a summary of the written times.

    With the case's ``drive_correction`` (DPMFoam/MPPICFoam), every restart -- the chunk's
    start and, inside it, the end of the warm-up -- first measures the mixture-momentum
    drift and corrects the drive where it is steady and too large (``correct_drive``)."""
    template, rundir = Path(template), Path(rundir)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "a") as log:
        cfdem = json.loads((template / "coarsedrag.json").read_text()).get("backend") == "cfdem"
        meta = prepare(template, rundir, log, mesh=not cfdem)
        foam = rundir / "CFD" if cfdem else rundir
        app = str(meta["application"])
        full_end = float(meta["snapshot_times"][-1])  # type: ignore[index]
        end_time = full_end if until is None else min(float(until), full_end)
        # where the solver restarts from: a decomposed run's own times (they may be ahead of
        # the reconstruction, after a kill between the two), else the case's
        procs = rundir / "processor0"

        def where() -> Path:
            return procs if tasks > 1 and not cfdem and procs.is_dir() else foam

        since = (openfoam.time_directories(where())[-1][0], time.monotonic())
        correct = not cfdem and bool(meta.get("drive_correction", False))
        warm = float(meta.get("warmup_end", 0.0))  # type: ignore[arg-type]
        baseline = [float(t) for t in meta.get("baseline_times", [])]  # type: ignore[union-attr]
        base_end = baseline[-1] if baseline else 0.0
        dt = float(meta["dt"])  # type: ignore[arg-type]
        courants: list[float] = []
        adjustable = meta.get("max_courant") is not None
        grids = (
            (
                int(meta.get("baseline_every", 0)) * dt,  # type: ignore[call-overload]
                int(meta["steps_per_snapshot"]) * dt,  # type: ignore[call-overload]
            )
            if adjustable
            else (0.0, 0.0)  # unused (cfdem's metadata has no steps_per_snapshot)
        )
        legs = _stops(
            since[0], warm if correct else 0.0, end_time, baseline, grids if adjustable else None
        )
        added: set[float] = set()
        if not cfdem:
            per = int(meta["steps_per_snapshot"])  # type: ignore[call-overload]
            restart = int(meta.get("restart_every", 0))  # type: ignore[call-overload]
            every = restart_writes(restart, per)
            legs, added = _restarts(since[0], legs, per * dt, every, baseline)
        for stop in legs:
            latest = openfoam.time_directories(where())[-1][0]
            if stop <= latest + 0.5 * dt:  # already there (a run killed after its write)
                continue
            # a restart only for the cost (restart_every) leaves the drive alone: it is
            # corrected where the run must stop anyway (a chunk, the warm-up's end)
            only_cost = any(abs(latest - t) <= 0.5 * dt for t in added)
            if correct and latest > base_end + 0.5 * dt and not only_cost:
                correct_drive(rundir, latest, log)
            control = foam / "system" / "controlDict"
            _set_end_time(control, stop)
            if adjustable:
                # seconds, counted from this leg's start: the leg's grid, or (a leg aligning
                # onto it, see _stops) one write at its end
                grid = _write_grid(stop, baseline, grids)
                on = _on_grid(latest, grid) and _on_grid(stop, grid)
                _set_entry(control, "writeInterval", repr(grid if on else stop - latest))
            elif baseline:  # a leg ending on a baseline time writes every baseline_every steps
                early = any(abs(stop - t) <= 0.5 * dt for t in baseline)
                _set_write_interval(
                    control,
                    int(meta["baseline_every" if early else "steps_per_snapshot"]),  # type: ignore[call-overload]
                )
            if cfdem:
                _run_cfdem(rundir, log, end_time, tasks, mpi, progress)
                continue
            series = _series_file(rundir, latest)
            if tasks > 1:
                if not (rundir / "processor0").is_dir():  # else resume the decomposed run
                    _run(["decomposePar"], rundir, log)
            if meta.get("sort_parcels") and latest > 0.5 * dt:
                sort_clouds(where(), latest, dt, log)
            if tasks > 1:
                launcher = [mpi, "-np", str(tasks)]
                if mpi.endswith("mpirun"):
                    launcher[1:1] = ["--allow-run-as-root", "--oversubscribe"]
                co = _stream([*launcher, app, "-parallel"], rundir, log, end_time, progress,
                             series, since, steps=_steps_file(rundir, latest))  # fmt: skip
                courants += [co] if co is not None else []
                _run(["reconstructPar", "-newTimes"], rundir, log)
            else:
                co = _stream([app], rundir, log, end_time, progress, series, since,
                             steps=_steps_file(rundir, latest))  # fmt: skip
                courants += [co] if co is not None else []
        if where() == procs and openfoam.time_directories(procs)[-1][0] > (
            openfoam.time_directories(foam)[-1][0] + 0.5 * dt
        ):  # a decomposed run killed between its last write and its reconstruction
            _run(["reconstructPar", "-newTimes"], rundir, log)
        written = [t for t, _ in openfoam.time_directories(foam)]
    missing = [
        t
        for t in [*baseline, *meta["snapshot_times"]]  # type: ignore[misc]
        if t <= end_time + 0.5 * dt and not any(abs(t - w) <= 0.5 * dt for w in written)
    ]
    if missing:
        raise SolverError(f"{rundir}: the solver finished but did not write times {missing}")
    return {
        "case": meta["case"],
        "rundir": str(rundir),
        "written": written,
        "end_time": end_time,
        "complete": end_time >= full_end * (1 - 1e-12),
        "courant_max": run_courant_max(rundir, courants),
    }
