"""bench/froude_dependence.py, the script whose output answers the paper's Froude question in
the README: on two hand-made summaries with known K, f and kappa, the pair is named for what
changes between the scenes and every ratio it prints is the one the inputs imply."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def summary(fr: float, kappa: float, rows: list[tuple[float, float, float, float]]) -> dict:
    """A summary.json with a fitted kappa and per-width (filter_dp, f, K_dynamic, K_true)."""
    per_width = [
        {
            "case": "c",
            "Fr_p": fr,
            "filter_dp": w,
            "test_cells": 5,
            "f_delta": f,
            "K_dynamic_mean": kd,
            "K_dynamic_sd": 0.1,
            "K_true_mean": kt,
            "K_true_sd": 0.1,
            "snapshots": 10,
        }
        for w, f, kd, kt in rows
    ]
    fitted = [{"Fr_p": fr, "kappa": kappa, "kappa_lo": kappa - 0.1, "kappa_hi": kappa + 0.1,
               "baseline_divided": True}]  # fmt: skip
    return {"beyond": {"dynamic_kappa": {"per_width": per_width, "fitted_kappa": fitted}}}


def run(tmp_path: Path, scenes: dict[str, dict]) -> str:
    for name, data in scenes.items():
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps(data))
    out = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "froude_dependence.py"),
         *(str(tmp_path / n) for n in scenes)],
        capture_output=True, text=True, cwd=ROOT, check=True,
    )  # fmt: skip
    return out.stdout


def test_paper_design_pair_ratios(tmp_path):
    # `clusters` (50 um) and `clusters-fr88` (75 um) share the box in d_p: the paper's design.
    # The second width's filter_dp is written as a float sum would leave it (8.999... = 9).
    text = run(
        tmp_path,
        {
            "clusters": summary(26.2, 2.5, [(8.999999999999998, 0.2, 4.0, 16.0)]),
            "clusters-fr88": summary(88.6, 2.0, [(9.0, 0.05, 12.0, 48.0)]),
        },
    )
    assert "same box in d_p, as in the paper" in text
    assert "fitted kappa ratio 0.800" in text
    line = next(x for x in text.splitlines() if x.startswith("Delta_f = 9 d_p"))
    got = dict(re.findall(r"(K_dynamic ratio|K_true ratio|dynamic|true) ([0-9.]+)", line))
    assert float(got["K_dynamic ratio"]) == pytest.approx(3.0, abs=1e-3)
    assert float(got["K_true ratio"]) == pytest.approx(3.0, abs=1e-3)
    # K f(Delta): 12 * 0.05 / (4 * 0.2) = 0.75 and 48 * 0.05 / (16 * 0.2) = 0.75
    assert float(got["dynamic"]) == pytest.approx(0.75, abs=1e-3)
    assert float(got["true"]) == pytest.approx(0.75, abs=1e-3)


def test_control_pair_is_named_a_control(tmp_path):
    text = run(
        tmp_path,
        {
            "clusters-2l": summary(26.2, 2.5, [(9.0, 0.2, 4.0, 16.0)]),
            "clusters": summary(26.2, 2.6, [(9.0, 0.2, 5.0, 16.0)]),
        },
    )
    assert "same Fr_p, different box: the box's effect alone (a control)" in text
    assert "K f(Delta) ratio: dynamic 1.250, true 1.000" in text
