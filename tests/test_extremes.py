"""Stability at the edges of the parameter space: <phi> 0.005-0.35, d_p 50-500 um
(Fr_p ~ 26 to ~26,000), near-zero slip, empty bins, a filter as wide as the box,
single-precision input. Each runs clean or is refused up front with a clear reason; no NaN
reaches a figure."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from coarsedrag import binning, checks, config, filtering, physics, plotting, snapshot, stages
from coarsedrag.cases import dpmfoam, plan

from .conftest import needs_openfoam, random_snapshot


def _cfg(d_p: float, phi: float) -> dict:
    cfg = config.load("smoke")
    cfg["cases"] = [{"d_p": d_p, "phi": phi}]
    cfg["solver"]["tasks"] = 1
    return cfg


def test_phi_0_35_is_refused_up_front_with_the_reason():
    with pytest.raises(config.ConfigError, match=r"cases\.0\.phi: <phi> = 0.35 is above 0.3"):
        config.validate(_cfg(75e-6, 0.35))


@pytest.mark.parametrize("d_p", [50e-6, 500e-6])
@pytest.mark.parametrize("phi", [0.005, 0.3])
def test_extreme_cases_plan_with_sane_steps(d_p, phi):
    cfg = config.validate(_cfg(d_p, phi))
    case = config.cases(cfg)[0]
    p = plan.plan_case(case, cfg)
    assert 20 < case.froude < 30_000
    v = physics.wen_yu_terminal_velocity(d_p, 0.0, case.material)
    assert p.dt * 2 * v / case.cell_size <= 0.3 + 1e-12  # Courant
    assert p.collision_step < p.contact_time and p.total_steps < 5000


def _snapshot_with(phi_value: float, slip: float, shape=(6, 6, 12), n=400, seed=0):
    s = random_snapshot(seed=seed, shape=shape, n=n)
    s.phi = np.full(shape, phi_value)
    s.u_g = np.zeros((*shape, 3))
    s.u_g[..., 2] = slip
    s.v = np.zeros((n, 3))
    return s


def _table(s, widths, tmp_path, name="t"):
    path = snapshot.write(tmp_path / f"{name}.h5", s, paraview=False)
    cfg = config.validate(config.load("smoke"))
    cfg["analysis"]["filter_cells"] = widths
    return stages.filter_snapshot(path, cfg, tmp_path / f"{name}.parquet")


def test_near_zero_slip_is_counted_but_never_divides(tmp_path):
    table = _table(_snapshot_with(0.1, 1e-12), [1, 3], tmp_path)
    corr = binning.corrections(table)
    assert (corr["n_used"] == 0).all()  # every sample below min_slip: excluded from the sums
    assert not np.isinf(corr["ratio"].to_numpy(float)).any()
    assert corr["ratio"].isna().all()  # and reported as no value, not as 0/0 garbage


def test_a_filter_as_wide_as_the_box_gives_the_domain_mean(tmp_path):
    s = random_snapshot(seed=2, shape=(5, 5, 9), n=600)
    # the box filter over a whole periodic edge is the mean along it: phi_f varies only in z
    wide = filtering.box_filter(s.phi, 5)
    np.testing.assert_allclose(wide, np.broadcast_to(wide[:1, :1, :], wide.shape), rtol=1e-12)
    np.testing.assert_allclose(wide.mean(), s.phi.mean(), rtol=1e-12)
    table = _table(s, [1, 5], tmp_path)
    eul = table[(table["method"] == "eulerian") & (table["filter_cells"] == 5)]
    assert eul["count"].sum() > 0
    corr = binning.corrections(table)
    live = corr[corr["n_used"] > 0]
    assert np.isfinite(live["ratio"]).all()


def test_single_precision_snapshots_are_read_as_double(tmp_path):
    import h5py

    s = random_snapshot(seed=4)
    path = snapshot.write(tmp_path / "f32.h5", s, paraview=False)
    with h5py.File(path, "a") as h5:
        for name in ("fields/phi", "fields/u_g", "fields/p_g", "particles/x", "particles/v"):
            data = h5[name][...].astype(np.float32)
            del h5[name]
            h5[name] = data
    back = snapshot.read(path)
    assert back.phi.dtype == np.float64 and back.x.dtype == np.float64
    np.testing.assert_allclose(back.x, s.x, rtol=1e-6)
    table = stages.filter_snapshot(path, config.validate(config.load("smoke")), tmp_path / "t.pq")
    live = binning.corrections(table)
    assert np.isfinite(live.loc[live["n_used"] > 0, "ratio"]).all()


def test_empty_bins_never_reach_a_figure(tmp_path):
    """A table where most bins are empty: the figure draws only what has values, and the data
    written beside it has no NaN in what was drawn."""
    s = random_snapshot(seed=5)
    table = _table(s, [1, 3], tmp_path)
    corr = binning.corrections(table).assign(reliable=True)
    corr["filter_dp"] = corr["filter_cells"] * 3.0
    eul = corr[corr["method"] == "eulerian"]
    assert eul["ratio"].isna().any() and eul["ratio"].notna().any()  # empty and live bins
    out = tmp_path / "fig.png"
    plotting.correction_vs_phi(corr, "eulerian", out)
    assert out.stat().st_size > 5000
    data = pd.read_csv(out.with_suffix(".csv"))
    drawn = pd.to_numeric(data["ratio"], errors="coerce")
    assert len(data) and np.isfinite(drawn).all()  # neither NaN nor inf reaches the figure


MAX_CORNER_STEPS = 40
CORNERS = [
    (50e-6, 0.005),
    (50e-6, 0.3),
    (75e-6, 0.02),
    (300e-6, 0.3),
    (500e-6, 0.005),
    (500e-6, 0.3),
]


@needs_openfoam
@pytest.mark.solver
@pytest.mark.parametrize(("d_p", "phi"), CORNERS)
def test_corners_run_clean_through_the_analysis(tmp_path, d_p, phi):
    """Pack (LIGGGHTS), run (DPMFoam) the smoke duration or about MAX_CORNER_STEPS fluid
    steps, whichever is fewer, convert, filter, analyse, draw: no NaN, nothing lost, all
    particles in the box, momentum bounded, finite figures. (The smoke duration is 162 steps
    at 500 um; the long runs at the corners are bench/stability.py's.)"""
    cfg = config.validate(_cfg(d_p, phi))
    case = config.cases(cfg)[0]
    p = plan.plan_case(case, cfg)
    if p.total_steps > MAX_CORNER_STEPS:
        scale = MAX_CORNER_STEPS / p.total_steps
        for key in ("warmup_tau", "snapshot_every_tau"):
            cfg["schedule"][key] = float(cfg["schedule"][key]) * scale
        cfg = config.validate(cfg)
        p = plan.plan_case(case, cfg)
        assert p.total_steps <= MAX_CORNER_STEPS + 5 and p.snapshot_times[0] > 0  # 42 at 500 um
    x = stages.initial_positions(case, cfg, tmp_path / "packing")
    tmpl = dpmfoam.write_case(case, cfg, p, tmp_path / "tmpl", x)
    from coarsedrag import runner

    runner.run_case(tmpl, tmp_path / "run", tmp_path / "log.txt")
    v_t = physics.wen_yu_terminal_velocity(d_p, 0.0, case.material)
    tables = []
    for k in (1, 2):
        path = stages.convert(tmp_path / "run", k, tmp_path / f"{k:03d}.h5", scene="extremes")
        s = snapshot.read(path)  # validates: no NaN
        assert s.n_particles == case.n_particles
        assert np.all((s.x >= 0) & (s.x < s.lengths))
        assert np.abs(s.v).max() < 10 * v_t and np.abs(s.u_g).max() < 10 * v_t
        tables.append(stages.filter_snapshot(path, cfg, tmp_path / f"{k:03d}.parquet"))
    summary = stages.analyse(
        {case.name: [tmp_path / "001.parquet", tmp_path / "002.parquet"]},
        cfg,
        tmp_path / "analysis",
        tmp_path / "summary.json",
        n_boot=50,
    )
    assert summary["corrections"], "no populated bin at all"
    figs = stages.figures(tmp_path / "analysis", cfg, tmp_path / "figures")
    assert figs and all(f.with_suffix(".csv").exists() for f in figs)
    # no inf in any table, summary or figure data, no NaN in what was drawn (the check
    # the stability suite runs; test_nonfinite_outputs_are_found shows it can fail)
    assert checks.nonfinite_outputs(tmp_path) == []


def test_nonfinite_outputs_are_found(tmp_path):
    """The NaN/inf check of the corner runs and bench/stability.py: clean outputs pass; an
    injected NaN in a figure's data, an inf abscissa (Fig. 7's old one-cell filter), an inf
    in an analysis table or a summary are each reported by file; an empty analysis bin
    (NaN outside the figures) and a missing interval bound (no error bar) are allowed."""
    (tmp_path / "figures").mkdir()
    (tmp_path / "analysis").mkdir()
    fig = pd.DataFrame({"method": ["eulerian"] * 3, "phi": [0.05, 0.1, 0.2],
                        "ratio": [0.9, 0.8, 0.7], "ratio_lo": [0.8, np.nan, 0.6],
                        "filter_dp": [9.0, 15.0, 21.0]})  # fmt: skip
    fig.to_csv(tmp_path / "figures" / "fig.csv", index=False)
    table = fig.assign(ratio=[0.9, np.nan, 0.7])  # an empty bin: allowed in a table
    table.to_csv(tmp_path / "analysis" / "corrections.csv", index=False)
    table.to_parquet(tmp_path / "analysis" / "t.parquet")
    (tmp_path / "summary.json").write_text('{"kappa": [3.1, null], "n": 2}')
    assert checks.nonfinite_outputs(tmp_path) == []
    fig.assign(ratio=[0.9, np.nan, 0.7]).to_csv(tmp_path / "figures" / "nan.csv", index=False)
    fig.assign(filter_dp=[np.inf, 15, 21]).to_csv(tmp_path / "figures" / "inf.csv", index=False)
    table.assign(phi=[0.05, -np.inf, 0.2]).to_parquet(tmp_path / "analysis" / "inf.parquet")
    (tmp_path / "bad.json").write_text('{"kappa": [Infinity]}')
    assert checks.nonfinite_outputs(tmp_path) == [
        "analysis/inf.parquet: inf",
        "bad.json: inf",
        "figures/inf.csv: inf",
        "figures/nan.csv: NaN in drawn data",
    ]
    assert checks.nonfinite_outputs(tmp_path / "figures") == [  # a figures folder itself
        "inf.csv: inf",
        "nan.csv: NaN in drawn data",
    ]


def test_the_width_figure_leaves_out_the_one_cell_filter(tmp_path):
    """Fig. 7's abscissa 1/(Delta_f/d_p - 3) is infinite for one 3 d_p cell: that width is
    not drawn and not in the figure's data (found by bench/stability.py)."""
    s = random_snapshot(seed=6)
    table = _table(s, [1, 3], tmp_path)
    corr = binning.corrections(table).assign(reliable=True)
    corr["filter_dp"] = corr["filter_cells"] * 3.0
    ext = pd.DataFrame(
        columns=["method", "direction", "phi_lo", "phi_hi", "intercept", "slope",
                 "intercept_lo", "intercept_hi"]
    )  # fmt: skip
    out = tmp_path / "width.png"
    plotting.correction_vs_width(corr, ext, out, phis=(0.1,))
    data = pd.read_csv(out.with_suffix(".csv"))
    assert len(data) and (data["filter_dp"] > 3).all()
    assert np.isfinite(data.select_dtypes("number").to_numpy(float)).all()
