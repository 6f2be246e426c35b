"""The cost model against the committed runs (bench/cost_calibration.py): every scene whose
solver benchmarks are committed under bench/figures and whose schedule is still the run's
agrees with its measured wall time within 30 % without the safety factor (the issue's
criterion); and on a made-up benchmark the figure the script reports as "measured" is the one
that makes the model exact."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

from coarsedrag import config, cost
from coarsedrag.cases.plan import plan_case

from .conftest import bench_script

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "bench" / "figures"


def load_script():
    return bench_script("cost_calibration")


def predicted_wall_s(scene: str, backend: str, figure: float) -> float:
    """The cost model's wall seconds without its safety factor with ``figure`` as the
    backend's particle-step figure."""
    cfg = config.load(scene)
    cfg.setdefault("cost", {})[f"{backend}_particle_step_s"] = figure
    cfg = config.validate(cfg)
    est = cost.estimate_case(config.cases(cfg)[0], cfg)
    return est.wall_hours / float(cfg["cost"]["safety"]) * 3600


def scaled_copy(dest: Path, scene: str, factor: float, columns=("s", "cpu_time")) -> None:
    """Every committed benchmark of ``scene`` (first-run copies included) with ``columns``
    multiplied by ``factor``, and its case check, into ``dest``."""
    for src in FIGURES.glob(f"{scene}_*benchmark_*.tsv"):
        table = pd.read_csv(src, sep="\t")
        table[list(columns)] *= factor
        table.to_csv(dest / src.name, sep="\t", index=False)
    shutil.copy(FIGURES / f"{scene}_d50_phi0.100.json", dest)


def test_committed_fixed_step_runs_agree_with_the_cost_model_within_30_percent():
    rows = load_script().compare(FIGURES)
    compared = [r for r in rows if "ratio" in r and not r["steps"]]
    assert {r["backend"] for r in compared} >= {"mppic", "dpmfoam"}, rows
    assert len(compared) >= 3, rows
    off = [(r["scene"], round(r["ratio"], 2)) for r in compared if abs(r["ratio"] - 1) > 0.3]
    assert not off, f"measured / model (without safety) beyond 30 %: {off}"


def test_the_adjustable_step_model_counts_the_steps_the_solver_took():
    # the long `clusters` runs to 38 tau_p (maxCo 0.5): the step record against cost.fluid_steps;
    # its wall time is not within 30 % (the CPU per step rises as it clusters, which the
    # model's fixed figure does not follow: the README and cost_calibration.txt say by how
    # much), so only the step count is held to a tolerance here
    rows = [r for r in load_script().compare(FIGURES) if r.get("steps")]
    assert "clusters-38tau" in [r["scene"] for r in rows], rows
    r = next(r for r in rows if r["scene"] == "clusters-38tau")
    assert r["steps"] == pytest.approx(r["model_steps"], rel=0.10)
    cfg = config.validate(config.load("clusters-38tau"))
    plan = plan_case(config.cases(cfg)[0], cfg)
    # the plan's fixed count would be far off, for the model and for the run
    assert r["model_steps"] > 1.3 * plan.total_steps
    assert r["steps"] > 1.3 * plan.total_steps


def test_the_committed_printout_is_what_the_script_prints(capsys):
    load_script().main([])
    assert capsys.readouterr().out == (FIGURES / "cost_calibration.txt").read_text()


def test_the_measured_figure_makes_the_model_exact(tmp_path):
    mod = load_script()
    row = mod.compare(FIGURES, ["clusters-2l"])[0]
    # a benchmark 1.7x the committed one implies a figure that predicts it exactly
    scaled_copy(tmp_path, "clusters-2l", 1.7)
    scaled = mod.compare(tmp_path, ["clusters-2l"])[0]
    assert scaled["wall_s"] == pytest.approx(1.7 * row["wall_s"])
    assert scaled["ratio"] == pytest.approx(1.7 * row["ratio"])
    # the figure it reports, put into the cost section, predicts the scaled wall time
    assert predicted_wall_s("clusters-2l", "mppic", scaled["figure_measured"]) == pytest.approx(
        scaled["wall_s"], rel=1e-9
    )


def test_a_run_beside_other_work_is_not_a_cost_measurement(tmp_path):
    mod = load_script()
    scaled_copy(tmp_path, "clusters-2l", 1.5, ["s"])  # the same CPU-s over more wall: shared
    row = mod.compare(tmp_path, ["clusters-2l"])[0]
    assert "ratio" not in row and "shared the cores" in row["stale"]


def test_the_measured_dem_figure_makes_the_model_exact(tmp_path):
    # DPMFoam: the figure is per particle and collision sub-cycle (the plan's count), over every
    # chunk of the run, the first run's kept copies included
    mod = load_script()
    scaled_copy(tmp_path, "clusters-dem", 1.3)
    row = mod.compare(FIGURES, ["clusters-dem"])[0]
    scaled = mod.compare(tmp_path, ["clusters-dem"])[0]
    assert scaled["chunks"] == row["chunks"] >= 5
    assert scaled["wall_s"] == pytest.approx(1.3 * row["wall_s"])
    assert predicted_wall_s("clusters-dem", "dpmfoam", scaled["figure_measured"]) == pytest.approx(
        scaled["wall_s"], rel=1e-9
    )


def test_a_run_without_its_case_check_is_not_compared(tmp_path):
    mod = load_script()
    src = next(FIGURES.glob("clusters-2l_benchmark_*.tsv"))
    shutil.copy(src, tmp_path)
    row = mod.compare(tmp_path, ["clusters-2l"])[0]
    assert "ratio" not in row and "no committed case check" in row["stale"]


def test_a_measure_record_is_read_for_its_own_scenes_case_only(tmp_path):
    mod = bench_script("cost_calibration")
    line = (
        "d50_phi0.100: {n} steps of mppic on 2 rank(s) from rest took {cpu} CPU-s per step and "
        "rank against the model's {model} ({r}x; measured in 20 s): the model's ..."
    )
    record = tmp_path / "measure.txt"
    record.write_text(
        "\n".join(
            [
                "2026-01-01T00:00:00Z",
                line.format(n=400, cpu=0.0262, model=0.05618, r=0.47),  # another scene's
                "2026-01-01T01:00:00Z",
                line.format(n=26, cpu=0.5, model=1.168, r=0.43),
                "d51_phi0.100: 26 steps of mppic on 2 rank(s) from rest took 0.1 CPU-s per step "
                "and rank against the model's 1.168 (0.09x)",  # another case
            ]
        )
    )
    got = mod.measure_readings(record, "d50_phi0.100", 1.1684)
    assert got == [("2026-01-01T01:00:00Z", pytest.approx(0.5 / 1.168))]
    assert mod.measure_readings(record, "d50_phi0.100", 2.0) == []
