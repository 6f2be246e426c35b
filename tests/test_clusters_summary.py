"""bench/clusters_summary.py --from-copies: the README's clustered-scene numbers are printed
from the copies committed under bench/figures/ as from the results directory they came from."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _module():
    spec = importlib.util.spec_from_file_location(
        "clusters_summary", ROOT / "bench/clusters_summary.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_results_tree_is_built_from_the_committed_copies(tmp_path):
    mod = _module()
    res = mod.results_from_copies(ROOT / "bench" / "figures", "clusters-fr88", tmp_path)
    assert (res / "summary.json").is_file()
    assert (res / "checks" / "d75_phi0.100.json").is_file()
    assert len(list((res / "benchmarks" / "simulate").glob("d75_phi0.100.chunk*.tsv"))) == 7
    for name in ("corrections", "extrapolation", "kappa", "baseline"):
        assert (res / "analysis" / f"{name}.csv").is_file()
    # the scene's own files only: no clusters-small-psolid* file under clusters-small
    small = mod.results_from_copies(ROOT / "bench" / "figures", "clusters-small", tmp_path / "s")
    assert [p.name for p in (small / "checks").iterdir()] == ["d50_phi0.100.json"]


def test_a_scene_without_copies_is_refused(tmp_path):
    mod = _module()
    with pytest.raises(SystemExit, match="no committed copy of nosuchscene"):
        mod.results_from_copies(ROOT / "bench" / "figures", "nosuchscene", tmp_path)


def test_the_committed_printout_is_what_the_script_prints_from_the_copies():
    out = subprocess.run(
        [sys.executable, str(ROOT / "bench/clusters_summary.py"), "clusters-2l",
         "--from-copies", str(ROOT / "bench/figures")],
        capture_output=True, text=True, check=True, cwd=ROOT,
    ).stdout  # fmt: skip
    assert out == (ROOT / "bench/figures/clusters-2l_summary.txt").read_text()
