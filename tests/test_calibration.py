"""``coarsedrag cost SCENE --measure``: a few real solver steps of the scene's own case, set
beside the cost model's figure for the same steps."""

from __future__ import annotations

import io
import re
import subprocess
import sys
from pathlib import Path

import pytest

from coarsedrag import calibration, config, cost
from coarsedrag.cases import plan

from .conftest import needs_openfoam

ROOT = Path(__file__).resolve().parents[1]


def _smoke(backend: str = "dpmfoam") -> dict:
    cfg = config.load("smoke")
    cfg["backend"] = backend
    return config.validate(cfg)


@needs_openfoam
@pytest.mark.parametrize("backend", ["dpmfoam", "mppic"])
def test_measure_runs_the_steps_asked_for_with_the_scenes_ranks(tmp_path, backend):
    cfg = _smoke(backend)
    case = config.cases(cfg)[0]
    m = calibration.measure(case, cfg, 4, tmp_path, progress=io.StringIO())
    assert (m.steps, m.tasks, m.backend) == (4, int(cfg["solver"]["tasks"]), backend)
    # the record the runner kept: 5 steps, the first (start-up) left out of the mean
    rec = cost.read_steps(sorted((tmp_path / "run/postProcessing").glob("*/*/steps.dat")))
    assert len(rec.cpu) == 5
    assert m.cpu_per_step == pytest.approx(float(rec.cpu[1:].mean()))
    assert m.cpu_per_step > 0
    if backend == "mppic":
        assert m.subcycles == 1.0
    else:  # DPMFoam's own sub-cycles from rest: counted, at most what a clustered run takes
        assert 1.0 <= m.subcycles <= plan.plan_case(case, cfg).foam_subcycles
    # the ranks it ran on: the decomposed run's processor directories
    assert len(list((tmp_path / "run").glob("processor*"))) == m.tasks == 2
    if backend == "mppic":  # one particle step per fluid step: the model's own per-step cost
        est = cost.estimate_case(case, cfg)
        assert m.model_per_step == pytest.approx(est.core_hours * 3600 / est.cfd_steps / m.tasks)


def test_measure_refuses_what_it_cannot_run(tmp_path):
    cfg = _smoke()
    case = config.cases(cfg)[0]
    with pytest.raises(ValueError, match="--steps must be at least 1"):
        calibration.measure(case, cfg, 0, tmp_path)
    cfd = config.validate({**config.load("smoke"), "backend": "cfdem"})
    with pytest.raises(ValueError, match="not backend 'cfdem'"):
        calibration.measure(config.cases(cfd)[0], cfd, 3, tmp_path)
    assert not any(tmp_path.iterdir())  # refused before anything was written


def test_the_models_wall_time_is_scaled_by_the_measured_ratio():
    cfg = _smoke()
    case = config.cases(cfg)[0]
    est = cost.estimate_case(case, cfg)
    safety = float(cfg["cost"]["safety"])
    m = calibration.Measurement(case.name, "dpmfoam", 2, 10, 0.6, 0.2, 1.0, 5.0)
    text = m.describe(est, safety)
    base = est.wall_hours / safety
    assert "0.6 CPU-s per step and rank against the model's 0.2 (3.00x" in text
    assert f"would be {base * 3:.3g} here now, {base * 3 * safety:.3g} with it" in text


def test_the_cli_refuses_bad_steps_and_backends_before_printing_anything():
    for args, message in (
        (["--steps", "3"], "--steps needs --measure"),
        (["--measure", "--steps", "0"], "--steps must be at least 1, not 0"),
    ):
        r = subprocess.run([sys.executable, "-m", "coarsedrag.cli", "cost", "smoke", *args],
                           capture_output=True, text=True, cwd=ROOT)  # fmt: skip
        assert r.returncode != 0 and message in r.stderr and r.stdout == ""


def test_the_cli_refuses_to_measure_a_cfdem_scene_before_printing_anything(tmp_path):
    scene = tmp_path / "smoke-cfdem.yaml"
    scene.write_text("scene: smoke-cfdem\nbackend: cfdem\n")
    r = subprocess.run([sys.executable, "-m", "coarsedrag.cli", "cost", str(scene), "--measure"],
                       capture_output=True, text=True, cwd=ROOT)  # fmt: skip
    assert r.returncode != 0 and r.stdout == ""
    assert "--measure runs DPMFoam or MPPICFoam" in r.stderr and "'cfdem'" in r.stderr


@needs_openfoam
def test_the_cli_prints_the_table_and_one_measured_line_per_case():
    out = subprocess.run(
        [sys.executable, "-m", "coarsedrag.cli", "cost", "smoke", "--measure", "--steps", "2"],
        capture_output=True, text=True, cwd=ROOT, check=True,
    ).stdout.splitlines()  # fmt: skip
    assert out[0].split("\t")[:3] == ["case", "backend", "tasks"]  # the table first
    assert out[1].startswith("d75_phi0.100\tdpmfoam\t")
    measured = [x for x in out if x.startswith("d75_phi0.100: 2 steps of dpmfoam on ")]
    assert len(measured) == 1
    m = re.match(
        r"d75_phi0\.100: 2 steps of dpmfoam on (\d+) rank\(s\) from rest took (\S+) CPU-s per step "
        r"and rank against the model's (\S+) \((\S+)x; measured in \d+ s\)",
        measured[0],
    )
    assert m, measured[0]
    tasks, cpu, model, ratio = int(m[1]), float(m[2]), float(m[3]), float(m[4])
    assert tasks == _smoke()["solver"]["tasks"] and cpu > 0 and model > 0
    assert ratio == pytest.approx(cpu / model, rel=0.01)


def test_default_steps_aim_at_the_seconds_asked_for_within_10_to_400():
    cfg = _smoke()
    case = config.cases(cfg)[0]
    per = calibration.model_per_step(case, cfg, plan.plan_case(case, cfg).foam_subcycles)
    assert calibration.default_steps(case, cfg, seconds=20 * per) == 20
    assert calibration.default_steps(case, cfg, seconds=1e-9) == 10
    assert calibration.default_steps(case, cfg, seconds=1e9) == 400


@pytest.mark.parametrize("backend", ["dpmfoam", "mppic"])
def test_the_model_per_step_is_the_cost_models_own_figure(backend):
    """--measure's model figure per step and rank is what `coarsedrag cost` spends per fluid
    step (its core-hours over its fluid steps and ranks, a fixed-step scene): DPMFoam at the
    plan's collision sub-cycles, MPPICFoam at one particle step per fluid step."""
    cfg = _smoke(backend)
    case = config.cases(cfg)[0]
    est = cost.estimate_case(case, cfg)
    sub = plan.plan_case(case, cfg).foam_subcycles if backend == "dpmfoam" else 1.0
    assert sub > 1 or backend == "mppic"
    want = est.core_hours * 3600 / est.cfd_steps / int(cfg["solver"]["tasks"])
    assert calibration.model_per_step(case, cfg, sub) == pytest.approx(want, rel=1e-9)
