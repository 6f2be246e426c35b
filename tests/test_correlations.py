"""Published correlations: joins, limits, and the numbers method.md quotes."""

import numpy as np
import pytest

from coarsedrag import correlations as c


@pytest.mark.parametrize("join", c.IGCI_JOINS[:-1])
def test_igci_h2d_nearly_continuous_at_joins(join):
    below, above = c.igci_h2d(join - 1e-12), c.igci_h2d(join + 1e-12)
    # MFiX's fit is continuous to about 2e-3 at its joins
    assert abs(below - above) < 2.5e-3


def test_igci_h2d_vanishes_at_and_beyond_close_packing():
    assert c.igci_h2d(0.59) == pytest.approx(0.0, abs=1e-10)
    assert c.igci_h2d(0.62) == 0.0
    assert c.igci_h2d(0.0) == 0.0
    phi = np.linspace(0, 0.59, 500)
    assert np.all(c.igci_h2d(phi) >= 0) and np.all(c.igci_h2d(phi) < 1)


def test_igci_filter_function_limits():
    v_t, g = 0.255, 9.81
    assert c.igci_filter_function(1e6, v_t, g) == pytest.approx(1.0, abs=1e-6)
    assert c.igci_filter_function(1e-9, v_t, g) == pytest.approx(0.0, abs=1e-6)
    widths = np.geomspace(1e-4, 1, 20)
    f = c.igci_filter_function(widths, v_t, g)
    assert np.all(np.diff(f) > 0)


def test_parmentier_minimum_with_kappa_3_1():
    phi = np.linspace(0, 0.587, 200001)
    corr = c.parmentier_correction(phi, 3.1)
    assert corr.min() == pytest.approx(0.24, abs=0.01)
    assert phi[corr.argmin()] == pytest.approx(0.24, abs=0.01)
    assert corr[0] == 1.0 and corr[-1] == pytest.approx(1.0)


def test_parmentier_h_zero_outside_range():
    assert c.parmentier_h(-0.1) == 0 and c.parmentier_h(0.6) == 0
