"""Initial packings: LIGGGHTS (real) and the numpy fallback."""

import shutil

import numpy as np
import pytest

from coarsedrag import config, packing, physics

needs_liggghts = pytest.mark.skipif(shutil.which("liggghts") is None, reason="no LIGGGHTS")
L = (24 * 75e-6, 24 * 75e-6, 48 * 75e-6)
D = 75e-6


def face_share(x, lengths, shell):
    """Share of particles within ``shell`` of a face, and the share of the volume it is."""
    box = np.asarray(lengths)
    near = (np.min(np.minimum(x, box - x), axis=1) < shell).mean()
    return near, 1 - np.prod((box - 2 * shell) / box)


@needs_liggghts
@pytest.mark.solver
@pytest.mark.parametrize("phi", [0.02, 0.3])
def test_liggghts_packing_exact_overlap_free_uniform(tmp_path, phi):
    n = int(round(phi * np.prod(L) / (np.pi / 6 * D**3)))
    mat = physics.Material()  # Table 1
    x = packing.liggghts_packing(n, L, D, tmp_path / "a", mat, seed=2)
    assert x.shape == (n, 3)
    assert np.all((x >= 0) & (x < np.asarray(L)))
    assert packing.min_periodic_distance(x, L) >= D  # no overlap, across the faces too
    near, vol = face_share(x, L, 2 * D)
    sigma = np.sqrt(vol * (1 - vol) / n)
    assert abs(near - vol) < 4 * sigma + 0.005, (near, vol)  # no thin outer layer
    again = packing.liggghts_packing(n, L, D, tmp_path / "b", mat, seed=2)
    np.testing.assert_array_equal(x, again)  # seeded: reproducible
    assert (tmp_path / "a" / "in.liggghts_pack").exists()


def test_liggghts_input_uses_prime_seeds_and_exact_count():
    text = packing.liggghts_input(1234, L, D, physics.Material(), seed=5)
    assert "particles_in_region 1234" in text and "group extra id > 1234" in text
    assert "soft_particles yes" in text
    seeds = [
        int(w)
        for line in text.splitlines()
        for i, w in enumerate(line.split())
        if i > 0 and line.split()[i - 1] in ("seed", "particletemplate/sphere")
    ]
    assert seeds and all(s > 10000 and all(s % p for p in range(2, int(s**0.5) + 1)) for s in seeds)


def test_dump_reader_reports_truncation(tmp_path):
    p = tmp_path / "d.dump"
    p.write_text(
        "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n0 1\n"
        "0 1\n0 1\nITEM: ATOMS id x y z radius\n1 0.1 0.1 0.1 0.01\n"
    )
    with pytest.raises(packing.PackingError, match="header says 3 atoms"):
        packing.read_liggghts_dump(p)


def test_random_packing_is_uniform_to_the_faces():
    n = 6000
    box = (30e-4, 30e-4, 30e-4)
    x = packing.random_packing(n, box, 1e-4, seed=1)
    assert packing.min_periodic_distance(x, box) >= 1e-4
    near, vol = face_share(x, box, 2e-4)
    assert abs(near - vol) < 4 * np.sqrt(vol * (1 - vol) / n) + 0.005


def test_packing_limit_is_enforced_by_the_config():
    cfg = config.load()
    cfg["cases"] = [{"d_p": 75e-6, "phi": 0.32}]
    with pytest.raises(config.ConfigError, match="densest initial packing"):
        config.validate(cfg)
