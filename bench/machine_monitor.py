"""Is it the machine or the solver? A record, beside a running solver, of how fast the
machine itself is at fixed work, set against the solver's wall seconds per step.

    .venv/bin/python bench/machine_monitor.py record RUNDIR OUT.tsv [--every 30] [--max-hours 4]
    .venv/bin/python bench/machine_monitor.py summary OUT.tsv

``record`` samples every ``--every`` seconds until no solver (MPPICFoam/DPMFoam) has run in
RUNDIR for three samples in a row, so a run stopped between legs ends the record too (its last
line and stdout say why it ended; the ranks are the solver processes working there): the
whole machine's CPU shares from ``/proc/stat`` over the interval (user, system, iowait,
steal: the hypervisor's time taken from this guest), the load, the
solver ranks' resident memory, minor page faults and involuntary context switches per second
(``/proc/<pid>``), the leg of the runner's per-step record that is running with its steps and
wall clock so far, and two probes of fixed work timed in this process's own CPU seconds (which
exclude time the vCPU was stolen or the probe was not scheduled): ``probe_compute_ms``, a pure
Python loop (core speed), and ``probe_memory_ms``, sums over a 64 MiB array (memory bandwidth
and the shared cache). The probes cost about 0.3 % of one core at ``--every 30``. A machine
that slows down (a neighbour on the host, frequency, bandwidth) slows the probes with the
solver; a solver that slows on its own (its data, its memory state) leaves them flat.

``summary`` prints, per leg of the record, the wall seconds per step of its first and last
thirds beside the probes' medians over the same samples, the steal share and the ranks'
memory; the wall per step where the compute probe was fast and where it was slow (above 1.2x
its median), in all and per leg; and the correlation over all intervals between wall per step
and each probe.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

SOLVERS = ("MPPICFoam", "DPMFoam")
COLUMNS = (
    "unix_s",
    "leg",
    "leg_steps",
    "leg_clock_s",
    "user_pct",
    "system_pct",
    "iowait_pct",
    "steal_pct",
    "load1",
    "ranks",
    "rss_mb",
    "minflt_per_s",
    "nonvol_ctx_per_s",
    "probe_compute_ms",
    "probe_memory_ms",
)


def cpu_times() -> list[int]:
    """Jiffies of the machine: user nice system idle iowait irq softirq steal."""
    first = Path("/proc/stat").read_text().splitlines()[0].split()
    return [int(v) for v in first[1:9]]


def solver_pids(rundir: Path) -> list[int]:
    """The solver processes running in ``rundir`` (their working directory): its ranks."""
    want = rundir.resolve()
    pids = []
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            if (p / "comm").read_text().strip() in SOLVERS and (p / "cwd").resolve() == want:
                pids.append(int(p.name))
        except OSError:
            continue
    return sorted(pids)


def proc_counters(pid: int) -> tuple[float, int, int] | None:
    """(RSS MB, minor faults, involuntary context switches) of one process, None if gone."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return None
    fields = stat.rsplit(")", 1)[1].split()
    minflt = int(fields[7])
    rss = nonvol = 0
    for line in status.splitlines():
        if line.startswith("VmRSS:"):
            rss = int(line.split()[1])
        elif line.startswith("nonvoluntary_ctxt_switches:"):
            nonvol = int(line.split()[1])
    return rss / 1024.0, minflt, nonvol


def latest_leg(rundir: Path) -> tuple[str, int, float]:
    """(leg start, steps so far, wall clock of the last step [s]) of the per-step record."""
    legs = sorted(
        (rundir / "postProcessing" / "coarsedrag.steps").glob("*/steps.dat"),
        key=lambda f: float(f.parent.name),
    )
    if not legs:
        return "", 0, 0.0
    rows = [r.split() for r in legs[-1].read_text().splitlines() if r and not r.startswith("#")]
    return legs[-1].parent.name, len(rows), (float(rows[-1][2]) if rows else 0.0)


# the record ends after this many samples in a row with no solver rank in RUNDIR
IDLE_SAMPLES = 3
# an interval's compute probe above this many times the record's median counts as slow
SLOW = 1.2
_ARRAY = np.ones(8 * 1024 * 1024)  # 64 MiB of float64


def probe_compute_ms() -> float:
    t0 = time.process_time()
    s = 0
    for i in range(200_000):
        s += i * i % 7
    return 1e3 * (time.process_time() - t0)


def probe_memory_ms() -> float:
    t0 = time.process_time()
    for _ in range(4):
        _ARRAY.sum()
    return 1e3 * (time.process_time() - t0)


def record(rundir: Path, out: Path, every: float, max_hours: float) -> None:
    if out.exists():
        raise SystemExit(f"{out}: exists; give another name (nothing is overwritten)")
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open("w") as f:
        f.write(f"# machine_monitor record of {rundir}, every {every:g} s\n")
        f.write("\t".join(COLUMNS) + "\n")
    prev_cpu = cpu_times()
    prev_proc: dict[int, tuple[float, int, int]] = {}
    prev_t = time.time()
    idle = 0
    t_end = prev_t + 3600.0 * max_hours
    why = f"--max-hours {max_hours:g} reached"
    while time.time() < t_end:
        time.sleep(every)
        now = time.time()
        dt = now - prev_t
        cpu = cpu_times()
        d = [a - b for a, b in zip(cpu, prev_cpu, strict=True)]
        tot = max(sum(d), 1)
        pids = solver_pids(rundir)
        procs = {p: c for p in pids if (c := proc_counters(p)) is not None}
        rss = sum(c[0] for c in procs.values())
        minflt = sum(c[1] - prev_proc[p][1] for p, c in procs.items() if p in prev_proc)
        nonvol = sum(c[2] - prev_proc[p][2] for p, c in procs.items() if p in prev_proc)
        leg, steps, clock = latest_leg(rundir)
        row = (
            f"{now:.1f}",
            leg or "-",
            str(steps),
            f"{clock:g}",
            f"{100.0 * (d[0] + d[1]) / tot:.1f}",
            f"{100.0 * (d[2] + d[5] + d[6]) / tot:.1f}",
            f"{100.0 * d[4] / tot:.1f}",
            f"{100.0 * d[7] / tot:.2f}",
            Path("/proc/loadavg").read_text().split()[0],
            str(len(procs)),
            f"{rss:.0f}",
            f"{minflt / dt:.1f}",
            f"{nonvol / dt:.2f}",
            f"{probe_compute_ms():.2f}",
            f"{probe_memory_ms():.2f}",
        )
        with out.open("a") as f:
            f.write("\t".join(row) + "\n")
        prev_cpu, prev_proc, prev_t = cpu, procs, now
        idle = 0 if procs else idle + 1
        if idle >= IDLE_SAMPLES:
            why = (
                f"no solver running in {rundir} for {IDLE_SAMPLES} samples in a row (the run "
                "ended, or was stopped)"
            )
            break
    # why the record ended, in the record and on stdout (a stopped run ends it by design)
    with out.open("a") as f:
        f.write(f"# stopped: {why}\n")
    print(f"machine_monitor: {out}: stopped: {why}", flush=True)


def read(path: Path) -> list[dict[str, str]]:
    lines = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    if not lines or lines[0].split("\t") != list(COLUMNS):
        raise SystemExit(f"{path}: not a machine_monitor record (header {COLUMNS[:3]} ...)")
    return [dict(zip(COLUMNS, ln.split("\t"), strict=True)) for ln in lines[1:]]


def intervals(rows: list[dict[str, str]]) -> list[dict[str, float | str]]:
    """Consecutive samples within one leg, with at least one step between them: the wall
    seconds per step over the interval and the machine's figures at its end."""
    out: list[dict[str, float | str]] = []
    for a, b in zip(rows, rows[1:], strict=False):
        if a["leg"] != b["leg"] or b["leg"] == "-":
            continue
        n = int(b["leg_steps"]) - int(a["leg_steps"])
        if n <= 0 or b["ranks"] == "0":
            continue
        out.append(
            {
                "leg": b["leg"],
                "wall_per_step": (float(b["leg_clock_s"]) - float(a["leg_clock_s"])) / n,
                "steps": n,
                "compute": float(b["probe_compute_ms"]),
                "memory": float(b["probe_memory_ms"]),
                "steal": float(b["steal_pct"]),
                "rss": float(b["rss_mb"]),
                "minflt": float(b["minflt_per_s"]),
            }
        )
    return out


def summary(path: Path) -> str:
    ivs = intervals(read(path))
    if len(ivs) < 3:
        raise SystemExit(f"{path}: fewer than 3 intervals with steps; nothing to summarise")
    lines = [
        f"# {path.name}: {len(ivs)} intervals; per leg, first third -> last third "
        "(wall s per step weighted by steps; probes and steal: medians)"
    ]
    legs: dict[str, list[dict[str, float | str]]] = {}
    for iv in ivs:
        legs.setdefault(str(iv["leg"]), []).append(iv)

    def part(ps: list[dict[str, float | str]]) -> tuple[float, float, float, float, float]:
        n = sum(float(p["steps"]) for p in ps)
        w = sum(float(p["wall_per_step"]) * float(p["steps"]) for p in ps) / n
        return (
            w,
            statistics.median(float(p["compute"]) for p in ps),
            statistics.median(float(p["memory"]) for p in ps),
            statistics.median(float(p["steal"]) for p in ps),
            statistics.median(float(p["rss"]) for p in ps),
        )

    for leg, ps in sorted(legs.items(), key=lambda kv: float(kv[0])):
        if len(ps) < 3:
            continue
        k = max(1, len(ps) // 3)
        a, b = part(ps[:k]), part(ps[-k:])
        lines.append(
            f"leg {leg}: wall/step {a[0]:.2f} -> {b[0]:.2f} s ({b[0] / a[0]:.2f}x); "
            f"compute probe {a[1]:.1f} -> {b[1]:.1f} ms ({b[1] / a[1]:.2f}x); "
            f"memory probe {a[2]:.1f} -> {b[2]:.1f} ms ({b[2] / a[2]:.2f}x); "
            f"steal {a[3]:.1f} -> {b[3]:.1f} %; ranks' RSS {a[4]:.0f} -> {b[4]:.0f} MB"
        )
    w = np.array([float(iv["wall_per_step"]) for iv in ivs])
    n = np.array([float(iv["steps"]) for iv in ivs])
    c = np.array([float(iv["compute"]) for iv in ivs])
    slow = c > SLOW * float(np.median(c))
    lines.append(
        f"compute probe: median {np.median(c):.2f} ms, {c.min():.2f}-{c.max():.2f}; "
        f"{int(slow.sum())} of {len(ivs)} intervals above {SLOW:g}x its median "
        f"({np.min(c[slow]) if slow.any() else float('nan'):.2f} ms and up)"
    )
    if slow.any() and (~slow).any():
        ws = float((w[slow] * n[slow]).sum() / n[slow].sum())
        wf = float((w[~slow] * n[~slow]).sum() / n[~slow].sum())
        lines.append(
            f"wall/step where the probe was fast {wf:.2f} s, slow {ws:.2f} s ({ws / wf:.2f}x)"
        )
    per_leg = []
    for leg, ps in sorted(legs.items(), key=lambda kv: float(kv[0])):
        f = [p for p in ps if float(p["compute"]) <= SLOW * float(np.median(c))]
        if f:
            k = sum(float(p["steps"]) for p in f)
            per_leg.append(
                f"{leg} {sum(float(p['wall_per_step']) * float(p['steps']) for p in f) / k:.2f}"
            )
    lines.append("wall/step per leg, fast-probe intervals only: " + ", ".join(per_leg))
    for key in ("compute", "memory", "steal", "rss", "minflt"):
        x = np.array([float(iv[key]) for iv in ivs])
        r = float(np.corrcoef(w, x)[0, 1]) if x.std() > 0 and w.std() > 0 else float("nan")
        lines.append(f"correlation of wall/step with {key}: {r:+.2f} over {len(ivs)} intervals")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("rundir", type=Path)
    r.add_argument("out", type=Path)
    r.add_argument("--every", type=float, default=30.0)
    r.add_argument("--max-hours", type=float, default=4.0)
    s = sub.add_parser("summary")
    s.add_argument("record", type=Path)
    a = ap.parse_args(argv)
    if a.cmd == "record":
        record(a.rundir, a.out, a.every, a.max_hours)
    else:
        print(summary(a.record))
    return 0


if __name__ == "__main__":
    sys.exit(main())
