"""The heterogeneity measures tell a random suspension, meso-scale clusters, single-cell
clumps and a profile pinned to the jump patch apart."""

import numpy as np
import pytest

from coarsedrag import structure

from .conftest import random_snapshot


def _snap_from_counts(counts, seed=0):
    """A snapshot whose phi is the cell count of particles placed inside their cells."""
    rng = np.random.default_rng(seed)
    s = random_snapshot(seed=seed, shape=counts.shape, n=int(counts.sum()))
    cells = np.repeat(np.arange(counts.size), counts.ravel().astype(int))
    ijk = np.array(np.unravel_index(cells, counts.shape)).T
    s.x = (ijk + rng.random(ijk.shape)) * s.spacing
    s.phi = counts * s.particle_volume / np.prod(s.spacing)
    s.v = np.zeros_like(s.x)
    s.u_g[...] = 0.0
    s.u_g[..., 2] = 0.1
    return s


def test_a_random_suspension_is_poisson_at_every_width_and_has_no_structure():
    rng = np.random.default_rng(1)
    counts = rng.poisson(5.0, size=(24, 24, 48))
    h = structure.heterogeneity(_snap_from_counts(counts))
    assert h["phi_std"] / h["phi_std_poisson"] == pytest.approx(1.0, abs=0.05)
    for f in h["filtered"]:
        assert f["ratio"] == pytest.approx(1.0, abs=0.15), f
    assert h["correlation_length_cells"] == pytest.approx(0.5, abs=0.1)  # white noise: half a cell
    assert not h["pinned_to_jump"]


def test_clusters_of_many_cells_are_told_from_single_cell_clumps():
    rng = np.random.default_rng(2)
    shape = (24, 24, 48)
    # meso-scale: a smooth random field ~8 cells across modulating the density
    noise = rng.standard_normal(shape)
    k = np.fft.fftfreq(24)[:, None, None] ** 2 + np.fft.fftfreq(24)[None, :, None] ** 2
    k = k + np.fft.fftfreq(48)[None, None, :] ** 2
    smooth = np.real(np.fft.ifftn(np.fft.fftn(noise) * np.exp(-k * 8.0**2 * 2)))
    smooth /= smooth.std()
    clusters = rng.poisson(5.0 * np.exp(0.8 * smooth))
    clumps = rng.poisson(5.0 * np.exp(0.8 * rng.standard_normal(shape)))
    hc = structure.heterogeneity(_snap_from_counts(clusters))
    hs = structure.heterogeneity(_snap_from_counts(clumps))
    assert hc["correlation_length_cells"] > 2.0
    assert hs["correlation_length_cells"] < 0.7
    assert hc["filtered"][-1]["ratio"] > 5 * hs["filtered"][-1]["ratio"]


def test_a_profile_pinned_to_the_jump_patch_is_flagged():
    rng = np.random.default_rng(3)
    lam = np.full((15, 15, 60), 5.0)
    lam[:, :, :2] = 3.0  # a void band at z = 0 (the fixedJump patch) ...
    lam[:, :, -2:] = 3.0  # ... on both sides of it
    h = structure.heterogeneity(_snap_from_counts(rng.poisson(lam)))
    assert h["pinned_to_jump"] and h["end_layers_z"] < -structure.PINNED_Z
    assert "pinned to the jump patch" in structure.summary_line([h, h])


def _smooth(rng, shape, lengths):
    """A unit-variance Gaussian random field with Gaussian spectra of the given lengths."""
    k2 = sum(
        (np.fft.fftfreq(n)[tuple(slice(None) if a == i else None for a in range(3))] * ell) ** 2
        for i, (n, ell) in enumerate(zip(shape, lengths, strict=True))
    )
    f = np.real(np.fft.ifftn(np.fft.fftn(rng.standard_normal(shape)) * np.exp(-2 * k2)))
    return f / f.std()


def test_the_structure_length_takes_the_counting_noise_out():
    """Counts drawn around a smooth density: with the Poisson variance removed from the zero
    lag, the lengths are the density's own (the plain correlation length is shortened by
    the noise share), elongation along gravity shows, and white noise has no structure."""
    rng = np.random.default_rng(5)
    shape = (32, 32, 96)
    lam = 5.0 * np.exp(0.5 * _smooth(rng, shape, (4.0, 4.0, 12.0)))
    s = _snap_from_counts(rng.poisson(lam))
    h = structure.heterogeneity(s)
    scale = s.particle_volume / np.prod(s.spacing)
    truth = structure.structure_lengths(lam * scale, 0.0)
    # the field's correlation is close to exp(-(pi r / 2 l)^2): integral scale l / sqrt(pi)
    assert truth["lateral"] == pytest.approx(4.0 / np.sqrt(np.pi), rel=0.1)
    assert truth["vertical"] == pytest.approx(12.0 / np.sqrt(np.pi), rel=0.1)
    assert h["structure_lateral_cells"] == pytest.approx(truth["lateral"], rel=0.1)
    assert h["structure_vertical_cells"] == pytest.approx(truth["vertical"], rel=0.1)
    assert h["structure_vertical_cells"] > 2 * h["structure_lateral_cells"]
    assert h["correlation_length_cells"] < 0.9 * h["structure_lateral_cells"]
    assert 3 <= h["structure_extent_cells"] <= 16
    # a structure wider than half the box: no decorrelation lag, said so
    wide = structure.structure_lengths(np.exp(0.5 * _smooth(rng, (12, 12, 24), (9, 9, 9))), 0.0)
    assert np.isnan(wide["lateral_extent"]) and wide["lateral"] > 1.5
    white = structure.heterogeneity(_snap_from_counts(rng.poisson(5.0, size=shape)))
    assert np.isnan(white["structure_lateral_cells"])
    assert "no structure above counting noise" in structure.summary_line([white])
