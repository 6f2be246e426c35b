"""The closure file: the table a coarse solver copies from, and its reading function.

Round trip: the analysis of synthetic snapshot tables (a prescribed H with a known limit,
plus baseline snapshots) -> ``closure.build`` -> ``closure.correction`` gives back every
tabulated value exactly, interpolates between widths linearly in 1/(Delta_f/d_p - 3), and
invents nothing outside the table."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from coarsedrag import closure, config, stages
from coarsedrag.synthetic import synthetic_tables, write_tables


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("closure")
    cfg = config.validate(config.load("smoke"))
    name = config.cases(cfg)[0].name

    def write(tables, tag):
        return write_tables(tables, tmp / tag)

    base = [
        t.assign(sum_force=t["sum_model_force"] * 0.9, sum_num=t["sum_den"] * 0.9)
        for t in synthetic_tables(7, snapshots=3)["case"]
    ]
    stages.analyse(
        {name: write(synthetic_tables(6)["case"], "main")},
        cfg,
        tmp / "analysis",
        tmp / "summary.json",
        n_boot=60,
        baseline_tables={name: write(base, "base")},
    )
    paths = closure.build(tmp / "analysis", tmp / "summary.json", tmp / "closure", cfg)
    return cfg, tmp, paths


def test_the_files_and_their_metadata(built):
    cfg, tmp, paths = built
    assert [p.name for p in paths] == ["correction.csv", "closure.json"]
    meta = json.loads(paths[1].read_text())
    assert meta["baseline_divided"] and "divided" in meta["normalisation"]
    case = config.cases(cfg)[0]
    group = stages.group_name(case.d_p)
    assert meta["groups"][group]["Fr_p"] == pytest.approx(case.froude)
    assert meta["kappa"] and all(k["baseline_divided"] for k in meta["kappa"])
    table = pd.read_csv(paths[0])
    assert list(table.columns) == list(closure.COLUMNS)
    # the divided correction is the raw ratio over the baseline, row by row
    finite = table[np.isfinite(table["filter_dp"]) & table["baseline"].notna()]
    np.testing.assert_allclose(finite["correction"], finite["raw"] / finite["baseline"])
    # the Delta_f -> infinity rows are the divided intercepts of extrapolation.csv
    ext = pd.read_csv(tmp / "analysis" / "extrapolation.csv")
    ext = ext[ext["baseline_divided"] & (ext["method"] == "eulerian") & (ext["form"] == "B")]
    lim = table[np.isinf(table["filter_dp"]) & (table["form"] == "B")]
    np.testing.assert_allclose(
        lim.sort_values("phi_lo")["correction"].to_numpy(),
        ext.sort_values("phi_lo")["intercept"].to_numpy(),
    )


def test_round_trip_gives_every_tabulated_value_back(built):
    _, tmp, _ = built
    c = closure.Closure.load(tmp / "closure")
    sel = c.select(method="eulerian", form="B")
    sel = sel[sel["reliable"] & np.isfinite(sel["correction"])]
    assert len(sel) > 50
    got = c.correction(sel["phi_mean"], sel["filter_dp"], units="dp", form="B")
    np.testing.assert_allclose(got, sel["correction"], rtol=1e-12)
    # the same through the module function, in metres and in units of L
    d_p = float(sel["d_p"].iloc[0])
    finite = sel[np.isfinite(sel["filter_dp"])]
    metres = closure.correction(
        finite["phi_mean"], finite["filter_dp"] * d_p, tmp / "closure", form="B"
    )
    np.testing.assert_allclose(metres, finite["correction"], rtol=1e-12)
    in_l = c.correction(finite["phi_mean"], finite["filter_over_L"], units="L", form="B")
    np.testing.assert_allclose(in_l, finite["correction"], rtol=1e-9)


def test_between_widths_linear_in_the_papers_abscissa_and_nothing_outside(built):
    _, tmp, _ = built
    c = closure.Closure.load(tmp / "closure")
    sel = c.select(form="B")
    sel = sel[sel["reliable"]]
    phi = float(sel.loc[sel["filter_dp"] == 15.0, "phi_mean"].iloc[5])
    h15 = c.correction(phi, 15.0, units="dp", form="B")
    h21 = c.correction(phi, 21.0, units="dp", form="B")
    x15, x21, x18 = 1 / 12, 1 / 18, 1 / 15
    want = h15 + (x18 - x15) / (x21 - x15) * (h21 - h15)
    assert c.correction(phi, 18.0, units="dp", form="B") == pytest.approx(want, rel=1e-12)
    # beyond the widest width: towards the Delta_f -> infinity intercept
    widest = float(sel.loc[np.isfinite(sel["filter_dp"]), "filter_dp"].max())
    far = c.correction(phi, 10 * widest, units="dp", form="B")
    h_inf = c.correction(phi, np.inf, units="dp", form="B")
    h_w = c.correction(phi, widest, units="dp", form="B")
    assert min(h_inf, h_w) <= far <= max(h_inf, h_w)
    # outside the table: NaN, not an extrapolation
    assert np.isnan(c.correction(0.9, 15.0, units="dp", form="B"))
    assert np.isnan(c.correction(phi, 2.0, units="dp", form="B"))


def test_clear_errors():
    with pytest.raises(FileNotFoundError, match="no correction.csv"):
        closure.Closure.load("/nonexistent/closure")
