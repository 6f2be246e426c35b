"""The Snakemake workflow: dry runs of every scene, config errors, and the smoke scene for real."""

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from coarsedrag import config, cost, snapshot, stages
from coarsedrag.cases import dpmfoam

from .conftest import needs_openfoam

ROOT = config.ROOT
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
SCENES = sorted((ROOT / "config" / "scenes").glob("*.yaml"))
pytestmark = pytest.mark.workflow


def snakemake(workdir: Path, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    env = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam")
    return subprocess.run(
        [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "-d", str(workdir), *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


@pytest.mark.parametrize("scene", SCENES, ids=lambda p: p.stem)
def test_dry_run_of_every_scene(tmp_path, scene):
    r = snakemake(tmp_path, "--configfile", str(scene), "-n")
    assert r.returncode == 0, r.stderr[-2000:]


def test_paper_dry_run_lists_the_whole_study_fast(tmp_path):
    """The SLURM profile's dry run of the paper scene: every job, with its resources."""
    start = time.monotonic()
    r = snakemake(
        tmp_path,
        "--profile",
        str(ROOT / "profiles/slurm"),
        "--configfile",
        str(ROOT / "config/scenes/paper.yaml"),
        "-n",
    )
    elapsed = time.monotonic() - start
    assert r.returncode == 0, r.stderr[-2000:]
    out = r.stdout + r.stderr
    counts = job_counts(out)
    cfg = config.validate(config.load("paper"))
    estimates = {c.name: cost.estimate_case(c, cfg) for c in config.cases(cfg)}
    assert counts["generate_case"] == 9 and counts["finish_run"] == 9
    assert counts["run_solver"] == sum(e.chunks for e in estimates.values()) > 9
    # 20 snapshots and 3 baseline snapshots per case (dpmfoam writes the baseline leg)
    assert counts["convert_snapshot"] == 9 * 23 and counts["filter_snapshot"] == 9 * 23
    assert counts["analyse"] == 1 and counts["draw_picture"] == 9 and counts["check_case"] == 9
    assert counts["closure"] == 1 and counts["beyond"] == 1
    assert counts["aggregate_case"] == 9
    # the solver jobs carry the cost model's runtime and memory, 256 srun tasks, 1 cpu each
    jobs = out.split("rule run_solver:")[1:]
    assert len(jobs) == counts["run_solver"]
    for job in jobs:
        case = re.search(r"wildcards: case=([^,]+), chunk=(\d+)", job)
        res = re.search(r"resources: (.*)", job)
        assert case and res, job[:400]
        e = estimates[case.group(1)]
        assert f"runtime={e.runtime_min_per_chunk}," in res.group(1)
        assert f"mem_mb_per_cpu={round(e.mem_mb_per_task)}," in res.group(1)
        assert "mpi=srun" in res.group(1) and "tasks=256" in res.group(1)
        assert "cpus_per_task=1" in res.group(1)
    assert "Group job post" in out  # per-snapshot jobs grouped
    assert counts["total"] == sum(v for k, v in counts.items() if k != "total") == 552  # README
    # DPMFoam (the default backend here): 256 ranks as x/y columns, z never split
    assert cfg["backend"] == "dpmfoam"
    for c in config.cases(cfg):
        assert dpmfoam.decomposition(c.shape, 256) == (16, 16, 1)
    assert elapsed < 20.0  # the README's "4-7 s" is a measured figure, not this bound


def job_counts(text: str) -> dict[str, int]:
    """The 'Job stats' table of a dry run as {rule: count}."""
    block = text.split("Job stats:")[-1].splitlines()
    out = {}
    for line in block[3:]:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        out[parts[0]] = int(parts[1])
    return out


def test_bad_config_lists_every_problem_and_runs_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "analysis:\n  filter_cells: [4, 99]\n"
        "cases:\n  - {d_p: -1.0e-6, phi: 0.7}\nbackend: fluent\n"
    )
    before = set(tmp_path.iterdir())
    r = snakemake(tmp_path, "--configfile", str(bad), "-c1")
    assert r.returncode != 0
    for needle in (
        "5 problem(s)",
        "fluent",
        "cases.0.d_p",
        "phi_max",
        "odd",
        "wider than the domain",
    ):
        assert needle in r.stderr, needle
    assert not (tmp_path / "results").exists()
    assert set(tmp_path.iterdir()) - before <= {tmp_path / ".snakemake"}


@needs_openfoam
def test_smoke_scene_end_to_end(smoke_project):
    """Real DPMFoam run -> snapshots -> Eulerian and Lagrangian corrections -> figures -> report
    (the run is conftest's smoke_project: the README's command in a copy of the project)."""
    tmp_path, r = smoke_project
    assert r.returncode == 0, r.stderr[-3000:]
    res = tmp_path / "results" / "smoke"
    cfg = config.validate(config.load("smoke"))
    case = config.cases(cfg)[0]
    snaps = sorted((res / "snapshots" / case.name).glob("*.h5"))
    assert len(snaps) == cfg["schedule"]["snapshots"]
    s = snapshot.read(snaps[-1])
    assert s.n_particles == case.n_particles
    assert s.extra_attrs["scene"] == "smoke"
    table = pd.read_parquet(res / "corrections" / f"{case.name}.parquet")
    table = table[table["form"] == "B"]  # DPMFoam's own Wen & Yu form
    meta = stages.table_metadata(res / "corrections" / case.name / "001.parquet")
    assert meta["resolved_force"] == "solver" and meta["pressure_terms"] is False
    width1 = table[(table["filter_cells"] == 1) & (table["n_used"] > 0)]
    # a filter of one cell: the Lagrangian correction is exactly 1 in every populated bin, the
    # Eulerian one up to the spread of the particle velocities inside a cell
    lag = width1[width1["method"] == "lagrangian"]
    np.testing.assert_allclose(lag["sum_force"] / lag["sum_model_force"], 1.0, rtol=1e-12)
    eul = width1[width1["method"] == "eulerian"]
    np.testing.assert_allclose(eul["sum_force"] / eul["sum_model_force"], 1.0, atol=1e-2)
    assert (
        (table["count"] + table["n_empty"])
        .groupby([table["method"], table["filter_cells"]])
        .sum()
        .loc["eulerian"]
        .eq(len(snaps) * np.prod(case.shape))
        .all()
    )
    for kind in ("eulerian", "lagrangian", "parcel", "width", "limit"):
        png = res / "figures" / f"d75_{kind}.png"
        assert png.stat().st_size > 10_000, kind
        assert png.with_suffix(".csv").exists() and png.with_suffix(".pdf").exists()
    assert (res / "figures" / "limits.png").exists()
    assert (res / "figures" / f"{case.name}_phi.png").stat().st_size > 10_000
    summary = json.loads((res / "summary.json").read_text())
    assert {"kappa", "extrapolation", "corrections"} <= set(summary)
    # identity again, now through the analysis: width-1 Lagrangian bins are exactly 1
    w1 = [
        r
        for r in summary["corrections"]
        if r["method"] == "lagrangian" and r["filter_cells"] == 1 and r["form"] == "B"
    ]
    assert w1 and all(abs(r["ratio"] - 1) < 1e-12 for r in w1)
    assert summary["formulation"]["resolved_force"] == "solver"
    assert summary["formulation"]["solver_form"] == "B"
    checked = json.loads((res / "checks" / f"{case.name}.json").read_text())
    assert not checked["steady"] and checked["message"].startswith("WARNING")  # 3 steps only
    assert (res / "figures" / f"{case.name}_checks.png").exists()
    page = (res / "report.html").read_text()
    assert "<img" in page and "steady state" in page
    assert "Beyond the paper" in page
    info = json.loads((res / "beyond" / "beyond.json").read_text())
    assert info["two_marker"]["explained"] and "dynamic_kappa" in info
    two = pd.read_csv(res / "beyond" / "two_marker.csv")
    assert {"m2_lo", "m2_hi", "ratio", "ratio_lo", "ratio_hi", "marker"} <= set(two.columns)
    # both markers, both methods by default, and the whole of it in summary.json too
    assert set(two["marker"]) == {"slip", "phi_variance"}
    assert set(two["method"]) == {"eulerian", "lagrangian", "parcel"}
    assert summary["beyond"]["two_marker"] == info["two_marker"]
    assert "fitted_kappa" in summary["beyond"]["dynamic_kappa"]
    # the closure file: the one-cell Lagrangian rows are the identity, read back through it
    from coarsedrag import closure

    clo = closure.Closure.load(res / "closure")
    rows = clo.select(method="lagrangian", form="B")
    rows = rows[(rows["filter_cells"] == 1) & rows["correction"].notna()]
    assert len(rows) and np.allclose(rows["raw"], 1.0, rtol=0, atol=1e-12)
    run = json.loads((res / "simulate" / f"{case.name}.json").read_text())
    assert run["end_time"] > 0
    # a second invocation has nothing to do
    r2 = snakemake(tmp_path, "--configfile", str(ROOT / "config/scenes/smoke.yaml"), "-c2", "-n")
    assert "Nothing to be done" in r2.stdout + r2.stderr
