"""The snapshot contract: round trip, atomic writes, clear errors on bad files."""

import h5py
import numpy as np
import pytest

from coarsedrag import snapshot
from coarsedrag.snapshot import SnapshotError

from .conftest import random_snapshot


def test_round_trip_is_exact(tmp_path, snap):
    path = snapshot.write(tmp_path / "s.h5", snap)
    back = snapshot.read(path)
    for name in ("phi", "u_g", "p_g", "x", "v", "ids", "spacing", "origin", "gravity"):
        assert np.array_equal(getattr(back, name), getattr(snap, name)), name
    assert back.time == snap.time and back.d_p == snap.d_p
    assert not list(tmp_path.glob(".*part*"))


def test_truncated_file_is_refused_with_its_name(tmp_path, snap):
    path = snapshot.write(tmp_path / "s.h5", snap)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(SnapshotError, match=r"s\.h5.*(truncated|unreadable)"):
        snapshot.read(path)


def test_missing_field_is_named(tmp_path, snap):
    path = snapshot.write(tmp_path / "s.h5", snap)
    with h5py.File(path, "a") as h5:
        del h5["fields/p_g"]
    with pytest.raises(SnapshotError, match="fields/p_g"):
        snapshot.read(path)


def test_nan_and_particles_outside_are_refused(tmp_path):
    s = random_snapshot()
    s.u_g[0, 0, 0, 1] = np.nan
    with pytest.raises(SnapshotError, match="u_g has 1 non-finite"):
        snapshot.write(tmp_path / "bad.h5", s)
    s = random_snapshot()
    s.x[3] = s.lengths + 1e-3
    with pytest.raises(SnapshotError, match="1 particles lie outside"):
        snapshot.write(tmp_path / "bad.h5", s)
    assert not (tmp_path / "bad.h5").exists()


def test_wrong_shape_is_refused():
    s = random_snapshot()
    s.p_g = s.p_g[:, :, :-1]
    with pytest.raises(SnapshotError, match="p_g has shape"):
        snapshot.validate(s)


def test_not_hdf5_at_all(tmp_path):
    p = tmp_path / "x.h5"
    p.write_text("hello")
    with pytest.raises(SnapshotError, match="x.h5"):
        snapshot.read(p)


def test_mean_slip(snap):
    slip = snap.mean_slip()
    eps = 1 - snap.phi
    expect = (eps * snap.u_g[..., 2]).sum() / eps.sum() - snap.v[:, 2].mean()
    assert slip[2] == pytest.approx(expect)


def test_export_through_meshio_reads_back_the_same_fields(tmp_path):
    """`coarsedrag export`: the grid as hexahedra (cell order = the snapshot's C order, each
    cell's centre where the snapshot puts it) and the particles as vertices, read back by
    meshio."""
    import meshio

    from coarsedrag import cli

    s = random_snapshot(seed=3, shape=(3, 4, 5), n=50)
    path = snapshot.write(tmp_path / "s.h5", s)
    assert cli.main(["export", str(path), "-o", str(tmp_path / "out.vtu")]) == 0
    grid = meshio.read(tmp_path / "out.vtu")
    hexes = grid.cells_dict["hexahedron"]
    assert hexes.shape == (60, 8)
    centres = grid.points[hexes].mean(axis=1)
    expected = (np.indices(s.shape).reshape(3, -1).T + 0.5) * s.spacing + s.origin
    np.testing.assert_allclose(centres, expected, rtol=1e-12)
    np.testing.assert_array_equal(grid.cell_data["phi"][0], s.phi.ravel())
    np.testing.assert_array_equal(grid.cell_data["u_g"][0], s.u_g.reshape(-1, 3))
    drag = grid.cell_data["drag_density"][0].sum(axis=0) * np.prod(s.spacing)
    np.testing.assert_allclose(drag, s.f_drag.sum(axis=0), rtol=1e-12)
    parts = meshio.read(tmp_path / "out.particles.vtu")
    np.testing.assert_array_equal(parts.points, s.x)
    np.testing.assert_array_equal(parts.cell_data["v"][0], s.v)
