"""bench/clusters_summary.py --from-copies: the README's clustered-scene numbers are printed
from the copies committed under bench/figures/ as from the results directory they came from."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import bench_script

ROOT = Path(__file__).resolve().parents[1]


def _module():
    return bench_script("clusters_summary")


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


def test_a_drive_log_copy_is_not_taken_for_a_case_check(tmp_path):
    """--copy writes <scene>_drive_<case>.json beside <scene>_<case>.json: only the latter is a
    case check, the former goes to the run directory."""
    import shutil

    mod = _module()
    figures = tmp_path / "figures"
    shutil.copytree(ROOT / "bench" / "figures", figures)
    (figures / "clusters-2l_drive_d50_phi0.100.json").write_text('{"corrections": []}')
    res = mod.results_from_copies(figures, "clusters-2l", tmp_path / "r")
    assert [p.name for p in (res / "checks").iterdir()] == ["d50_phi0.100.json"]
    assert (res / "runs" / "d50_phi0.100" / "coarsedrag.drive.json").is_file()


@pytest.mark.parametrize(
    "scene",
    [
        "clusters-small",
        "clusters-2l",
        "clusters-20tau",
        "clusters-38tau",
        "clusters",
        "clusters-fr88",
    ],
)
def test_the_committed_printout_is_what_the_script_prints_from_the_copies(scene):
    out = subprocess.run(
        [sys.executable, str(ROOT / "bench/clusters_summary.py"), scene,
         "--from-copies", str(ROOT / "bench/figures")],
        capture_output=True, text=True, check=True, cwd=ROOT,
    ).stdout  # fmt: skip
    assert out == (ROOT / "bench/figures" / f"{scene}_summary.txt").read_text()
