"""The tradeoff target: variants derived from any scene, errors against the reference, and a
real demo-size study through Snakemake (short schedule)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from coarsedrag import config, stages, tradeoff

from .conftest import needs_openfoam

ROOT = config.ROOT
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


@pytest.mark.parametrize("scene", ["demo", "smoke", "workstation", "paper"])
def test_derived_variants_are_valid_for_every_scene(scene):
    cfg = config.validate(config.load(scene))
    kinds = tradeoff.variants(cfg)  # validates each
    assert {"soft", "small_box", "coarse_grid", "seeds", "recomputed"} <= set(kinds)
    assert kinds["seeds"] == kinds["recomputed"] == "filter" and kinds["soft"] == "run"
    small = tradeoff.variant_config(cfg, "small_box")
    assert all(
        a < b for a, b in zip(small["domain"]["size_dp"], cfg["domain"]["size_dp"], strict=True)
    )
    coarse = tradeoff.variant_config(cfg, "coarse_grid")
    assert coarse["domain"]["cell_dp"] > cfg["domain"]["cell_dp"]
    for e in coarse["domain"]["size_dp"]:  # the coarser cell divides the box
        assert abs(e / coarse["domain"]["cell_dp"] - round(e / coarse["domain"]["cell_dp"])) < 1e-9


def test_a_null_knob_is_off():
    """An overlay switches a knob off with null (the DEM overlay drops box and grid)."""
    base = config.load("clusters-dem")
    cfg = config.validate(
        config.merge(base, config.load_yaml(ROOT / "bench" / "tradeoff-dem-knobs.yaml"))
    )
    kinds = tradeoff.variants(cfg)
    assert set(kinds) == {"mppic", "few_snapshots", "seeds", "recomputed"}
    assert kinds["mppic"] == "run" and kinds["few_snapshots"] == "subset"
    full = tradeoff.variants(config.validate(base))
    assert {"soft", "small_box", "coarse_grid"} <= set(full)  # on without the overlay
    cfg["tradeoff"]["knobs"]["box_factor"] = "small"
    with pytest.raises(config.ConfigError, match="box_factor"):
        config.validate(cfg)


def test_the_reuse_overlay_keeps_only_the_knobs_that_reuse_the_snapshots():
    """bench/tradeoff-reuse-knobs.yaml on `clusters` (hours per solver run): no variant runs
    the solver again."""
    base = config.load("clusters")
    cfg = config.validate(
        config.merge(base, config.load_yaml(ROOT / "bench" / "tradeoff-reuse-knobs.yaml"))
    )
    kinds = tradeoff.variants(cfg)
    assert kinds == {"few_snapshots": "subset", "seeds": "filter", "recomputed": "filter"}
    assert "run" in tradeoff.variants(config.validate(base)).values()  # on without it


def test_a_resumed_reference_costs_what_its_step_record_says(tmp_path):
    """A run resumed by a later invocation keeps only no-op benchmarks for the chunks it had
    done: the solver's CPU is then its per-step record's (every leg, the master's clock x the
    ranks); where the benchmarks hold more (start-up, decomposition), theirs."""
    run = tmp_path / "runs" / "d50_phi0.100"
    steps = run / "postProcessing" / "coarsedrag.steps"
    for start, rows in (("0", "0.1 10 11 1 0.1\n0.2 30 31 1 0.1\n"), ("0.2", "0.3 5 5 1 0.1\n")):
        (steps / start).mkdir(parents=True)
        (steps / start / "steps.dat").write_text("# Time ExecutionTime ClockTime n Co\n" + rows)
    for k in (0, 1):
        (run / f"processor{k}").mkdir()
    noop = tmp_path / "chunk1.tsv"
    noop.write_text("s\tcpu_time\n2.1\t1.9\n")
    assert tradeoff.recorded_cpu_seconds([run]) == pytest.approx(2 * (30 + 5))
    assert tradeoff.solver_cpu_seconds([noop], [run]) == pytest.approx(70.0)
    whole = tmp_path / "whole.tsv"
    whole.write_text("s\tcpu_time\n40\t75.5\n")
    assert tradeoff.solver_cpu_seconds([whole], [run]) == pytest.approx(75.5)
    assert tradeoff.solver_cpu_seconds([whole], [tmp_path / "never_run"]) == pytest.approx(75.5)


def test_kinds_and_bad_variants():
    assert tradeoff.kind_of({"analysis": {"mapping": "trilinear"}}) == "filter"
    assert tradeoff.kind_of({"schedule": {"snapshots": 2}}) == "subset"
    assert tradeoff.kind_of({"schedule": {"snapshots": 2, "warmup_tau": 1}}) == "run"
    with pytest.raises(tradeoff.TradeoffError, match="at least one"):
        tradeoff.kind_of({})
    cfg = config.validate(config.load("demo"))
    cfg["tradeoff"]["variants"] = {"wide": {"analysis": {"filter_cells": [99]}}}
    with pytest.raises(config.ConfigError, match="(?s)variant 'wide'.*wider than the domain"):
        tradeoff.variants(cfg)
    cfg["tradeoff"]["variants"] = {"more": {"schedule": {"snapshots": 9}}}
    with pytest.raises(tradeoff.TradeoffError, match="more than the reference"):
        tradeoff.variants(cfg)


def _analysis(d: Path, kappa: float, shift: float) -> Path:
    d.mkdir(parents=True)
    pd.DataFrame(
        {
            "method": ["eulerian", "parcel"],
            "direction": ["z", "z"],
            "n_p": [1, 8],
            "kappa": [kappa, 2 * kappa],
            "kappa_lo": [kappa - 0.1, 2 * kappa - 0.2],
            "kappa_hi": [kappa + 0.1, 2 * kappa + 0.2],
        }
    ).to_csv(d / "kappa.csv", index=False)
    phi = np.arange(0.0, 0.2, 0.02)
    pd.DataFrame(
        {
            "method": "eulerian",
            "direction": "z",
            "n_p": 1,
            "phi_lo": phi,
            "phi_hi": phi + 0.02,
            "intercept": 0.5 + shift,
            "intercept_lo": 0.45 + shift,
            "intercept_hi": 0.55 + shift,
            "reliable": True,
        }
    ).to_csv(d / "extrapolation.csv", index=False)
    widths = np.repeat([9.0, 15.0], len(phi))
    n = len(widths)
    pd.DataFrame(
        {
            "method": "eulerian",
            "direction": "z",
            "n_p": 1,
            "filter_dp": widths,
            "phi_lo": np.tile(phi, n // len(phi)),
            "phi_hi": np.tile(phi, n // len(phi)) + 0.02,
            "ratio": 0.6 + shift + 0.01 * widths,
            "ratio_lo": 0.55 + shift + 0.01 * widths,
            "ratio_hi": 0.65 + shift + 0.01 * widths,
            "reliable": True,
        }
    ).to_csv(d / "corrections.csv", index=False)
    return d


def test_compare_measures_errors_in_reference_halfwidths(tmp_path):
    ref = _analysis(tmp_path / "ref", 0.5, 0.0)
    near = _analysis(tmp_path / "near", 0.55, 0.02)
    far = _analysis(tmp_path / "far", 0.8, 0.2)
    table = tradeoff.compare(
        ref,
        {"near": near, "far": far},
        {"reference": (100.0, 10.0), "near": (50.0, 5.0), "far": (10.0, 1.0)},
        {"near": "run", "far": "run"},
        {"near": "a", "far": "b"},
    )
    r = table.set_index("setting")
    assert r.loc["reference", "kappa_abs_error"] == 0 and r.loc["reference", "cost_ratio"] == 1
    assert r.loc["near", "kappa_abs_error"] == pytest.approx(0.1)  # the parcel kappa: 2 x 0.05
    assert r.loc["near", "kappa_error_in_ref_halfwidths"] == pytest.approx(0.5)
    assert r.loc["far", "kappa_error_in_ref_halfwidths"] == pytest.approx(3.0)
    assert r.loc["far", "curve_error_in_ref_halfwidths"] == pytest.approx(4.0)
    assert r.loc["near", "curve_rms_error"] == pytest.approx(0.02)
    assert r.loc["near", "curve_error_in_ref_halfwidths"] == pytest.approx(0.4)
    assert r.loc["far", "cost_ratio"] == pytest.approx(0.1)
    # the curves at the variant's widths: same widths here, shifted by 0.02 and 0.2
    assert r.loc["near", "width_curve_rms_error"] == pytest.approx(0.02)
    assert r.loc["far", "width_curve_error_in_ref_halfwidths"] == pytest.approx(4.0)
    assert r.loc["near", "width_curve_points"] == 20
    text = tradeoff.verdicts(table)
    assert "near (a): saves 50 % CPU; within the reference's own 95 % uncertainty" in text
    assert "far (b): saves 90 % CPU; 4.0x the reference's 95 % half-width away" in text
    # a variant with curves but no kappa (a box too small for a Delta_f -> inf fit) is
    # judged on its curves, and says so
    nokappa = table.copy()
    nokappa.loc[nokappa.setting == "near", ["kappa_abs_error", "kappa_error_in_ref_halfwidths"]] = (
        float("nan")
    )
    text = tradeoff.verdicts(nokappa)
    assert (
        "near (a): saves 50 % CPU; within the reference's own 95 % uncertainty (on the curves "
        "alone: no kappa to compare)"
    ) in text
    assert "far (b): saves 90 % CPU; 4.0x the reference's 95 % half-width away" in text
    assert tradeoff.plot(nokappa, tmp_path / "nokappa.png").stat().st_size > 0  # it draws


def _two_forms(d: Path, a: tuple[float, float], b: tuple[float, float]) -> Path:
    """An analysis whose tables hold both Wen & Yu forms: (kappa, shift) ``a`` in form A,
    ``b`` in form B."""
    for form, (kappa, shift) in (("A", a), ("B", b)):
        _analysis(d / form, kappa, shift)
    d.mkdir(exist_ok=True)
    for name in ("kappa.csv", "extrapolation.csv", "corrections.csv"):
        frames = [pd.read_csv(d / f / name).assign(form=f) for f in ("A", "B")]
        pd.concat(frames).to_csv(d / name, index=False)
    return d


def test_a_recomputed_variant_is_compared_in_its_own_drags_form(tmp_path):
    """The authors' recomputed drag is Wen & Yu model A on a model-B solver: its corrections
    are read over model A (its one-cell filter gives 1 there), the reference's over B."""
    ref = _two_forms(tmp_path / "ref", a=(3.5, 0.3), b=(0.5, 0.0))
    rec = _two_forms(tmp_path / "rec", a=(0.5, 0.0), b=(0.9, -0.1))
    args = (
        ref,
        {"recomputed": rec},
        {"reference": (100.0, 10.0), "recomputed": (100.0, 5.0)},
        {"recomputed": "filter"},
        {"recomputed": "analysis.resolved_force = recomputed"},
    )
    table = tradeoff.compare(*args, form="B", forms={"recomputed": "A"}).set_index("setting")
    assert table.loc["recomputed", "kappa_abs_error"] == pytest.approx(0.0)
    assert table.loc["recomputed", "curve_rms_error"] == pytest.approx(0.0)
    assert table.loc["recomputed", "width_curve_rms_error"] == pytest.approx(0.0)
    assert list(table["form"]) == ["B", "A"]
    text = tradeoff.verdicts(table.reset_index())
    assert text[0].endswith(
        "(its corrections over Wen & Yu model A, its drag's; the reference's over B)"
    )
    # one form for both, as before: the variant's model-A drag over model B
    both_b = tradeoff.compare(*args, form="B").set_index("setting")
    assert both_b.loc["recomputed", "kappa_abs_error"] == pytest.approx(0.8)  # 2 x (0.9 - 0.5)
    # the form each setting is read in: its resolved drag's
    cfg = config.load("clusters-2l")
    assert stages.primary_form(cfg) == "B"
    assert stages.primary_form(tradeoff.variant_config(cfg, "recomputed")) == "A"
    assert stages.primary_form(tradeoff.variant_config(cfg, "no_surrogates")) == "B"
    assert stages.primary_form({**cfg, "backend": "cfdem"}) == "A"


def test_width_curves_are_compared_with_the_interpolated_reference():
    ref = pd.DataFrame(
        {
            "method": "eulerian",
            "direction": "z",
            "n_p": 1,
            "phi_lo": 0.1,
            "phi_hi": 0.12,
            "filter_dp": [9.0, 15.0],
            "ratio": [0.69, 0.75],
            "ratio_lo": [0.64, 0.70],
            "ratio_hi": [0.74, 0.80],
            "reliable": True,
        }
    )
    var = ref.iloc[:1].assign(filter_dp=[12.0], ratio=[0.75])
    rms, scaled, points = tradeoff._width_curve_errors(ref, var)
    assert points == 1 and rms == pytest.approx(0.03) and scaled == pytest.approx(0.6)
    outside = ref.iloc[:1].assign(filter_dp=[21.0])  # beyond the reference's widths: skipped
    assert tradeoff._width_curve_errors(ref, outside)[2] == 0
    # the one-cell filter is 1 by identity in the reference (a zero-width interval, up to
    # round-off): a variant off it (the recomputed convention) counts in the absolute error
    # but is not scaled by a 1e-16 half-width (that gave "1.2e14 half-widths" on clusters-small)
    one = ref.iloc[:1].assign(filter_dp=3.0, ratio=1.0, ratio_lo=1.0 - 1e-16, ratio_hi=1.0 + 1e-16)
    both = pd.concat([one, ref])
    var = pd.concat([one.assign(ratio=1.1), ref.iloc[:1].assign(ratio=0.74)])
    rms, scaled, points = tradeoff._width_curve_errors(both, var)
    assert points == 2 and rms == pytest.approx(np.sqrt((0.1**2 + 0.05**2) / 2))
    assert scaled == pytest.approx(1.0)  # the 9 d_p point alone: 0.05 / 0.05
    # with the filter widths in cells (as the analysis writes them) the one-cell filter is
    # the identity check, not compared at all
    cells = {"filter_cells": [1, 3, 5]}
    rms, scaled, points = tradeoff._width_curve_errors(both.assign(**cells), var.assign(
        filter_cells=[1, 3]))  # fmt: skip
    assert points == 1 and rms == pytest.approx(0.05) and scaled == pytest.approx(1.0)


CI_SCENE = """scene: tradeoffci
schedule:
  warmup_tau: 0.02
  snapshot_every_tau: 0.02
  snapshots: 3
analysis:
  min_bin_count: 1  # the demo box has too few independent filter volumes for the default
tradeoff:
  knobs:
    cell_factor: null  # DEM on coarser cells: its collision search cost as much as the rest
"""


@needs_openfoam
@pytest.mark.solver
@pytest.mark.workflow
def test_tradeoff_target_on_the_demo_box(tmp_path):
    """The demo box (24 x 24 x 48 d_p, 2 ranks) on a short schedule, every knob for real but
    the coarser grid: its DEM run took 85 s of the test's 245 (the collision search on cells
    holding ~2.4x the particles); the small box exercises the same path (a variant with its
    own geometry and fewer filter widths, kappa n/a), and the coarse grid's derived
    configuration is checked for every scene in test_derived_variants_are_valid_for_every_scene."""
    (tmp_path / "ci.yaml").write_text(CI_SCENE)
    r = subprocess.run(
        [
            SNAKEMAKE,
            "-s",
            str(ROOT / "Snakefile"),
            "-d",
            str(tmp_path),
            "--configfile",
            str(tmp_path / "ci.yaml"),
            "-c2",
            "tradeoff",
        ],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    out = tmp_path / "results/tradeoffci/tradeoff"
    table = pd.read_csv(out / "tradeoff.csv").set_index("setting")
    assert list(table.index) == [
        "reference",
        "mppic",
        "soft",
        "small_box",
        "few_snapshots",
        "seeds",
        "recomputed",
    ]
    assert (table["solver_cpu_s"] > 0).all() and (table["post_cpu_s"] > 0).all()
    ref = table.loc["reference"]
    assert ref["kappa_abs_error"] == 0 and ref["cost_ratio"] == 1
    assert table.loc["mppic", "solver_cpu_s"] < 0.5 * ref["solver_cpu_s"]  # no collisions
    assert table.loc["small_box", "solver_cpu_s"] < ref["solver_cpu_s"]
    assert table.loc["few_snapshots", "cost_ratio"] < 1
    assert table.loc["seeds", "post_cpu_s"] < ref["post_cpu_s"]
    assert table.loc["seeds", "solver_cpu_s"] == ref["solver_cpu_s"]  # reuses the snapshots
    # every variant's curves are comparable with the reference's; kappa where it has three
    # filter widths (the small box keeps two: its kappa is n/a)
    assert np.isfinite(table["width_curve_error_in_ref_halfwidths"]).all()
    assert (table["width_curve_points"] > 0).all()
    assert np.isnan(table.loc["small_box", "kappa_error_in_ref_halfwidths"])
    with_kappa = table.drop(index=["small_box"])
    assert np.isfinite(with_kappa["kappa_error_in_ref_halfwidths"]).all()
    assert (out / "tradeoff.png").stat().st_size > 10_000
    html = (out / "tradeoff.html").read_text()
    assert "few_snapshots" in html and "data:image/png;base64" in html


def test_a_variant_whose_solver_fails_is_a_row_not_a_lost_table(tmp_path, monkeypatch):
    """A setting that stalls the solver (MP-PIC without collision surrogates did, at 29 tau_p)
    keeps the table of every other setting: run -> filter -> analysis -> compare carry the
    solver's message, the row keeps its CPU cost and its errors are NaN."""
    from coarsedrag import stages
    from coarsedrag.runner import SolverError, SolverFailed

    cfg = config.validate(config.load("demo"))
    vcfg = tradeoff.variant_config(cfg, "small_box")
    calls = []

    def stalls(template, rundir, log, done, **kw):
        calls.append(rundir)
        raise SolverFailed(
            "stalled",
            "MPPICFoam stalled in x: no new time step for 600 s after t = 0.336 s; last "
            "Courant number mean 0.1, max 0.65. Stopped; the written times are kept.",
        )

    monkeypatch.setattr(stages, "generate_case", lambda *a, **k: None)
    monkeypatch.setattr(stages, "simulate", stalls)
    log = tmp_path / "run.log"
    with open(log, "w") as fh:
        result = tradeoff.run_variant(vcfg, tmp_path / "v", fh, tasks=1, mpi="mpirun")
    assert len(calls) == 1 and result["snapshots"] == []
    assert result["failed"].startswith("stalled: d") and "after t = 0.336 s" in result["failed"]
    assert "stalled" in log.read_text()
    (tmp_path / "snapshots.json").write_text(json.dumps(result))
    assert tradeoff.read_run(tmp_path / "snapshots.json") == result
    (tmp_path / "old.json").write_text(json.dumps(["a.h5"]))  # the format before failures
    assert tradeoff.read_run(tmp_path / "old.json") == {"snapshots": ["a.h5"], "failed": None}
    assert tradeoff.failed_of({"failed": result["failed"]}) == result["failed"]
    assert tradeoff.failed_of({"d50_phi0.100": ["x.parquet"]}) is None
    bad = tmp_path / "bad" / "analysis"
    tradeoff.write_failed_analysis(
        [bad / f"{n}.csv" for n in ("corrections", "extrapolation", "kappa")],
        bad.parent / "summary.json",
        result["failed"],
    )
    ref = _analysis(tmp_path / "ref", 0.5, 0.0)
    near = _analysis(tmp_path / "near", 0.55, 0.02)
    table = tradeoff.compare(
        ref,
        {"near": near, "bad": bad},
        {"reference": (100.0, 10.0), "near": (50.0, 5.0), "bad": (30.0, 0.1)},
        {"near": "run", "bad": "run"},
        {"near": "a", "bad": "b"},
        failed={"bad": json.loads((bad.parent / "summary.json").read_text())["failed"]},
    )
    r = table.set_index("setting")
    assert r.loc["near", "status"] == "ok" and r.loc["bad", "status"].startswith("stalled: ")
    assert r.loc["bad", "cost_ratio"] == pytest.approx(30.1 / 110)
    assert np.isnan(tradeoff.worst_error(r.loc[["bad"]].itertuples().__next__()))
    text = tradeoff.verdicts(table)
    assert (
        "bad (b): the solver stalled after 27 % of the reference's CPU: no result to compare "
        "(stalled: d75_phi0.100: MPPICFoam stalled in x: no new time step for 600 s after "
        "t = 0.336 s; last Courant number mean 0.1, max 0.65)"
    ) in text
    assert tradeoff.plot(table, tmp_path / "t.png").stat().st_size > 10_000

    def refused(template, rundir, log, done, **kw):  # a set-up error, not the setting's result
        raise SolverError(f"{rundir} holds a run of a different case set-up")

    monkeypatch.setattr(stages, "simulate", refused)
    with open(log, "w") as fh, pytest.raises(SolverError, match="different case set-up"):
        tradeoff.run_variant(vcfg, tmp_path / "v", fh, tasks=1, mpi="mpirun")
