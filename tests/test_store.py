"""ParaView sidecars, pictures and the command line."""

import numpy as np
import pytest

from coarsedrag import cli, pictures, snapshot

from .conftest import random_snapshot


def test_xdmf_sidecar_opens_with_fields_and_particles_in_place(tmp_path):
    pv = pytest.importorskip("pyvista")
    s = random_snapshot(shape=(4, 5, 6), n=60)
    path = snapshot.write(tmp_path / "s.h5", s)
    blocks = pv.read(path.with_suffix(".xdmf"))
    fluid, parts = blocks[0], blocks[1]
    assert fluid.n_cells == 4 * 5 * 6
    np.testing.assert_allclose(fluid.bounds[1::2], s.lengths, rtol=1e-6)
    # each cell carries the phi of the cell that contains its centre
    centres = fluid.cell_centers().points
    ijk = np.floor(centres / s.spacing).astype(int)
    np.testing.assert_allclose(fluid.cell_data["phi"], s.phi[ijk[:, 0], ijk[:, 1], ijk[:, 2]])
    np.testing.assert_allclose(fluid.cell_data["u_g"], s.u_g[ijk[:, 0], ijk[:, 1], ijk[:, 2]])
    np.testing.assert_allclose(parts.points, s.x, rtol=1e-12)
    np.testing.assert_allclose(parts.point_data["v"], s.v)


def test_phi_picture_is_drawn(tmp_path):
    s = random_snapshot(shape=(6, 6, 12), n=100)
    out = pictures.phi_picture(s, tmp_path / "phi.png")
    import matplotlib.pyplot as plt

    img = plt.imread(out)
    assert img.shape[0] > 300 and img.shape[1] > 600
    assert img[..., :3].std() > 0.05  # not blank


def test_inspect_summarises_a_valid_file(tmp_path, capsys):
    s = random_snapshot()
    path = snapshot.write(tmp_path / "s.h5", s)
    assert cli.main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    assert "valid" in out and f"N = {s.n_particles:,}" in out
    assert f"{s.n_particles * s.particle_volume / np.prod(s.lengths):.6f}" in out


def test_inspect_names_the_bad_file_and_fails(tmp_path, capsys):
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
    assert cli.main(["inspect", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "INVALID" in err and "bad.h5" in err


def test_filter_command_writes_a_table(tmp_path, capsys):
    s = random_snapshot(shape=(6, 6, 6), n=500)
    path = snapshot.write(tmp_path / "s.h5", s)
    out = tmp_path / "t.csv"
    assert (
        cli.main(["filter", str(path), "-o", str(out), "-w", "1", "3", "--parcel-sizes", "1", "8"])
        == 0
    )
    import pandas as pd

    t = pd.read_csv(out)
    assert set(t["method"]) == {"eulerian", "lagrangian", "parcel"}
    assert set(t["filter_cells"]) == {1, 3} and set(t["n_p"]) == {1, 8}
    assert cli.main(["filter", str(path), "-o", str(out), "-w", "2"]) == 2
    assert "odd" in capsys.readouterr().err
