"""``coarsedrag startup``: has the start-up ended? Told over realizations of one case.

The unit tests set the library against series whose drift is known; the solver test runs
realizations of the smoke case for real and sets the command's per-time means against the
case check's own measure (``structure.heterogeneity``) read independently."""

import shutil

import numpy as np
import pandas as pd
import pytest

from coarsedrag import cli, physics, runner, startup, structure
from coarsedrag.readers import openfoam

from .conftest import needs_openfoam, smoke_template


def _table(times, slip, std5=None):
    return pd.DataFrame(
        {"t_over_tau": times, "slip": slip, "std5": np.nan if std5 is None else std5}
    )


def test_on_grid_keeps_times_near_the_grid_and_counts_from_the_origin():
    t = _table([10.0, 10.5, 11.02, 12.0, 13.2, 13.98, 14.0], [1, 2, 3, 4, 5, 6, 7])
    g = startup.on_grid(t, 1.0, origin=10.0)
    # 10.5 and 13.2 are off the grid; 11.02 is within the tolerance of 11; of 13.98 and 14.0
    # the last is kept
    assert list(g.index) == [0, 1, 2, 4]
    assert list(g["slip"]) == [1, 3, 4, 7]
    assert startup.on_grid(t.iloc[:0], 1.0).empty


def _runs(n, drift, noise, seed=3, points=10):
    """n runs of a level 2 that changes by ``drift`` (relative) over ``points`` grid points,
    each with its own noise."""
    rng = np.random.default_rng(seed)
    k = np.arange(points, dtype=float)
    tables = {}
    for i in range(n):
        slip = 2.0 * (1.0 + drift * k / (points - 1)) + noise * rng.standard_normal(points)
        tables[f"run{i}"] = startup.on_grid(_table(k, slip, 3.0 + 0 * k), 1.0)
    return tables


def test_window_drift_finds_a_known_drift_and_none_where_there_is_none():
    drifting = startup.window_drift(_runs(6, 0.3, 0.02), "slip", 0, 9)
    assert drifting is not None
    # the change over the window relative to the window's level, 2 (1 + 0.3 / 2)
    assert drifting.drift == pytest.approx(0.3 / 1.15, abs=0.02)
    assert drifting.level == pytest.approx(2.3, abs=0.02)
    assert drifting.p_value < startup.LEVEL
    flat = startup.window_drift(_runs(6, 0.0, 0.02), "slip", 0, 9)
    assert flat is not None and abs(flat.drift) < 3 * flat.se
    # a window a run does not cover end to end: no test
    assert startup.window_drift(_runs(3, 0.0, 0.02), "slip", 0, 12) is None


def test_window_drift_is_a_one_sample_t_test_of_the_runs_changes():
    from scipy.stats import ttest_1samp

    runs = _runs(5, 0.05, 0.05, seed=8)
    d = startup.window_drift(runs, "slip", 2, 8)
    assert d is not None and d.n == 5
    level = np.mean([tb.loc[2:8, "slip"].mean() for tb in runs.values()])
    changes = [
        np.polyfit(np.arange(2, 9), tb.loc[2:8, "slip"], 1)[0] * 6 / level for tb in runs.values()
    ]
    ref = ttest_1samp(changes, 0.0)
    assert d.level == pytest.approx(level, rel=1e-12)
    assert d.drift == pytest.approx(np.mean(changes), rel=1e-9)
    assert d.t_stat == pytest.approx(ref.statistic, rel=1e-9)
    assert d.p_value == pytest.approx(ref.pvalue, rel=1e-9)
    # a missing value inside the window is left out, not taken as no spread
    runs["run0"].loc[5, "slip"] = np.nan
    d = startup.window_drift(runs, "slip", 2, 8)
    assert d is not None and np.isfinite(d.drift) and np.isfinite(d.se)
    # one run without the window's first point: no test
    runs["run1"] = runs["run1"].drop(index=2)
    assert startup.window_drift(runs, "slip", 2, 8) is None


def test_level_change_pairs_each_runs_windows():
    from scipy.stats import ttest_1samp

    runs = _runs(4, 0.0, 0.01, seed=5)
    lifts = [0.02, 0.05, 0.03, 0.06]
    for tb, lift in zip(runs.values(), lifts, strict=True):
        tb.loc[5:9, "slip"] *= 1 + lift
    mean, se, p = startup.level_change(runs, "slip", (0, 4), (5, 9))
    ratios = [tb.loc[5:9, "slip"].mean() / tb.loc[0:4, "slip"].mean() - 1 for tb in runs.values()]
    assert mean == pytest.approx(np.mean(ratios), rel=1e-12)
    assert se == pytest.approx(np.std(ratios, ddof=1) / 2.0, rel=1e-12)
    assert p == pytest.approx(ttest_1samp(ratios, 0.0).pvalue, rel=1e-9)
    assert mean == pytest.approx(np.mean(lifts), abs=0.01)  # the later window is higher
    # a run that ends inside the later window: no comparison
    runs["run2"] = runs["run2"].loc[:7]
    assert startup.level_change(runs, "slip", (0, 4), (5, 9)) is None


def test_ensemble_is_the_mean_over_the_runs_with_its_standard_error():
    runs = _runs(4, 0.1, 0.05)
    e = startup.ensemble(runs)
    at3 = e[(e["k"] == 3) & (e["q"] == "slip")].iloc[0]
    vals = np.array([tb.loc[3, "slip"] for tb in runs.values()])
    assert at3["mean"] == pytest.approx(vals.mean(), rel=1e-12)
    assert at3["se"] == pytest.approx(vals.std(ddof=1) / 2.0, rel=1e-12)
    assert at3["n"] == 4
    # from the first point any run has, up to the shortest run's end
    runs["short"] = runs["run0"].loc[:5]
    runs["late"] = runs["run1"].loc[2:].set_axis(runs["run1"].loc[2:].index - 3)
    e = startup.ensemble(runs)
    assert e["k"].min() == -1 and e["k"].max() == 5
    assert e[(e["k"] == -1) & (e["q"] == "slip")]["n"].item() == 1


def _realizations(tables, snaps=(10.0, 11.0, 12.0, 13.0, 14.0, 15.0)):
    return startup.Realizations(
        tuple(), 0.01, 10.0, tuple(snaps), 1.0, tables, {r: 0 for r in tables}
    )


def test_windows_split_the_snapshots_and_refuse_fewer_than_three():
    rs = _realizations({})
    assert rs.windows() == [(0, 5)]
    assert rs.windows(3) == [(0, 2), (3, 5)]
    assert rs.windows(4) == [(0, 3)]  # the remainder of two is left out
    with pytest.raises(ValueError, match="at least 3 snapshots"):
        rs.windows(2)
    with pytest.raises(ValueError, match="only 6"):
        rs.windows(7)
    assert rs.label(2) == "12"


def test_describe_says_drift_and_what_it_cannot_measure():
    tables = {r: t.assign(std5=np.nan) for r, t in _runs(5, 0.4, 0.01, points=6).items()}
    lines = startup.describe(_realizations(tables))
    text = "\n".join(lines)
    assert "5 realization(s)" in text
    assert "the ensemble drifts: the start-up has not ended" in text
    assert "not measured: the box is narrower than 5 cells" in text
    # the per-time table: t, n, each quantity's mean +- its standard error
    row = next(x for x in lines if x.startswith("    12.000  5"))
    vals = [tb.loc[2, "slip"] for tb in tables.values()]
    assert f"{np.mean(vals):.3f} +- {np.std(vals, ddof=1) / np.sqrt(5):.3f}" in row
    assert row.rstrip().endswith("n/a")
    one = startup.describe(_realizations({"run0": tables["run0"]}))
    assert any("one run: no ensemble test" in line for line in one)
    # identical runs: no spread, no test (not "no drift")
    same = startup.describe(_realizations({"a": tables["run0"], "b": tables["run0"].copy()}))
    assert any("no spread between the runs: no test" in line for line in same)
    # a run that ends inside the second window: said, not left out silently
    short = {**tables, "short": tables["run0"].loc[:4]}
    split = startup.describe(_realizations(short), 3)
    assert any("13-15 tau_p: not covered by every run (ending earlier: short)" in x for x in split)


# -- real runs --------------------------------------------------------------------------

SCHEDULE = {"warmup_tau": 0.04, "snapshot_every_tau": 0.01, "snapshots": 4}


def _realization(tmp_path, name, seed, schedule=SCHEDULE):
    _, _, _, tmpl = smoke_template(
        tmp_path / f"{name}-template",
        tasks=1,
        schedule=schedule,
        seed=seed,
        solver={"restart_every": 2},
    )
    run = tmp_path / name
    runner.run_case(tmpl, run, tmp_path / f"{name}.log")
    return run


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("startup")
    return {
        "a": _realization(d, "a", 1),
        "b": _realization(d, "b", 2),
        # another case: its snapshots are elsewhere
        "other": _realization(d, "other", 3, {**SCHEDULE, "snapshot_every_tau": 0.02}),
    }


@needs_openfoam
@pytest.mark.solver
def test_startup_means_are_the_case_checks_measure_over_the_runs(runs, capsys, tmp_path):
    out_csv = tmp_path / "startup.csv"
    rc = cli.main(["startup", str(runs["a"]), str(runs["b"]), "--csv", str(out_csv)])
    out = capsys.readouterr()
    assert rc == 0, out.err
    assert "2 realization(s) of one case" in out.out
    assert "not measured: the box is narrower than 5 cells" in out.out  # 4 x 4 x 8 cells
    assert "time directories read" in out.err  # progress
    meta = openfoam.case_metadata(runs["a"])
    tau_p = physics.stokes_relaxation_time(
        meta["d_p"], meta["material"]["rho_p"], meta["material"]["mu_g"]
    )
    table = pd.read_csv(out_csv)
    slips = table[table["q"] == "slip"]
    assert len(slips) >= 4  # the snapshots at least
    for _, row in slips.iterrows():
        t = row["t_over_tau"] * tau_p
        vals = []
        for r in (runs["a"], runs["b"]):
            near = min(openfoam.time_directories(r), key=lambda td: abs(td[0] - t))
            snap = openfoam.read_snapshot(r, near[0], check_mesh=False)
            vals.append(structure.heterogeneity(snap)["slip_over_wen_yu"])
        assert row["mean"] == pytest.approx(np.mean(vals), rel=1e-5)
        assert row["n"] == 2
        assert row["sd"] == pytest.approx(np.std(vals, ddof=1), rel=1e-4, abs=1e-9)
    # the two packings differ: the runs are not copies of one another
    assert (slips["sd"] > 0).all()


@needs_openfoam
@pytest.mark.solver
def test_startup_refuses_runs_of_another_case_and_bad_arguments(runs, capsys, tmp_path):
    rc = cli.main(["startup", str(runs["a"]), str(runs["other"])])
    err = capsys.readouterr().err
    assert rc == 2
    assert str(runs["other"]) in err and "snapshot_times" in err
    assert "not a realization of the same case" in err
    rc = cli.main(["startup", str(runs["a"]), "--snapshots", "2"])
    err = capsys.readouterr().err
    assert rc == 2 and "at least 3 snapshots" in err
    assert "time directories read" not in err  # refused before reading
    rc = cli.main(["startup", str(runs["a"]), str(runs["a"] / ".." / runs["a"].name)])
    err = capsys.readouterr().err
    assert rc == 2 and "the same run as" in err
    rc = cli.main(["startup", str(runs["a"]), "--snapshots", "5"])  # the plan has 4
    err = capsys.readouterr().err
    assert rc == 2 and "only 4" in err and "time directories read" not in err
    # the same plan, other particle-phase models: not a realization either
    twin = tmp_path / "twin"
    shutil.copytree(runs["b"], twin)
    props = twin / "constant" / "kinematicCloudProperties"
    props.write_text(props.read_text() + "\n// another model\n")
    rc = cli.main(["startup", str(runs["a"]), str(twin)])
    err = capsys.readouterr().err
    assert rc == 2 and "constant/kinematicCloudProperties differs" in err
    missing = tmp_path / "nowhere"
    rc = cli.main(["startup", str(runs["a"]), str(missing)])
    err = capsys.readouterr().err
    assert rc == 2 and str(missing) in err and "no such run directory" in err
