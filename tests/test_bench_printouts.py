"""The bench scripts whose printouts the README quotes from committed files: each committed
printout is what its script prints from the committed inputs, and each script's arithmetic is
checked on inputs with a known answer."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from .conftest import bench_script

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "bench" / "figures"


def _run(*args: str) -> str:
    out = subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=ROOT,
                         check=True)  # fmt: skip
    return out.stdout


@pytest.mark.parametrize(
    ("script", "args", "printout"),
    [
        ("restart_cost.py", ["show", "bench/figures/restart_cost"], "restart_cost.txt"),
        *[
            (
                "mppic_momentum.py",
                ["show", f"bench/figures/mppic_momentum_clusters{tag}.json"],
                f"mppic_momentum_clusters{tag}.txt",
            )
            for tag in ("", "_start", "-small")
        ],
        (
            "drag_transfer.py",
            ["show", "bench/figures/drag_transfer_clusters.json"],
            "drag_transfer_clusters.txt",
        ),
        (
            "restart_cost.py",
            ["show", "bench/figures/restart_cost_clustered"],
            "restart_cost_clustered.txt",
        ),
        (
            "restart_cost.py",
            ["show", "bench/figures/restart_cost_small"],
            "restart_cost_small.txt",
        ),
        ("restart_cost.py", ["workflow", "bench/figures/restart_every"], "restart_every.txt"),
        (
            "restart_cost.py",
            ["workflow", "bench/figures/restart_every_2l"],
            "restart_every_2l.txt",
        ),
        (
            "restart_cost.py",
            ["show", "bench/figures/restart_cost_repeat"],
            "restart_cost_repeat.txt",
        ),
        (
            "restart_cost.py",
            ["workflow", "bench/figures/restart_every_clusters"],
            "restart_every_clusters.txt",
        ),
        *[
            (
                "solver_profile.py",
                [
                    "compare",
                    f"bench/figures/solver_profile/clusters_leg{leg}_late.txt",
                    f"bench/figures/solver_profile/clusters_leg{leg}_early.txt",
                ],
                f"solver_profile_leg{leg}.txt",
            )
            for leg in ("0.174", "0.127")
        ],
        ("restart_cost.py", ["show", "bench/figures/restart_cost_sort"], "restart_cost_sort.txt"),
        (
            "restart_cost.py",
            ["show", "bench/figures/restart_cost_saturated", "--scene", "clusters"],
            "restart_cost_saturated.txt",
        ),
        (
            "restart_cost.py",
            ["show", "bench/figures/restart_cost_saturated_long", "--scene", "clusters"],
            "restart_cost_saturated_long.txt",
        ),
        *[
            (
                "machine_monitor.py",
                ["summary", f"bench/figures/machine_monitor_clusters{tag}.tsv"],
                f"machine_monitor_clusters{tag}.txt",
            )
            for tag in ("", "_ext1", "_ext2", "_small_box")
        ],
        ("grid_dependence.py", [], "grid_dependence.txt"),
        # the grid controls' files sit beside these scripts' inputs: neither takes them up
        ("psolid_controls.py", [], "psolid_controls.txt"),
        ("realizations.py", [], "realizations.txt"),
        ("method_split.py", [], "method_split.txt"),
        ("window_drift.py", [], "window_drift.txt"),
        ("window_drift.py", ["--group", "1l"], "window_drift_1l.txt"),
        ("startup_transient.py", [], "startup_transient.txt"),
        # the clusters rerun of 2026-12-24: its summary, its cost against the model, the machine
        (
            "clusters_summary.py",
            ["clusters", "--from-copies", "bench/figures/clusters_run2"],
            "clusters_run2/clusters_summary.txt",
        ),
        (
            "cost_calibration.py",
            [
                "--figures",
                "bench/figures/clusters_run2",
                "clusters",
                "--measured",
                "bench/figures/cost_measure_2026-12-24.txt",
            ],
            "clusters_run2/cost_calibration.txt",
        ),
        (
            "machine_monitor.py",
            ["summary", "bench/figures/machine_monitor_clusters_run2.tsv"],
            "machine_monitor_clusters_run2.txt",
        ),
        (
            "machine_monitor.py",
            ["summary", "bench/figures/machine_monitor_clusters_coarse_grid.tsv"],
            "machine_monitor_clusters_coarse_grid.txt",
        ),
        (
            "tradeoff_kappa.py",
            ["--from-copies", "bench/figures/clusters_run2/tradeoff"],
            "clusters_run2/tradeoff.txt",
        ),
        (
            "tradeoff_kappa.py",
            ["--from-copies", "bench/figures/clusters_tradeoff"],
            "clusters_tradeoff.txt",
        ),
        (
            "tradeoff_kappa.py",
            ["--from-copies", "bench/figures/clusters-2l-seed6_tradeoff"],
            "clusters-2l-seed6_tradeoff.txt",
        ),
        (
            "tradeoff_kappa.py",
            ["--from-copies", "bench/figures/clusters-2l-seed5_tradeoff"],
            "clusters-2l-seed5_tradeoff.txt",
        ),
        (
            "tradeoff_kappa.py",
            ["--from-copies", "bench/figures/clusters-small-seed2_tradeoff"],
            "clusters-small-seed2_tradeoff.txt",
        ),
    ],
)
def test_the_committed_printout_is_what_the_script_prints(script, args, printout):
    if not (FIGURES / printout).is_file():
        pytest.fail(f"bench/figures/{printout} is not committed")
    assert _run(f"bench/{script}", *args) == (FIGURES / printout).read_text()


def test_restart_cost_leaves_out_each_legs_first_step_and_counts_increments(tmp_path):
    mod = bench_script("restart_cost")
    head = "# Time  ExecutionTime [CPU-s]  ClockTime [s]  collision sub-cycles  Courant max\n"
    # leg 0: start-up 10 s, then 1 s per step; leg 1: start-up 7 s, then 2 s per step
    (tmp_path / "legs2_0.dat").write_text(head + "1 10 11 1 0.1\n2 11 12 1 0.2\n3 12 13 1 0.2\n")
    (tmp_path / "legs2_1.dat").write_text(head + "4 7 7 1 0.3\n5 9 9 1 0.3\n6 11 11 1 0.4\n")
    t, cpu, wall, co = mod.per_step([tmp_path / "legs2_0.dat", tmp_path / "legs2_1.dat"])
    np.testing.assert_array_equal(t, [2, 3, 5, 6])
    np.testing.assert_array_equal(cpu, [1, 1, 2, 2])
    np.testing.assert_array_equal(wall, [1, 1, 2, 2])
    (tmp_path / "legs1_0.dat").write_text(
        head + "".join(f"{i} {i} {i} 1 0.2\n" for i in range(1, 8))
    )
    lines = subprocess.run(
        [sys.executable, str(ROOT / "bench/restart_cost.py"), "show", str(tmp_path),
         "--windows", "2"], capture_output=True, text=True, check=True,
    ).stdout.splitlines()  # fmt: skip
    assert "legs1 (1 leg(s), 6 steps): CPU-s per step and rank 1.000" in lines[1]
    assert "legs2 (2 leg(s), 4 steps): CPU-s per step and rank 1.500" in lines[3]
    assert "fifth): 1.000 -> 1.000, 2.000 -> 2.000; each leg's first step, start-up " in lines[4]
    assert lines[4].endswith("included: 10.00, 7.00 CPU-s")
    assert lines[5].endswith("the others on 2): legs1 2.000, legs2 3.000")
    assert lines[6] == "against legs1: legs2 1.500x"


def test_restart_cost_workflow_sums_the_chunks_and_counts_the_starts(tmp_path):
    """Two copied runs: one start of 4 steps (10 CPU-s), against two starts of 2 steps each
    (3 and 4 CPU-s) in two chunks; wall and CPU from the benchmarks, summed over chunks."""
    mod = bench_script("restart_cost")
    head = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    steps = "# Time  ExecutionTime [CPU-s]  ClockTime [s]  collision sub-cycles  Courant max\n"
    a, b = tmp_path / "a-one", tmp_path / "b-two"
    a.mkdir(), b.mkdir()
    (a / "x.chunk1.tsv").write_text(head + "100\t0:01:40\t1\t1\t1\t1\t1\t1\t1\t200\n")
    (a / "steps_0.dat").write_text(
        steps + "".join(f"{i} {2.5 * i} {i} 1 0.1\n" for i in (1, 2, 3, 4))
    )
    for k in (1, 2):
        (b / f"x.chunk{k}.tsv").write_text(head + "40\t0:00:40\t1\t1\t1\t1\t1\t1\t1\t70\n")
    (b / "steps_0.dat").write_text(steps + "1 1 1 1 0.1\n2 3 2 1 0.1\n")
    (b / "steps_2.dat").write_text(steps + "3 2 1 1 0.1\n4 4 2 1 0.1\n")
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        mod.workflow(tmp_path)
    lines = out.getvalue().splitlines()
    assert lines[1].startswith(
        "a-one: 100 s wall, 200 CPU-s (benchmarks of 1 chunk(s)); 1 solver starts, 4 "
    )
    assert lines[1].endswith("2.500 CPU-s per step and rank (start-ups included)")
    assert lines[2].startswith(
        "b-two: 80 s wall, 140 CPU-s (benchmarks of 2 chunk(s)); 2 solver starts, 4 "
    )
    assert lines[3] == "against a-one: b-two wall 0.800x, CPU 0.700x, per step 0.700x"


def test_restart_cost_workflow_sets_a_run_still_going_beside_the_model_where_it_is(tmp_path):
    """A run copied with its configuration before its end: no whole-run ratio (the model's
    total against the finished chunks' benchmarks would mean nothing), its chunk up to the
    time reached against the model's share of that span."""
    import contextlib
    import io
    import json

    from coarsedrag import config, cost
    from coarsedrag.cases.plan import plan_case

    mod = bench_script("restart_cost")
    cfg = config.validate(config.load("clusters-small"))
    (case,) = config.cases(cfg)
    plan = plan_case(case, cfg)
    d = tmp_path / "clusters-small"
    d.mkdir()
    (d / "config.json").write_text(json.dumps(cfg))
    est = cost.estimate(case, cfg, plan)
    (d / "cost.json").write_text(json.dumps({"core_hours": est.core_hours, "tasks": 2}))
    n = plan.total_steps // 2  # half the run, at 3 s a step
    rows = "".join(f"{(i + 1) * plan.dt:.12g} {i + 1} {3.0 * (i + 1)} 1 0.1\n" for i in range(n))
    (d / "steps_0.dat").write_text("# Time ExecutionTime ClockTime sub Courant\n" + rows)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        mod.workflow(tmp_path)
    lines = out.getvalue().splitlines()
    half = f"{n * plan.dt / case.tau_p:.3g} of {plan.end_time / case.tau_p:.3g} tau_p"
    assert lines[1].endswith(f"copied while still going ({half}): its chunks below")
    assert "measured" not in lines[1]
    (m,) = cost.modelled_wall_s(case, cfg, plan, [n * plan.dt])
    assert f"still going): record {3.0 * n:.0f} s in {n} steps, model {m:.0f} s" in lines[3]
    assert f"({3.0 * n / m:.2f}x)" in lines[3]


def test_restart_cost_copies_only_the_start_time_of_a_run(tmp_path):
    """--from-time: the run's set-up and that one written time (processor directories on
    2 ranks, the reconstructed case on 1), never its per-step records."""
    mod = bench_script("restart_cost")
    run = tmp_path / "run"
    for where in ("", "processor0/", "processor1/"):
        for t in ("0", "0.1", "0.2"):
            (run / f"{where}{t}/lagrangian").mkdir(parents=True)
        (run / f"{where}constant").mkdir(parents=True)
    (run / "system").mkdir()
    (run / "postProcessing/steps").mkdir(parents=True)
    mod.copy_from(run, "0.1", tmp_path / "two", 2)
    assert sorted(p.name for p in (tmp_path / "two/processor0").iterdir()) == ["0.1", "constant"]
    assert not (tmp_path / "two/postProcessing").exists()
    assert not (tmp_path / "two/0.2").exists()
    mod.copy_from(run, "0.2", tmp_path / "one", 1)
    assert not (tmp_path / "one/processor0").exists() and (tmp_path / "one/0.2").is_dir()
    with pytest.raises(SystemExit, match="no such written time"):
        mod.copy_from(run, "0.3", tmp_path / "none", 2)


def test_solver_profile_turns_shares_into_seconds_per_step(tmp_path):
    """Two flat profiles: an old window at 2 s a step, a new one at 1.5 s; a symbol's share
    times the window's wall per step is its cost per step; unnamed addresses are told apart
    by their library."""
    import contextlib
    import io

    mod = bench_script("solver_profile")
    old, new = tmp_path / "old.txt", tmp_path / "new.txt"
    old.write_text(
        "# leg 0.1: steps 150-160\n# wall_per_step 2\n"
        "50.00\tlibA.so\tFoam::add\n25.00\tlibA.so\t0x10\n25.00\tlibB.so\t0x10\n"
    )
    new.write_text(
        "# leg 0.2: steps 20-30\n# wall_per_step 1.5\n"
        "40.00\tlibA.so\tFoam::add\n40.00\tlibA.so\t0x10\n20.00\tlibB.so\t0x10\n"
    )
    per, cost, head = mod.read_profile(old)
    assert per == 2.0 and head == "leg 0.1: steps 150-160"
    assert cost == {"Foam::add": 1.0, "libA.so 0x10": 0.5, "libB.so 0x10": 0.5}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        mod.compare(old, new, top=2)
    lines = out.getvalue().splitlines()
    assert lines[2] == "wall per step: old 2.000 s, new 1.500 s (0.750x)"
    assert lines[4].endswith("Foam::add") and "-0.4000" in lines[4]  # 1.0 -> 0.6
    assert lines[5].endswith("libB.so 0x10") and "-0.2000" in lines[5]  # 0.5 -> 0.3
    assert lines[-1] == "old less new: +0.500 s per step, of which these 2 symbols +0.600 s"


def test_grid_dependence_exponent_tells_a_grid_set_size_from_a_physical_one():
    mod = bench_script("grid_dependence")
    base = {"cell": 3.0, "across": 6.0, "along": 9.0}
    grid_set = {"cell": 5.0, "across": 10.0, "along": 15.0}  # the same cells across
    physical = {"cell": 5.0, "across": 6.0, "along": 9.0}  # the same d_p
    assert mod.exponent(base, grid_set, "across") == pytest.approx(1.0)
    assert mod.exponent(base, physical, "along") == pytest.approx(0.0, abs=1e-12)


def test_redraw_changes_nothing_once_the_rule_is_applied(tmp_path):
    """The committed tables already carry the reliability rule: redrawing them flags no bin
    and leaves every table as it is."""
    figures = tmp_path / "figures"
    figures.mkdir()
    for f in FIGURES.glob("clusters-2l_*"):
        shutil.copy(f, figures / f.name)
    before = {n: (figures / f"clusters-2l_{n}.csv").read_text()
              for n in ("corrections", "closure_correction")}  # fmt: skip
    out = _run("bench/redraw_figures.py", "clusters-2l", "--figures", str(figures))
    assert "== clusters-2l: 0 bin(s) change their flag; 6 with enough filter volumes" in out
    corr = pd.read_csv(figures / "clusters-2l_corrections.csv")
    assert corr["determined"].dtype == bool and corr["reliable"].dtype == bool
    for n, text in before.items():
        assert (figures / f"clusters-2l_{n}.csv").read_text() == text


def test_redraw_flags_an_undetermined_bin_and_refuses_one_the_limit_uses(tmp_path):
    mod = bench_script("redraw_figures")
    figures = tmp_path / "figures"
    figures.mkdir()
    for f in FIGURES.glob("clusters-2l_*"):
        shutil.copy(f, figures / f.name)
    corr = pd.read_csv(figures / "clusters-2l_corrections.csv")
    ext = pd.read_csv(figures / "clusters-2l_extrapolation.csv")
    used = ext[ext["reliable"].astype(bool)].iloc[0]
    row = (
        (corr["method"] == used["method"]) & (corr["form"] == used["form"])
        & (corr["n_p"] == used["n_p"]) & (corr["phi_lo"] == used["phi_lo"])
        & (corr["filter_dp"] == float(used["widths_dp"].split(",")[-1]))
    )  # fmt: skip
    assert row.sum() == 1
    corr.loc[row, ["ratio_lo", "ratio_hi"]] = [-5.0, 5.0]  # an interval across the axis
    corr.to_csv(figures / "clusters-2l_corrections.csv", index=False)
    with pytest.raises(SystemExit, match="change the extrapolation"):
        mod.redraw("clusters-2l", figures)
    assert pd.read_csv(figures / "clusters-2l_corrections.csv")["reliable"][row].all()


def _monitor_rows(mod, legs):
    """A machine_monitor record: per leg a list of (wall s per step, compute probe ms)."""
    lines = ["# synthetic", "\t".join(mod.COLUMNS)]
    t = 0.0
    for leg, course in legs.items():
        steps, clock = 0, 0.0
        for wall, probe in course:
            steps += 10
            clock += 10 * wall
            t += 20.0
            row = dict.fromkeys(mod.COLUMNS, "0")
            row.update(unix_s=f"{t}", leg=leg, leg_steps=str(steps), leg_clock_s=f"{clock}",
                       ranks="2", rss_mb="400", probe_compute_ms=f"{probe}",
                       probe_memory_ms="20", steal_pct="1")  # fmt: skip
            lines.append("\t".join(row[c] for c in mod.COLUMNS))
    return "\n".join(lines) + "\n"


def test_machine_monitor_summary_sets_wall_per_step_beside_the_probes(tmp_path):
    mod = bench_script("machine_monitor")
    # leg 0.1: the solver slows 1 -> 2 s per step while the compute probe stays at 20 ms;
    # leg 0.2: both slow together (a slower machine)
    slow = [(1.0 + i / 8, 20.0) for i in range(9)]
    both = [(1.0 + i / 8, 20.0 * (1.0 + i / 8)) for i in range(9)]
    rec = tmp_path / "m.tsv"
    rec.write_text(_monitor_rows(mod, {"0.1": slow, "0.2": both}))
    ivs = mod.intervals(mod.read(rec))
    # the first sample of each leg opens it: 8 intervals per leg, none across legs
    assert len(ivs) == 16 and {iv["leg"] for iv in ivs} == {"0.1", "0.2"}
    assert ivs[0]["wall_per_step"] == pytest.approx(1.125)
    out = mod.summary(rec)
    leg1 = next(ln for ln in out.splitlines() if ln.startswith("leg 0.1:"))
    leg2 = next(ln for ln in out.splitlines() if ln.startswith("leg 0.2:"))
    assert "compute probe 20.0 -> 20.0 ms (1.00x)" in leg1
    assert "(1.00x)" not in leg2.split("compute probe")[1].split(";")[0]
    assert "wall/step 1.19 -> 1.94 s (1.63x)" in leg1
    # the probes' median is 21.25 ms: leg 0.2's is above 1.2x that from its 4th interval on
    assert "median 21.25 ms, 20.00-40.00; 6 of 16 intervals above 1.2x its median (27.50" in out
    fast = [1.0 + i / 8 for i in range(1, 9)] + [1.125, 1.25]
    slow = [1.0 + i / 8 for i in range(3, 9)]
    assert f"fast {np.mean(fast):.2f} s, slow {np.mean(slow):.2f} s" in out
    assert "fast-probe intervals only: 0.1 1.56, 0.2 1.19" in out
    bad = tmp_path / "bad.tsv"
    bad.write_text("a\tb\n1\t2\n")
    with pytest.raises(SystemExit, match="not a machine_monitor record"):
        mod.read(bad)


def test_machine_monitor_record_stops_without_a_solver_and_keeps_what_exists(tmp_path, capsys):
    mod = bench_script("machine_monitor")
    out = tmp_path / "rec.tsv"
    mod.record(tmp_path, out, every=0.01, max_hours=0.01)
    rows = mod.read(out)
    # no solver ran: three idle samples, then it stops, saying why; the probes were timed
    assert len(rows) == 3 and all(r["ranks"] == "0" and r["leg"] == "-" for r in rows)
    said = f"stopped: no solver running in {tmp_path} for 3 samples in a row"
    assert out.read_text().splitlines()[-1].startswith(f"# {said}")
    assert said in capsys.readouterr().out
    assert all(float(r["probe_compute_ms"]) > 0 and float(r["probe_memory_ms"]) > 0 for r in rows)
    with pytest.raises(SystemExit, match="exists"):
        mod.record(tmp_path, out, every=0.01, max_hours=0.01)
    assert len(mod.read(out)) == 3


def test_tradeoff_kappa_sets_each_method_beside_the_reference(tmp_path):
    """Per method and n_p: the variant's kappa minus the reference's, the bins of each, and
    no interval said as such (fitting.Interval below its degrees of freedom)."""
    mod = bench_script("tradeoff_kappa")
    cols = "method,form,baseline_divided,n_p,kappa,kappa_lo,kappa_hi,n_bins\n"
    (tmp_path / "reference_kappa.csv").write_text(
        cols + "eulerian,B,False,1,3.0,2.9,3.1,8\neulerian,B,True,1,9.0,8.0,10.0,8\n"
        "eulerian,A,False,1,7.0,6.0,8.0,8\n"
    )
    (tmp_path / "few_kappa.csv").write_text(cols + "eulerian,B,False,1,2.5,,,6\n")
    row = (
        "setting,knob,status,cost_ratio,kappa_abs_error,kappa_error_in_ref_halfwidths,"
        "curve_rms_error,curve_error_in_ref_halfwidths,curve_bins,width_curve_rms_error,"
        "width_curve_error_in_ref_halfwidths,width_curve_points\n"
        "reference,reference scene,ok,1,0,0,0,0,3,0,0,9\n"
        "few,schedule.snapshots = 5,ok,0.9,0.5,5,0.1,1,2,0.1,1,8\n"
    )
    (tmp_path / "tradeoff.csv").write_text(row)
    text = mod.show(tmp_path)
    assert "eulerian n_p=1: kappa 3.000 [2.900, 3.100] from 8 bins\n" in text
    assert (
        "eulerian n_p=1: kappa 2.500 (no interval: too few independent snapshots) from 6 "
        "bins; against the reference -0.500 (reference from 8 bins)"
    ) in text
    assert "9.0" not in text and "7.0" not in text  # model B, not divided, only
    # a table with the forms (2026-12-24 on): a setting compared in another form than the
    # reference's (the recomputed drag, model A) has its kappa read in that form, and says so
    (tmp_path / "rec_kappa.csv").write_text(
        cols + "eulerian,A,False,1,2.6,2.5,2.7,8\neulerian,B,False,1,2.9,2.8,3.0,8\n"
    )
    lines = row.splitlines()
    lines[0] += ",form"
    lines[1:] = [x + ",B" for x in lines[1:]] + ["rec,recomputed,ok,1,0.4,4,0.1,1,2,0.1,1,8,A"]
    (tmp_path / "tradeoff.csv").write_text("\n".join(lines) + "\n")
    text = mod.show(tmp_path)
    assert (
        "  kappa and corrections over Wen & Yu model A, the form of this setting's resolved "
        "drag (the reference's: model B)\n"
        "  eulerian n_p=1: kappa 2.600 [2.500, 2.700] from 8 bins; against the reference -0.400"
    ) in text


def test_tradeoff_kappa_sets_a_variants_solver_run_beside_the_cost_model(tmp_path):
    """The per-step records of a run variant summed over its solver starts (ExecutionTime and
    ClockTime count from each start), set beside the model's wall time without its safety
    factor (core-hours over the ranks)."""
    mod = bench_script("tradeoff_kappa")
    steps = tmp_path / "trade" / "small_box" / "runs" / "c" / "postProcessing" / "coarsedrag.steps"
    for start, rows in {
        "0": "0.1 1.0 1.2 1 0.1\n0.2 2.0 2.5 1 0.1\n",
        "0.2": "0.3 1.5 1.5 1 0.2\n",
    }.items():
        (steps / start).mkdir(parents=True)
        (steps / start / "steps.dat").write_text("# Time Exec Clock sub Co\n" + rows)
    record = mod.solver_record(tmp_path / "trade" / "small_box")
    assert record == {"wall_s": 4.0, "cpu_s_rank0": 3.5, "steps": 3, "starts": 2}
    assert mod.solver_record(tmp_path / "trade" / "seeds") is None
    record["model"] = {"core_hours": 4.0 / 3600 * 2 / 2, "tasks": 2, "cfd_steps": 6, "safety": 1.5}
    line = mod.solver_line(record)
    assert "4 s wall, 4 CPU-s on rank 0, 3 fluid steps in 2 solver starts" in line
    assert "without its 1.5 safety factor 2 s in 6 steps: measured/model 2.00 (steps 0.50)" in line
    # a run that stalled or died is set beside the model's whole run, without a ratio
    line = mod.solver_line(record, whole=False)
    assert line.endswith(
        "2 solver starts (per-step record) until it stopped; the cost model's whole run "
        "without its 1.5 safety factor: 2 s in 6 steps (no ratio: the run did not end)"
    )


def _realization(
    figures: Path,
    scene: str,
    eulerian_9: float,
    half: float = 0.05,
    kappa: float | None = None,
    reliable: bool = True,
    slip: float = 1.0,
    drift: float = 0.01,
) -> None:
    """A committed run's case check and correction table as bench/realizations.py reads them:
    every quantity 1 but the Eulerian correction at 9 d_p, ``eulerian_9`` +- ``half``; the
    check's slip drift ``drift`` (steady below 5 %)."""
    import json

    het = [{"filtered": [{"width": w, "ratio": 1.0} for w in (3, 5, 7)],
            "structure_lateral_cells": 1.0, "slip_over_wen_yu": slip}] * 2  # fmt: skip
    (figures / f"{scene}_d50_phi0.100.json").write_text(
        json.dumps(
            {
                "heterogeneity": het,
                "drag_over_weight": [1.0, 1.0],
                "steady": drift < 0.05,
                "drift": drift,
            }
        )  # fmt: skip
    )
    rows = [
        dict(
            form="B",
            n_p=1,
            phi_lo=0.1,
            phi_hi=0.12,
            filter_dp=w,
            method=m,
            reliable=True,
            ratio=r,
            ratio_lo=r - half,
            ratio_hi=r + half,
        )  # fmt: skip
        for m in ("eulerian", "lagrangian")
        for w in (9.0, 15.0, 21.0)
        for r in [eulerian_9 if (m, w) == ("eulerian", 9.0) else 1.0]
    ]
    rows.append({**rows[0], "phi_lo": 0.12, "phi_hi": 0.14, "ratio": 9.0})  # another bin
    rows.append({**rows[0], "form": "A", "ratio": 9.0})  # the other drag form
    rows.append({**rows[0], "n_p": 8, "ratio": 9.0})  # parcels
    for r in rows:
        r["reliable"] = reliable
    pd.DataFrame(rows).to_csv(figures / f"{scene}_corrections.csv", index=False)
    if kappa is not None:  # kappa of both methods, +- 0.1 (divided: kappa + 1); form A: 0
        pd.DataFrame(
            [
                dict(
                    method=m,
                    form=f,
                    n_p=1,
                    baseline_divided=d,
                    kappa=kappa + d if f == "B" else 0.0,
                    kappa_lo=kappa - 0.1,
                    kappa_hi=kappa + 0.1,
                )
                for m in ("eulerian", "lagrangian")
                for f in ("A", "B")
                for d in (False, True)
            ]
        ).to_csv(figures / f"{scene}_kappa.csv", index=False)


def test_realizations_sets_the_spread_between_runs_against_one_runs_interval(tmp_path):
    (tmp_path / "realizations").mkdir()
    _realization(tmp_path, "clusters-small", 0.40)
    _realization(tmp_path / "realizations", "clusters-small-seed2", 0.44)
    _realization(tmp_path / "realizations", "clusters-small-seed3", 0.60, reliable=False)
    _realization(tmp_path, "clusters-small-nolimit", 0.60)
    _realization(tmp_path / "realizations", "clusters-small-nolimit-seed2", 0.70)
    _realization(tmp_path / "realizations", "clusters-small-other", 5.0)  # not a seed: left out
    _realization(tmp_path, "clusters-small-psolid1", 0.80)
    out = _run("bench/realizations.py", "--figures", str(tmp_path)).splitlines()
    assert out[1] == "== scene (clusters-small): 3 realization(s), seeds 1, 2, 3"
    line = next(x for x in out if x.startswith("   eulerian 9 d_p: 0.400"))
    assert "0.400 [0.350, 0.450]; 0.440 [0.390, 0.490]; 0.600 [0.550, 0.650]* |" in line
    # sd 0.106 between runs against a half-width of 0.05 (sd 0.0255): 4.15, its chi-square
    # range over 2 degrees of freedom 2.16-26.07; no run's interval holds the mean of the
    # other two (the 0.44 run's would hold the mean of all three, 0.48)
    assert line.endswith(
        "| mean 0.480, sd between runs 0.106, rms 95 % half-width 0.050 (runs' 0.050-0.050), "
        "sd / (half-width / 1.96) 4.15 (95 %: 2.16-26.07); 0 of 3 intervals hold the others' mean"
    )
    # Welch: 0.65 - 0.48 over sqrt(0.0112 / 3 + 0.005 / 2) = 0.0790
    # and its share of the scene's mean: 0.17 / 0.48
    assert "   eulerian 9 d_p: +0.170 (+2.2 standard errors), +35.4 % of scene's mean" in out
    assert (
        "   drag / weight: +0.000 (no spread between runs to set it against), +0.0 % of "
        "scene's mean" in out
    )
    # psolid1 against the scene: (0.8 - 0.48) / (0.106 sqrt(4 / 3)) = 2.6 prediction sds
    assert "   eulerian 9 d_p: 0.800 (+2.6)" in out
    assert "== clusters-2l: no committed run" in out
    # a box with a kappa reads it (form B, not baseline-divided) with its interval; the
    # 2 L box's own run is set beside its seeds, not among them
    _realization(tmp_path / "realizations", "clusters-2l-seed2", 0.5, kappa=2.0, slip=2.0)
    _realization(
        tmp_path / "realizations", "clusters-2l-seed3", 0.5, kappa=3.0, slip=3.0, drift=0.191
    )
    _realization(tmp_path, "clusters-2l", 0.5, kappa=4.0)
    # a run whose corrections have no interval (too few independent snapshots): NaN bounds
    _realization(tmp_path / "realizations", "clusters-2l-seed4", 0.5, math.nan, kappa=2.5, slip=2.4)
    # a control group of one run is set against the seeds' spread in prediction sds
    _realization(tmp_path / "realizations", "clusters-2l-dampingonly-seed6", 0.5, kappa=3.5)
    out = _run("bench/realizations.py", "--figures", str(tmp_path)).splitlines()
    assert "== seeds 2-6 (clusters-2l): 3 realization(s), seeds 2, 3, 4" in out
    # kappa follows the slip across the runs (r 0.99: 2, 3, 2.5 against 2, 3, 2.4); the
    # corrections, the same in every run, have no correlation; the 1 L box's slip is the
    # same in every run: no line there
    line = next(x for x in out if x.startswith("   correlation with the slip across the 3 runs"))
    assert "eulerian 9 d_p +nan" in line
    # the critical |r| for three runs: t(0.975, 1) = 12.706, r = t / sqrt(t^2 + 1)
    assert line.endswith(
        "kappa eulerian +0.99, kappa lagrangian +0.99 (|r| above 0.997 is significant at 5 %)"
    )
    assert sum(x.startswith("   correlation with the slip") for x in out) == 1
    # the case check's verdict on each run's slip: the drifting run is counted and shown
    assert (
        "   case check: steady over the snapshots in 2 of 3 runs (slip drift 1.0 %; 19.1 %; "
        "1.0 %; steady below 5 %)" in out
    )
    at = out.index(
        "== damping only minus seeds 2-6: difference of the means (prediction sds of its runs)"
    )
    # (3.5 - 2.5) / (0.5 sqrt(4 / 3)) = 1.7
    assert (
        "   kappa eulerian: +1.000 (+1.7 prediction sds), +40.0 % of seeds 2-6's mean" in out[at:]
    )
    assert not any(x.startswith("== isotropy only") for x in out)  # no run: no group
    # (4 - 2.5) / (0.5 sqrt(4 / 3)) = 2.6 prediction sds
    assert "   kappa eulerian: 4.000 (+2.6)" in out
    assert "   kappa lagrangian divided: 5.000 (+2.6)" in out
    line = next(x for x in out if x.startswith("   kappa eulerian: 2.000 [1.900, 2.100]; 3.000"))
    # sd 0.5 against a half-width of 0.1: 9.80; only the 2.5 run's interval holds the others'
    assert line.endswith(
        "| mean 2.500, sd between runs 0.500, rms 95 % half-width 0.100 (runs' 0.100-0.100), "
        "sd / (half-width / 1.96)"
        " 9.80 (95 %: 5.10-61.59); 1 of 3 intervals hold the others' mean"
    )
    # the run without an interval is left out of the half-widths and the count, and said so
    line = next(x for x in out if x.startswith("   eulerian 9 d_p: 0.500 [0.450, 0.550]; 0.500"))
    assert "[nan, nan]" in line
    assert line.endswith(
        "rms 95 % half-width 0.050 (runs' 0.050-0.050), sd / (half-width / 1.96) 0.00 "
        "(95 %: 0.00-0.00); "
        "2 of 2 intervals hold the others' mean (1 run(s) without one)"
    )


def test_realizations_copies_a_rerun_of_a_committed_scene_beside_it(tmp_path):
    figures, results = tmp_path / "figures", tmp_path / "results"
    figures.mkdir()
    _realization(figures, "clusters", 0.40, kappa=3.0)
    # the rerun, as the workflow leaves it: its widths 3 x 3.0000000000000004 d_p, two chunks
    res = results / "clusters"
    for d in ("checks", "analysis", "benchmarks/simulate"):
        (res / d).mkdir(parents=True)
    _realization(tmp_path, "rerun", 0.48, half=0.02, kappa=3.4)
    (tmp_path / "rerun_d50_phi0.100.json").rename(res / "checks" / "d50_phi0.100.json")
    table = pd.read_csv(tmp_path / "rerun_corrections.csv")
    table["filter_dp"] *= 1.0000000000000004
    table.to_csv(res / "analysis" / "corrections.csv", index=False)
    (tmp_path / "rerun_kappa.csv").rename(res / "analysis" / "kappa.csv")
    for k, s in ((1, 100.0), (2, 250.0)):
        (res / "benchmarks" / "simulate" / f"d50_phi0.100.chunk{k}.tsv").write_text(
            f"s\th:m:s\n{s}\t0:01:40\n"
        )
    out = _run(
        "bench/realizations.py", "--figures", str(figures), "--copy", str(results)
    ).splitlines()
    assert (figures / "realizations" / "clusters-rerun_kappa.csv").is_file()
    assert "== scene (clusters): 2 realization(s), seeds 1, 1 (rerun)" in out
    line = next(x for x in out if x.startswith("   eulerian 9 d_p: 0.400 [0.350, 0.450]; 0.480"))
    # sd 0.0566 against half-widths of 0.05 and 0.02 (rms 0.0381): 2.91; neither interval
    # holds the other's value
    assert "rms 95 % half-width 0.038 (runs' 0.020-0.050), sd / (half-width / 1.96) 2.91" in line
    assert line.endswith("0 of 2 intervals hold the others' mean")
    assert (
        "   solver job's wall time (these copies; Snakemake's benchmark): seed 1 (rerun) 350 s"
        in out
    )


def test_realizations_sets_a_tradeoff_variant_of_each_seed_beside_the_seeds(tmp_path):
    """`clusters-2l`'s surrogates-off variant (results/clusters-2l-seed<N>/tradeoff/
    no_surrogates) is copied as clusters-2l-nosurrogates-seed<N> and set beside the scene's
    seeds as a group of its own; its kappa has no baseline-divided rows (a variant has no
    baseline), which is said, and left out of the difference of the means."""
    figures, results = tmp_path / "figures", tmp_path / "results"
    (figures / "realizations").mkdir(parents=True)
    for seed, e9 in ((2, 0.46), (3, 0.47)):
        _realization(figures / "realizations", f"clusters-2l-seed{seed}", e9, kappa=2.8)
    for seed, e9 in ((2, 0.36), (3, 0.37), (4, 0.38)):
        res = results / f"clusters-2l-seed{seed}" / "tradeoff" / "no_surrogates"
        for d in ("checks", "analysis", "benchmarks"):
            (res / d).mkdir(parents=True)
        if seed == 4:  # a variant whose analysis has not run: not copied
            continue
        (res / "snapshots.json").write_text('{"snapshots": [], "failed": null}')
        _realization(tmp_path, "variant", e9, half=0.01, kappa=2.6)
        (tmp_path / "variant_d50_phi0.100.json").rename(res / "checks" / "d50_phi0.100.json")
        (tmp_path / "variant_corrections.csv").rename(res / "analysis" / "corrections.csv")
        kap = pd.read_csv(tmp_path / "variant_kappa.csv")
        kap[~kap.baseline_divided].to_csv(res / "analysis" / "kappa.csv", index=False)
        (res / "benchmarks" / "run.tsv").write_text(f"s\th:m:s\n{500 + seed}\t0:08:20\n")
    out = _run(
        "bench/realizations.py", "--figures", str(figures), "--copy", str(results)
    ).splitlines()
    copies = sorted(p.name for p in (figures / "realizations").glob("*nosurrogates*"))
    assert copies == [
        f"clusters-2l-nosurrogates-seed{s}_{f}"
        for s in (2, 3)
        for f in ("benchmark.tsv", "corrections.csv", "d50_phi0.100.json", "kappa.csv")
    ]
    assert "== surrogates off (clusters-2l-nosurrogates): 2 realization(s), seeds 2, 3" in out
    assert any(x.startswith("   eulerian 9 d_p: 0.360 [0.350, 0.370]; 0.370 [0.360, 0.380] |")
               for x in out)  # fmt: skip
    assert (
        "   kappa eulerian: 2.600 [2.500, 2.700]; 2.600 [2.500, 2.700] | mean 2.600"
        in "\n".join(out)
    )
    said = "not in every run (a tradeoff variant has no baseline of its own)"
    assert f"   kappa eulerian divided: {said}" in out
    assert (
        "   solver job's wall time (these copies; Snakemake's benchmark): "
        "seed 2 502 s, seed 3 503 s" in out
    )
    # the difference of the means: 0.365 - 0.465 over sqrt(2 x 0.00005 / 2) = 0.00707
    head = out.index(
        "== surrogates off minus seeds 2-6: difference of the means (Welch standard error)"
    )
    diffs = out[head + 1 :]
    # -0.1 / 0.465 of the seeds' mean
    assert "   eulerian 9 d_p: -0.100 (-14.1 standard errors), -21.5 % of seeds 2-6's mean" in diffs
    assert not any(x.startswith("   kappa eulerian divided") for x in diffs)


def test_tradeoff_kappa_sets_a_run_variants_corrections_beside_the_references(tmp_path):
    """Per method and width (the one-cell identity left out) in the phi_f bin holding 0.1,
    the variant's model-B corrections and then the reference's; only form B, z, n_p = 1 rows
    are kept by the slice."""
    mod = bench_script("tradeoff_kappa")
    cols = "method,form,direction,n_p,filter_cells,filter_dp,phi_lo,phi_hi,ratio,ratio_lo,"
    cols += "ratio_hi,reliable\n"
    rows = [
        "eulerian,B,z,1,1,4,0.1,0.12,1.0,1.0,1.0,True",
        "eulerian,B,z,1,3,12,0.1,0.12,0.333,0.3,0.35,True",
        "eulerian,A,z,1,3,12,0.1,0.12,0.9,0.8,1.0,True",  # model A: not kept
        "eulerian,B,z,8,3,12,0.1,0.12,0.8,0.7,0.9,True",  # n_p = 8: not kept
        "eulerian,B,z,1,3,12,0.12,0.14,0.7,0.6,0.8,True",  # another bin: not kept
        "lagrangian,B,z,1,5,20,0.1,0.12,0.465,0.4,0.53,False",
    ]
    (tmp_path / "full.csv").write_text(cols + "\n".join(rows) + "\n")
    mod.corrections_slice(tmp_path / "full.csv").to_csv(tmp_path / "cg_corrections.csv")
    (tmp_path / "reference_corrections.csv").write_text(
        ",".join(mod.SLICE) + "\neulerian,3,9,0.1,0.12,0.424,0.417,0.43,True\n"
    )
    lines = mod.width_lines(tmp_path, "cg")
    assert lines == [
        "  cg eulerian at phi_f 0.1-0.12: 12 d_p 0.333 [0.300, 0.350]",
        "  cg lagrangian at phi_f 0.1-0.12: 20 d_p 0.465 [0.400, 0.530] (not reliable)",
        "  reference eulerian at phi_f 0.1-0.12: 9 d_p 0.424 [0.417, 0.430]",
    ]
    assert mod.width_lines(tmp_path, "seeds") == []  # no slice kept: nothing printed
    assert mod.width_lines(tmp_path, "reference") == []  # printed beside each variant only


def test_method_split_takes_apart_the_engines_own_eulerian_and_lagrangian_bins(tmp_path):
    """On a heterogeneous snapshot the script's E and L are the filtering engine's Eulerian
    and Lagrangian corrections bin by bin (Wen & Yu B, z, n_p = 1), the numerators total the
    same drag, and L frozen = E x drag / model holds."""
    from coarsedrag import binning, config, snapshot, stages

    from .conftest import random_snapshot

    mod = bench_script("method_split")
    path = snapshot.write(
        tmp_path / "001.h5", random_snapshot(seed=3, shape=(10, 10, 12), n=4000), paraview=False
    )
    cfg = config.validate(config.load("smoke"))
    cfg["analysis"]["filter_cells"] = [1, 3, 5]
    cfg["analysis"]["phi_bin_width"] = 0.025  # not the default: the bins are the caller's
    table = binning.corrections(stages.filter_snapshot(path, cfg, tmp_path / "t.parquet"))
    table = table[(table.form == "B") & (table.direction == "z") & (table.n_p == 1)]
    sums = mod.snapshot_sums(path, 0.025, (3, 5))
    compared = 0
    for r in sums.itertuples():
        for method, value in (("eulerian", r.n_box / r.d_box), ("lagrangian", r.n_own / r.d_lag)):
            row = table[(table.method == method) & (table.filter_cells == r.width)
                        & np.isclose(table.phi_lo, r.phi_lo)]  # fmt: skip
            if len(row):
                assert value == pytest.approx(float(row.ratio.iloc[0]), rel=1e-9)
                compared += 1
        drag = (r.n_own / r.phi_own) / (r.n_box / r.phi_box)
        model = (r.d_own / r.phi_own) / (r.d_box / r.phi_box)
        assert r.n_own / r.d_own == pytest.approx(r.n_box / r.d_box * drag / model)
    assert compared >= 10  # both methods, both widths, the bins both hold
    for _, g in sums.groupby("width"):
        assert g.n_own.sum() == pytest.approx(g.n_box.sum(), rel=1e-12)


def test_window_drift_tests_each_window_and_sets_the_runs_side_by_side(tmp_path):
    """Two long runs of two windows each, with one slip series: its first window drifts
    (the slip rises 2.60 -> 3.06 over its ten snapshots), its second is flat; the first
    window is checked against the realization it extends, and the runs are set side by side
    window by window."""
    import json

    from coarsedrag import config

    tau_p = config.cases(config.load(ROOT / "config" / "scenes" / "clusters-2l.yaml"))[0].tau_p
    windows, real = tmp_path / "windows", tmp_path / "realizations"
    windows.mkdir()
    real.mkdir()
    slips = [*np.linspace(2.60, 3.06, 10), *[3.0] * 10]
    het = [
        {"time": (21 + k) * tau_p, "filtered": [{"width": w, "ratio": 2.0} for w in (3, 5, 7)],
         "structure_lateral_cells": 1.5, "slip_over_wen_yu": float(v)}
        for k, v in enumerate(slips)
    ]  # fmt: skip
    for seed, kappas, whole, shift in ((3, (3.0, 3.2), 3.05, 0.0), (5, (2.8, 2.8), 2.8, 0.01)):
        run = f"clusters-2l-long-seed{seed}"
        (windows / f"{run}_d50_phi0.100.json").write_text(json.dumps({"heterogeneity": het}))
        for k, kap in enumerate(kappas, 1):
            _realization(windows, f"{run}_w{k}", 0.45, kappa=kap)
        _realization(windows, f"{run}_all", 0.45, half=0.02, kappa=whole)  # the whole run
        # the committed realization: the first window's numbers; seed 5's off by 0.01 and
        # without intervals for its corrections (its kappa's are there)
        half = 0.05 if seed == 3 else math.nan
        _realization(real, f"clusters-2l-seed{seed}", 0.45 + shift, half, kappa=kappas[0])
    # seed 5's second window has no interval at 9 d_p (too few independent snapshots)
    _realization(windows, "clusters-2l-long-seed5_w2", 0.45, math.nan, kappa=2.8)
    out = _run("bench/window_drift.py", "--figures", str(tmp_path)).splitlines()
    # slope 0.0511 per snapshot over nine steps, 0.46 of the mean 2.83: 16.3 %
    assert (
        "   window 1 (t = 21.0-30.0 tau_p): slip / Wen & Yu 2.83 (not steady, drift 16.3 %), "
        "std/Poisson 5 cells 2.00, structure across 1.50 cells" in out
    )
    assert (
        "   window 2 (t = 31.0-40.0 tau_p): slip / Wen & Yu 3.00 (steady, drift 0.0 %), "
        "std/Poisson 5 cells 2.00, structure across 1.50 cells" in out
    )
    assert "      eulerian 9 d_p: 0.450 [0.400, 0.500]" in out
    assert "      kappa eulerian: 3.000 [2.900, 3.100]" in out
    assert (
        "   window 1 against the committed clusters-2l-seed3 (the same 10 snapshots): "
        "10 values, largest difference 0.0e+00; their interval bounds 0.0e+00" in out
    )
    # seed 5's committed realization is off by 0.01 and lacks the corrections' bounds the
    # window has: the kappa bounds agree, the missing ones are named
    assert any(
        x.endswith(
            "10 values, largest difference 1.0e-02; their interval bounds 0.0e+00, and a "
            "bound missing in one only"
        )
        for x in out
    )
    # the whole run: mean 2.915, the trend over twenty snapshots 12.5 % of it (halves 5.8 %)
    assert (
        "   all 20 snapshots (the workflow's analysis) (t = 21.0-40.0 tau_p): slip / Wen & Yu "
        "2.92 (not steady, drift 12.5 %), std/Poisson 5 cells 2.00, structure across 1.50 "
        "cells" in out
    )
    # seed 5: the sd over both windows, the half-widths over the one with an interval
    assert (
        "      eulerian 9 d_p: windows' sd 0.000, their rms 95 % half-width 0.050 (ratio 0.00) "
        "(1 window(s) without an interval); the whole run's interval (half-width 0.020) "
        "holds 2 of 2" in out
    )
    # seed 3's windows: 3.0 and 3.2, sd 0.141 against half-widths 0.1 (sd 0.051): 2.77; the
    # whole run's 3.05 +- 0.1 holds the first only
    assert (
        "      kappa eulerian: windows' sd 0.141, their rms 95 % half-width 0.100 (ratio 2.77); "
        "the whole run's interval (half-width 0.100) holds 1 of 2" in out
    )
    assert "== clusters-2l-long-seed2: not committed" in out
    # the runs window by window: between the runs 0.141 (3.0, 2.8) and 0.283 (3.2, 2.8); one
    # run's windows about its mean: +-0.1 and 0, pooled over two degrees of freedom 0.100
    assert (
        "   kappa eulerian: seed3 3.000 3.200; seed5 2.800 2.800 | mean per window 2.900, 3.000; "
        "sd between runs per window "
        "0.141, 0.283; sd between one run's windows (pooled) 0.100; against window 1, paired "
        "over the runs: window 2 +0.100 +- 0.100 (p = 0.50)" in out
    )  # the differences +0.2 and 0: mean 0.1, sd 0.141, se 0.1, t = 1 on one dof: p = 0.5
    # the whole runs, 3.05 and 2.8: sd 0.177 against half-widths 0.1 (sd 0.051), 3.46
    line = next(x for x in out if x.startswith("   kappa eulerian: 3.050 2.800 | "))
    assert (
        "sd between runs 0.177, rms 95 % half-width 0.100, ratio 3.46 (95 %: 1.55-110.56)" in line
    )


def test_startup_transient_tests_each_window_over_the_runs(tmp_path):
    """Five 2 L runs to 50 tau_p: in 21-30 their slips rise by 2, 4, 6, 8 and 10 % (mean 6,
    se 1.41: t = 4.24, drifts), in 31-40 they change by +3, -1, +1, -1, +3 % (mean 1, se
    0.89: t = 1.12, no drift shown); their 5-cell heterogeneity is 10 in 21-30 and 10 (1 +
    e) in 31-40, e = 4..12 %: the level +8.0 +- 1.4 % paired over the runs (t = 5.66); the
    slip's levels are equal: no test; the 3 L run alone
    has no ensemble test, and a group with no copied run says so."""
    from scipy.stats import t as student

    (tmp_path / "startup").mkdir()
    rises = (0.02, 0.04, 0.06, 0.08, 0.10)
    turns = (0.03, -0.01, 0.01, -0.01, 0.03)
    lifts = (0.04, 0.06, 0.08, 0.10, 0.12)
    for k in range(5):
        rows = [{"t_over_tau": 0.09, "slip": 9.0, "std5": 9.0}]  # a fraction of a tau_p: out
        for t in range(1, 51):
            if 21 <= t <= 30:
                slip, std5 = 2.0 * (1 + rises[k] * (t - 25.5) / 9), 10.0
            elif 31 <= t <= 40:
                slip, std5 = 2.0 * (1 + turns[k] * (t - 35.5) / 9), 10.0 * (1 + lifts[k])
            else:
                slip, std5 = 2.0, 10.0
            rows.append({"t_over_tau": t + 0.001, "slip": slip, "std5": std5})
        pd.DataFrame(rows).to_csv(tmp_path / "startup" / f"clusters-2l-long-seed{k + 2}.csv")
    one = [{"t_over_tau": float(t), "slip": 3.0, "std5": 14.0} for t in range(1, 53)]
    pd.DataFrame(one).to_csv(tmp_path / "startup" / "clusters.csv")
    out = _run("bench/startup_transient.py", "--figures", str(tmp_path)).splitlines()
    p_rise = 2 * student.sf(math.sqrt(18), 4)  # t = 6 / (3.162 / sqrt 5)
    assert (
        "      21-30 tau_p: level 2.000, change over the window +6.0 +- 1.4 % (mean over runs "
        f"+- its standard error; t = +4.24, p = {p_rise:.3f}): the ensemble drifts: the "
        "start-up has not ended" in out
    )
    p_turn = 2 * student.sf(1 / (2 / math.sqrt(5)), 4)
    assert (
        "      31-40 tau_p: level 2.000, change over the window +1.0 +- 0.9 % (mean over runs "
        f"+- its standard error; t = +1.12, p = {p_turn:.3f}): no drift shown" in out
    )
    p_lift = 2 * student.sf(math.sqrt(32), 4)  # t = 8 / (3.162 / sqrt 5)
    assert (
        f"      31-40 against 21-30 tau_p: level +8.0 +- 1.4 % (paired over the runs; p = "
        f"{p_lift:.3f})" in out
    )
    # the slip's levels are 2.0 in every run and window: no spread, no test
    assert (
        "      31-40 against 21-30 tau_p: level +0.0 +- 0.0 % (paired over the runs; p = nan)"
        in out
    )
    assert "      43-52 tau_p: level 3.000, change over the window +0.0 % (one run: no " \
        "ensemble test)" in out  # fmt: skip
    assert "== 1 L (clusters-small), both surrogates: no runs copied" in out
    # the fraction-of-a-tau_p row is left out: the largest std5 is the lifted 10.8 at 31
    assert "      largest mean 10.800 at 31 tau_p (+-0.141)" in out
