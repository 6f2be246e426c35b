"""The two-marker (phi_f, |w~|/v_t) table: additive, collapses to the one-marker table
exactly, recovers a prescribed H(phi_f, slip), and measures the scatter the slip explains."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from coarsedrag import binning, coarsening, twomarker

V_T = 0.1
PHI_EDGES = binning.bin_edges(0.05, 0.35)
SLIP_EDGES = np.array([0.0, 1.0, 2.0, 3.0, np.inf])


def prescribed(phi, slip_star):
    """H constant on every (phi, slip) bin: depends on both, so phi alone cannot explain it."""
    i = np.clip(np.searchsorted(PHI_EDGES, phi, side="right") - 1, 0, len(PHI_EDGES) - 2)
    j = np.clip(np.searchsorted(SLIP_EDGES, slip_star, side="right") - 1, 0, 3)
    return 0.9 - 0.08 * i - 0.12 * j


def samples(n=40_000, seed=0, noise=0.0, slip_matters=True):
    rng = np.random.default_rng(seed)
    phi = rng.uniform(0.01, 0.34, n)
    w = V_T * rng.uniform(0.05, 3.9, n)
    betas = coarsening.model_betas(phi, np.abs(w), 75e-6, 1.3, 1.8e-5, volume=True)
    h = prescribed(phi, np.abs(w) / V_T if slip_matters else np.full(n, 0.5))
    f = h * betas["B"] * w * (1 + noise * rng.standard_normal(n))
    return coarsening.Samples("eulerian", 3, 1, phi, {"z": f}, {"z": w}, betas)


def test_summed_over_slip_it_is_the_one_marker_table():
    s = samples(noise=0.1)
    two = twomarker.joint_table(s, PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES)
    one = binning.bin_samples(s, PHI_EDGES, 3.0)
    assert len(two) == len(one) * (len(SLIP_EDGES) - 1)
    back = twomarker.collapse(two)
    one = one.sort_values(binning.KEYS).reset_index(drop=True)
    pd.testing.assert_frame_equal(back[binning.KEYS], one[binning.KEYS])
    for col in binning.SUMS:
        np.testing.assert_allclose(back[col], one[col], rtol=1e-12, atol=1e-300)


def test_the_table_is_additive_over_snapshots():
    a, b = samples(seed=1), samples(seed=2)
    both = coarsening.Samples(
        "eulerian", 3, 1, np.concatenate([a.phi_f, b.phi_f]),
        {"z": np.concatenate([a.force["z"], b.force["z"]])},
        {"z": np.concatenate([a.slip["z"], b.slip["z"]])},
        {k: np.concatenate([a.beta_model[k], b.beta_model[k]]) for k in a.beta_model},
    )  # fmt: skip
    tables = [twomarker.joint_table(x, PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES) for x in (a, b)]
    summed = twomarker.combine(tables)
    whole = twomarker.combine(
        [twomarker.joint_table(both, PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES)]
    )
    for col in binning.SUMS:
        np.testing.assert_allclose(summed[col], whole[col], rtol=1e-12, atol=1e-300)


def test_a_prescribed_h_of_phi_and_slip_is_recovered():
    exact = twomarker.corrections(
        twomarker.joint_table(samples(), PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES)
    )
    exact = exact[(exact["form"] == "B") & (exact["n_used"] > 0)]
    mid_phi = 0.5 * (exact["phi_lo"] + exact["phi_hi"])
    mid_slip = 0.5 * (exact["m2_lo"] + np.minimum(exact["m2_hi"], 4.0))
    np.testing.assert_allclose(exact["ratio"], prescribed(mid_phi, mid_slip), rtol=1e-12)
    # with 10 % noise per sample: within a few standard errors of the bin mean
    noisy = twomarker.corrections(
        twomarker.joint_table(samples(noise=0.1), PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES)
    )
    noisy = noisy[(noisy["form"] == "B") & (noisy["n_used"] > 100)]
    truth = prescribed(0.5 * (noisy["phi_lo"] + noisy["phi_hi"]),
                       0.5 * (noisy["m2_lo"] + np.minimum(noisy["m2_hi"], 4.0)))  # fmt: skip
    se = 0.1 * truth / np.sqrt(noisy["n_used"]) * 3  # generous: model-force weights vary
    assert (np.abs(noisy["ratio"] - truth) < 4 * se).all()


def test_the_share_of_scatter_the_slip_explains():
    depends = twomarker.explained(
        twomarker.joint_table(samples(noise=0.02), PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES)
    )
    does_not = twomarker.explained(
        twomarker.joint_table(
            samples(noise=0.02, slip_matters=False), PHI_EDGES, V_T, 3.0, slip_edges=SLIP_EDGES
        )
    )
    b1 = depends[depends["form"] == "B"]["explained"].iloc[0]
    b0 = does_not[does_not["form"] == "B"]["explained"].iloc[0]
    assert b1 > 0.8  # H depends on the slip: most of the scatter within phi bins is the slip
    assert abs(b0) < 0.02  # H depends on phi only: the slip explains (almost) nothing
    with pytest.raises(KeyError):
        twomarker.collapse(pd.DataFrame({"x": [1]}))


def test_the_phi_variance_field_is_the_box_variance():
    """<phi^2>_G - phi_f^2 against a brute-force periodic box variance; 0 for a uniform field
    and at one cell (no sub-filter variance)."""
    rng = np.random.default_rng(3)
    phi = rng.uniform(0.0, 0.4, (6, 5, 7))
    got = twomarker.phi_variance(phi, 3)
    i, j, k = 2, 0, 6
    block = np.take(np.take(np.take(phi, range(i - 1, i + 2), 0, mode="wrap"),
                            range(j - 1, j + 2), 1, mode="wrap"),
                    range(k - 1, k + 2), 2, mode="wrap")  # fmt: skip
    assert got[i, j, k] == pytest.approx(block.var(), rel=1e-12)
    assert (got >= 0).all()
    assert np.all(twomarker.phi_variance(phi, 1) < 1e-15)
    assert np.all(twomarker.phi_variance(np.full((5, 5, 5), 0.1), 3) < 1e-15)


def test_a_phi_variance_marker_collapses_and_explains():
    """The variance marker's table sums to the one-marker table; where H depends on the
    variance it explains the scatter, where it does not it explains nothing."""
    rng = np.random.default_rng(4)
    s = samples(noise=0.02, slip_matters=False)
    var = rng.uniform(0.0, 0.02, s.phi_f.size)
    edges = twomarker.PHI_VARIANCE_EDGES
    marker = twomarker.variance_marker(s, var)
    two = twomarker.joint_table(s, PHI_EDGES, V_T, 3.0, slip_edges=edges, marker=marker)
    one = binning.bin_samples(s, PHI_EDGES, 3.0).sort_values(binning.KEYS).reset_index(drop=True)
    back = twomarker.collapse(two)
    for col in binning.SUMS:
        np.testing.assert_allclose(back[col], one[col], rtol=1e-12, atol=1e-300)
    nothing = twomarker.explained(two)
    assert abs(nothing[nothing["form"] == "B"]["explained"].iloc[0]) < 0.02
    # now let H fall with the variance: the force is rescaled by a factor of the marker's bin
    j = np.searchsorted(edges, var, side="right") - 1
    scaled = coarsening.Samples(
        "eulerian", 3, 1, s.phi_f, {"z": s.force["z"] * (1.0 - 0.1 * j)}, s.slip, s.beta_model
    )
    two = twomarker.joint_table(scaled, PHI_EDGES, V_T, 3.0, slip_edges=edges, marker=marker)
    some = twomarker.explained(two)
    assert some[some["form"] == "B"]["explained"].iloc[0] > 0.8
    with pytest.raises(ValueError, match="phi-variance values"):
        twomarker.variance_marker(s, var[:-1])


@pytest.mark.parametrize("seed_fraction", [1.0, 0.5])
def test_the_beyond_tables_collapse_to_the_analysis_tables(tmp_path, seed_fraction):
    """On a snapshot file, the `beyond` stage's two-marker tables (every marker, Eulerian,
    Lagrangian, parcels) summed over the marker's bins are the tables the analysis itself
    bins (stages.filter_snapshot): same convention, slip floor and parcel seeds."""
    from coarsedrag import beyond, config, snapshot, stages

    from .conftest import random_snapshot

    cfg = config.load("smoke")
    cfg["analysis"]["parcel_seed_fraction"] = seed_fraction
    cfg["analysis"]["filter_cells"] = [1, 3]
    cfg["analysis"]["parcel_sizes"] = [1, 8]
    cfg = config.validate(cfg)
    case = config.cases(cfg)[0]
    s = random_snapshot(seed=21, shape=(5, 5, 6), n=600, d_p=case.d_p)
    path = snapshot.write(tmp_path / "001.h5", s)
    one = stages.filter_snapshot(path, cfg, tmp_path / "001.parquet")
    settings = beyond._settings(cfg)
    tables, _ = beyond._per_case([path], case, cfg, settings)
    assert set(tables) == {"slip", "phi_variance"}
    for kind, got in tables.items():
        back = twomarker.collapse(twomarker.combine(got))
        assert set(back["method"]) == {"eulerian", "lagrangian", "parcel"}
        ref = binning.combine([one]).merge(back[binning.KEYS], on=binning.KEYS)
        back = back.sort_values(binning.KEYS).reset_index(drop=True)
        ref = ref.sort_values(binning.KEYS).reset_index(drop=True)
        assert len(ref) == len(back) > 0
        for col in binning.SUMS:
            np.testing.assert_allclose(
                back[col],
                ref[col],
                rtol=1e-9,
                atol=1e-9 * ref[col].abs().max(),
                err_msg=(kind, col),
            )


def test_the_phi_variance_of_a_random_suspension_is_its_counting_noise_floor():
    """Poisson counts: <phi'^2> in a 3-cell box averages to phi V_p / V_cell (1 - 1/27)."""
    rng = np.random.default_rng(6)
    vp, vc = 1.0, 19.0
    phi = rng.poisson(5.0, size=(30, 30, 30)) * vp / vc
    got = twomarker.phi_variance(phi, 3).mean()
    assert got == pytest.approx(twomarker.noise_floor(phi.mean(), vp, vc, 3), rel=0.03)
