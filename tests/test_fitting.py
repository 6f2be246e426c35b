"""Uncertainties, extrapolation and kappa on synthetic data with a known answer."""

import numpy as np
import pandas as pd
import pytest

from coarsedrag import correlations, fitting
from coarsedrag.synthetic import KAPPA, synthetic_tables, true_ratio, write_tables


def run(seed, n_boot=200):
    st = fitting.stack(synthetic_tables(seed))
    corr, reps = fitting.correction_table(st, n_boot=n_boot, seed=seed, min_count=10)
    ext = fitting.extrapolate(corr, reps)
    return corr, ext, fitting.fit_kappa(ext, reps, fitting.interval_of(corr, 0.95))


def test_extrapolation_recovers_the_prescribed_limit_without_noise():
    tables = synthetic_tables(0, sigma=0.0)
    for t in tables["case"]:
        centres = 0.5 * (t["phi_lo"] + t["phi_hi"])
        exact = true_ratio(t["filter_dp"].to_numpy(), centres.to_numpy())
        for num, den in (("sum_num", "sum_den"), ("sum_force", "sum_model_force")):
            t[num] = t[den] * exact
        t["sum_ratio"] = t["n_used"] * exact
    st = fitting.stack(tables)
    for estimator in fitting.ESTIMATORS:
        corr, reps = fitting.correction_table(st, n_boot=20, estimator=estimator)
        assert corr["reliable"].all()
        ext = fitting.extrapolate(corr, reps)
        phi = ext["phi_mean"].to_numpy()
        np.testing.assert_allclose(
            ext["intercept"], 1 - KAPPA * correlations.parmentier_h(phi), atol=1e-12
        )
        kap = fitting.fit_kappa(ext, reps, fitting.interval_of(corr, 0.95))
        assert kap["kappa"].iloc[0] == pytest.approx(KAPPA, rel=1e-10)
        assert kap["kappa_unweighted"].iloc[0] == pytest.approx(KAPPA, rel=1e-10)


def test_kappa_is_recovered_within_its_interval():
    _, ext, kap = run(1)
    row = kap.iloc[0]
    assert row["kappa_lo"] < KAPPA < row["kappa_hi"]
    assert row["kappa_hi"] - row["kappa_lo"] < 0.5


def test_interval_coverage_over_repeated_seeds():
    """The 95 % intervals of kappa and of bin ratios cover the truth about as often as they say."""
    hits, ratio_hits, ratio_total = 0, 0, 0
    seeds = range(40)
    for seed in seeds:
        corr, _, kap = run(100 + seed, n_boot=150)
        row = kap.iloc[0]
        hits += row["kappa_lo"] <= KAPPA <= row["kappa_hi"]
        centres = 0.5 * (corr["phi_lo"] + corr["phi_hi"])
        truth = true_ratio(corr["filter_dp"], centres)
        inside = (corr["ratio_lo"] <= truth) & (truth <= corr["ratio_hi"])
        ratio_hits += int(inside.sum())
        ratio_total += len(corr)
    coverage = hits / len(seeds)
    assert 0.8 <= coverage <= 1.0, coverage
    assert 0.8 <= ratio_hits / ratio_total <= 0.995


def test_autocorrelation_time_and_block_length():
    rng = np.random.default_rng(3)
    white = rng.standard_normal(4000)
    assert fitting.integrated_autocorrelation_time(white) == pytest.approx(0.5, abs=0.1)
    x = np.zeros(4000)
    for i in range(1, 4000):
        x[i] = 0.8 * x[i - 1] + rng.standard_normal()
    # AR(1): tau_int = 1/2 + rho / (1 - rho) = 4.5
    assert fitting.integrated_autocorrelation_time(x) == pytest.approx(4.5, rel=0.25)


def test_bootstrap_weights_resample_whole_snapshots_per_case():
    tables = synthetic_tables(2, snapshots=6)
    st = fitting.stack({"a": tables["case"], "b": tables["case"][:4]})
    w = fitting.bootstrap_weights(st, 50, seed=0)
    assert w.shape == (50, 10)
    assert np.all(w[:, :6].sum(axis=1) == 6) and np.all(w[:, 6:].sum(axis=1) == 4)


def test_reliability_is_an_effective_count_of_filter_volumes():
    keys = pd.DataFrame(
        {"method": ["eulerian", "eulerian", "lagrangian"], "filter_cells": [1, 5, 5],
         "filter_dp": [3.0, 15.0, 15.0]}
    )  # fmt: skip
    n = fitting.effective_count(keys, np.array([1000.0, 1000.0, 1000.0]), np.full(3, 0.1))
    # cells / width^3; particles: the cells their solids fill (phi 0.1, 3 d_p cells: 5.16 each)
    np.testing.assert_allclose(n[:2], [1000.0, 8.0])
    assert n[2] == pytest.approx(1000 / (0.1 * 27 / (np.pi / 6)) / 125)


def test_too_few_snapshots_are_said_and_one_degree_of_freedom_gets_no_interval():
    st = fitting.stack({"case": synthetic_tables(4, snapshots=3)["case"]})
    corr, reps = fitting.correction_table(st, n_boot=50, min_count=10)
    assert not corr["tau_measured"].any()  # 3 snapshots: no correlation time measurable
    assert np.all(np.isfinite(corr["ratio_lo"]))  # 3 / (2 * 0.5) - 1 = 2 degrees of freedom
    st2 = fitting.stack({"case": synthetic_tables(4, snapshots=2)["case"]})
    corr2, _ = fitting.correction_table(st2, n_boot=50, min_count=10)
    assert corr2["ratio_lo"].isna().all()  # 1 degree of freedom: none quoted


def test_inverse_variance_weighting_favours_the_precise_bins():
    """Two bins: a precise one at the true 1 - kappa h, a noisy one biased by +0.3. The
    weighted kappa follows the precise bin, the unweighted one is pulled by the biased one."""
    phi = np.array([0.1, 0.3])
    h = correlations.parmentier_h(phi)
    sigma = np.array([0.002, 0.2])
    intercept = 1 - KAPPA * h + np.array([0.0, 0.3])
    rng = np.random.default_rng(0)
    eps = rng.standard_normal((2, 400))
    # three width rows per bin, equal values: each bin's replicate intercept is its row value
    reps = np.repeat(intercept[:, None] + sigma[:, None] * eps, 3, axis=0)
    ext = pd.DataFrame(
        {
            "method": "eulerian", "form": "B", "direction": "z", "n_p": 1,
            "phi_lo": phi - 0.01, "phi_hi": phi + 0.01, "phi_mean": phi,
            "intercept": intercept, "intercept_sd": sigma, "tau_int": 0.5,
            "widths_dp": "9,15,21", "reliable": True, "_rows": [(0, 1, 2), (3, 4, 5)],
        }
    )  # fmt: skip
    kap = fitting.fit_kappa(ext, reps, fitting.Interval(0.5, 20)).iloc[0]
    assert kap["weighting"] == "inverse variance"
    assert kap["kappa"] == pytest.approx(KAPPA, rel=0.01)
    assert abs(kap["kappa_unweighted"] - KAPPA) > 10 * abs(kap["kappa"] - KAPPA)
    assert kap["kappa_lo"] < KAPPA < kap["kappa_hi"]


def test_the_analysis_divides_by_the_baseline_and_carries_its_uncertainty(tmp_path):
    """Synthetic snapshot tables of the smoke case plus three baseline ones whose correction
    is 0.9 (+- 10 %) at every width: the analysis reports B, the raw and the divided
    corrections, and kappa for both; the divided intervals are wider by B's own spread."""
    import json

    from coarsedrag import config, stages

    cfg = config.validate(config.load("smoke"))
    name = config.cases(cfg)[0].name

    def write(tables, tag):
        return write_tables(tables, tmp_path / tag)

    main = synthetic_tables(6)["case"]
    rng = np.random.default_rng(0)
    base = []
    for t in synthetic_tables(7, snapshots=3)["case"]:
        b = 0.9 * (1 + 0.1 * rng.standard_normal())
        base.append(t.assign(sum_force=t["sum_model_force"] * b, sum_num=t["sum_den"] * b))
    summary = stages.analyse(
        {name: write(main, "main")},
        cfg,
        tmp_path / "out",
        tmp_path / "summary.json",
        n_boot=100,
        baseline_tables={name: write(base, "base")},
    )
    corr = pd.read_csv(tmp_path / "out" / "corrections.csv")
    assert corr["baseline"].between(0.7, 1.1).all() and corr["baseline"].nunique() <= 2 * 6
    np.testing.assert_allclose(corr["ratio_over_baseline"], corr["ratio"] / corr["baseline"])
    kap = pd.read_csv(tmp_path / "out" / "kappa.csv")
    assert set(kap["baseline_divided"]) == {True, False}
    ext = pd.read_csv(tmp_path / "out" / "extrapolation.csv")
    raw = ext[~ext["baseline_divided"]].set_index(["phi_lo"])
    div = ext[ext["baseline_divided"]].set_index(["phi_lo"])
    rel_raw = (raw["intercept_hi"] - raw["intercept_lo"]) / raw["intercept"].abs()
    rel_div = (div["intercept_hi"] - div["intercept_lo"]) / div["intercept"].abs()
    assert (rel_div > rel_raw).mean() > 0.9  # B's spread widens the divided intervals
    assert (
        summary["baseline"]["measured"] and "divided" in summary["baseline"]["compared_with_paper"]
    )
    assert json.loads((tmp_path / "summary.json").read_text())["baseline"]["values"]


def test_determined_needs_an_interval_no_wider_than_the_value():
    """A bin without an interval (too few independent snapshots) is left to its count."""
    got = fitting.determined([1.0, 1.0, -2.0, 1.0, np.nan], [0.6, 0.4, -2.9, np.nan, 0.0],
                             [1.5, 1.5, -1.1, 1.2, 1.0], max_width=1.0)  # fmt: skip
    assert got.tolist() == [True, False, True, True, False]


def test_a_bin_whose_model_force_sums_to_about_zero_is_not_reliable():
    """Hundreds of samples, but a model force that changes sign from snapshot to snapshot (packed
    cells, a one-cell parcel filter): its interval spans the axis, so the bin is flagged, and
    with it only the extrapolations that use it; the other bins stay reliable."""
    tables = synthetic_tables(3)
    for s, t in enumerate(tables["case"]):
        row = (t["filter_dp"] == t["filter_dp"].max()) & (t["phi_lo"] == t["phi_lo"].min())
        scale = t.loc[row, "sum_model_force"]
        t.loc[row, "sum_model_force"] = scale * (0.02 if s % 2 else -0.015)
    st = fitting.stack(tables)
    corr, reps = fitting.correction_table(st, n_boot=100, seed=3, min_count=10)
    bad = (corr["filter_dp"] == corr["filter_dp"].max()) & (corr["phi_lo"] == corr["phi_lo"].min())
    assert corr.loc[bad, "n_effective"].iloc[0] >= 10  # not a counting problem
    assert not corr.loc[bad, "determined"].iloc[0]
    assert not corr.loc[bad, "reliable"].iloc[0]
    assert corr.loc[~bad, "reliable"].all()
    ext = fitting.extrapolate(corr, reps)
    lowest = ext["phi_lo"] == ext["phi_lo"].min()
    assert not ext.loc[lowest, "reliable"].any() and ext.loc[~lowest, "reliable"].all()


def _exact_tables(widths_dp, cells, monkeypatch):
    from coarsedrag import synthetic

    monkeypatch.setattr(synthetic, "WIDTHS_DP", widths_dp)
    tables = synthetic_tables(0, sigma=0.0)
    for t in tables["case"]:
        t["filter_cells"] = t["filter_dp"].map(dict(zip(widths_dp, cells, strict=True)))
        centres = 0.5 * (t["phi_lo"] + t["phi_hi"])
        exact = true_ratio(t["filter_dp"].to_numpy(), centres.to_numpy())
        exact = np.where(t["filter_cells"] == 1, 1.0, exact)  # the grid itself: 1 by identity
        for num, den in (("sum_num", "sum_den"), ("sum_force", "sum_model_force")):
            t[num] = t[den] * exact
        t["sum_ratio"] = t["n_used"] * exact
    return fitting.correction_table(fitting.stack(tables), n_boot=20)


def test_the_one_cell_filter_of_a_grid_coarser_than_3_dp_is_not_extrapolated(monkeypatch):
    """On a 4 d_p grid the one-cell filter (1 by identity) is wider than 3 d_p, but it is no
    coarsening: with filters of 1, 3, 5 cells there are two coarsening widths, no line; with
    a fourth the line is through 3, 5, 7 cells and meets the prescribed limit."""
    corr, reps = _exact_tables([4.0, 12.0, 20.0], [1, 3, 5], monkeypatch)
    assert (corr["filter_cells"] == 1).any()
    widths = corr.groupby(["method", "form", "direction", "n_p", "phi_lo"])["filter_dp"]
    assert widths.nunique().eq(3).all()  # three widths > 3 d_p in every group: only 2 coarsen
    assert fitting.extrapolate(corr, reps).empty
    corr, reps = _exact_tables([4.0, 12.0, 20.0, 28.0], [1, 3, 5, 7], monkeypatch)
    ext = fitting.extrapolate(corr, reps)
    assert len(ext) and ext["widths_dp"].eq("12,20,28").all()
    phi = ext["phi_mean"].to_numpy()
    np.testing.assert_allclose(
        ext["intercept"], 1 - KAPPA * correlations.parmentier_h(phi), atol=1e-12
    )
