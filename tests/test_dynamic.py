"""The dynamic (Germano-type) kappa of Parmentier et al. (2012), a priori: the identity is
exact for the box filters, and on fields whose drift follows the model with a known K the
procedure returns that K."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from coarsedrag import correlations, dynamic, filtering

SHAPE = (16, 16, 32)


def fine_fields(seed=0, amplitude=0.03, coupling=-1.5):
    """phi around 0.1 with smooth fluctuations; the gas slower where phi is high (coupling
    < 0: a negative drift flux, the drag reduction of clusters); solids at rest."""
    rng = np.random.default_rng(seed)
    noise = ndimage.uniform_filter(rng.standard_normal(SHAPE), 5, mode="wrap")
    noise /= noise.std()
    phi = 0.1 + amplitude * noise
    u_g = np.zeros((*SHAPE, 3))
    u_g[..., 2] = 0.2 + coupling * (phi - 0.1) + 0.01 * rng.standard_normal(SHAPE)
    u_g[..., 0] = 0.02 * rng.standard_normal(SHAPE)
    u_s = np.zeros((*SHAPE, 3))
    u_s[..., 2] = -0.01 * rng.standard_normal(SHAPE)
    return phi, u_g, u_s


def composite(field, n, t):
    return filtering.box_filter(filtering.box_filter(field, n), t)


def test_the_identity_is_exact_for_box_filters():
    """L = D(test level) - <D(Delta)>_t, D(test level) from the fine fields filtered by Delta
    then by t (what the test filter applied to Delta-level fields amounts to)."""
    phi, u_g, u_s = fine_fields()
    n, t = 3, 5
    phi_bar, ug, us = dynamic.level_fields(phi, u_g, u_s, n)
    dyn = dynamic.germano(phi_bar, ug, us, t, 1.0, 1.0)
    phi_c = composite(phi, n, t)
    ug_c = composite((1 - phi) * u_g[..., 2], n, t) / (1 - phi_c)
    d_test = composite(phi * u_g[..., 2], n, t) - phi_c * ug_c
    d_delta = dynamic.drift_flux(phi, u_g, n)
    expect = d_test - filtering.box_filter(d_delta, t)
    np.testing.assert_allclose(dyn.L, expect, rtol=0, atol=1e-14)
    assert np.abs(dyn.L).max() > 1e-5  # not trivially zero
    np.testing.assert_allclose(dyn.phi_hat, phi_c, atol=1e-15)


@pytest.mark.parametrize("kappa", [1.5, 3.1])
def test_a_drift_that_follows_the_model_gives_its_kappa(kappa):
    """Fields with a drift flux D; the filter function at each level chosen so that the
    model K h f w carries exactly that drift with K = kappa (domain means). The procedure,
    which sees only the Delta-level fields, must return kappa."""
    phi, u_g, u_s = fine_fields(seed=2)
    n, t = 3, 5
    phi_bar, ug, us = dynamic.level_fields(phi, u_g, u_s, n)
    w = ug[..., 2] - us[..., 2]
    m1 = dynamic.model(phi_bar, 1.0, w, correlations.PHI_MAX_PARMENTIER)  # f = 1
    d = dynamic.drift_flux(phi, u_g, n)
    f_delta = float(d.sum() / (kappa * m1.sum()))
    phi_c = composite(phi, n, t)
    ug_c = composite((1 - phi) * u_g[..., 2], n, t) / (1 - phi_c)
    us_c = composite(phi * u_s[..., 2], n, t) / phi_c
    d_test = composite(phi * u_g[..., 2], n, t) - phi_c * ug_c
    m1_test = dynamic.model(phi_c, 1.0, ug_c - us_c, correlations.PHI_MAX_PARMENTIER)
    f_test = float(d_test.sum() / (kappa * m1_test.sum()))
    assert 0 < f_delta < f_test  # the wider level carries more drift
    dyn = dynamic.germano(phi_bar, ug, us, t, f_delta, f_test)
    assert dyn.K == pytest.approx(kappa, rel=0.05)
    # the wrong sign of the model or a missing test-level term would not give it
    wrong = dynamic.germano(phi_bar, ug, us, t, f_delta, f_delta)
    assert abs(wrong.K - kappa) > 0.5 * kappa
    k_bins, weight = dynamic.binned_k(dyn, np.linspace(0.0, 0.3, 16))
    heavy = weight > 0.05 * weight.sum()
    np.testing.assert_allclose(k_bins[heavy], kappa, rtol=0.25)
    # the K the fine drift implies at level Delta (least squares, not domain means)
    assert dynamic.true_k(phi, u_g, u_s, n, f_delta) == pytest.approx(kappa, rel=0.1)


def test_igci_levels_widen_the_test_level():
    f_d, f_t, wide = dynamic.igci_levels(9 * 75e-6, 15 * 75e-6, 0.2184, 9.81)
    assert wide == pytest.approx(np.hypot(9, 15) * 75e-6)
    assert 0 < f_d < f_t < 1


def test_the_per_bin_k_pools_to_the_domain_k():
    """beyond's K per phi^ bin: sum L M / sum M M over the snapshots, weights summing to 1;
    the weighted mean of the bins' K is the pooled domain K (every cell in a bin)."""
    import pandas as pd

    from coarsedrag import beyond

    rng = np.random.default_rng(7)
    nb = len(beyond.K_PHI_EDGES) - 1
    rows = pd.DataFrame(
        {
            **{f"LM_{i}": rng.uniform(0, 2, 4) for i in range(nb)},
            **{f"MM_{i}": rng.uniform(0.1, 1, 4) for i in range(nb)},
        }
    )
    got = beyond._k_by_phi(rows)
    assert len(got) == nb and sum(b["weight"] for b in got) == pytest.approx(1.0)
    pooled = sum(rows[f"LM_{i}"].sum() for i in range(nb)) / sum(
        rows[f"MM_{i}"].sum() for i in range(nb)
    )
    assert sum(b["weight"] * b["K"] for b in got) == pytest.approx(pooled, rel=1e-12)
    rows["MM_0"] = 0.0  # an empty bin is left out
    assert [b["phi_lo"] for b in beyond._k_by_phi(rows)][0] == beyond.K_PHI_EDGES[1]
