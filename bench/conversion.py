"""Conversion speed: a DPMFoam-format written time with 1 million particles -> snapshot HDF5.

Writes a time directory in exactly the ascii layout DPMFoam v1912 writes (fields U.air,
alpha.air, p on an 80 x 80 x 320 grid; lagrangian positions "(x y z) celli", U, d, origId,
origProcId), then times the reader and the HDF5 + XDMF writer.
Run: .venv/bin/python bench/conversion.py [--particles 1e6]
"""

from __future__ import annotations

import argparse
import json
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from coarsedrag import snapshot
from coarsedrag.readers import openfoam

HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""
FOOTER = "\n// ************************************************************************* //\n"


def write_field(path: Path, cls: str, values: np.ndarray) -> None:
    rows = values.reshape(len(values), -1)
    fmt = "%.12g" if rows.shape[1] == 1 else "(" + " ".join(["%.12g"] * rows.shape[1]) + ")"
    with open(path, "w") as fh:
        fh.write(HEADER.format(cls=cls, obj=path.name))
        fh.write(
            f"dimensions [0 0 0 0 0 0 0];\n\ninternalField   nonuniform List<scalar>\n"
            f"{len(rows)}\n(\n"
        )
        np.savetxt(fh, rows, fmt=fmt)
        fh.write(")\n;\n\nboundaryField\n{\n}\n" + FOOTER)


def write_cloud_file(path: Path, rows: np.ndarray, fmt: str) -> None:
    with open(path, "w") as fh:
        fh.write(HEADER.format(cls="Cloud<basicKinematicCollidingParcel>", obj=path.name))
        fh.write(f"\n{len(rows)}\n(\n")
        np.savetxt(fh, rows, fmt=fmt)
        fh.write(")\n" + FOOTER)


def make_case(root: Path, n: int, shape=(80, 80, 320), d_p=75e-6) -> float:
    rng = np.random.default_rng(0)
    h = 3 * d_p
    lengths = np.asarray(shape) * h
    t = 0.0123
    tdir = root / f"{t:g}"
    cloud = tdir / "lagrangian" / "kinematicCloud"
    cloud.mkdir(parents=True)
    ncell = int(np.prod(shape))
    write_field(tdir / "alpha.air", "volScalarField", 0.9 + 0.01 * rng.random(ncell))
    write_field(tdir / "p", "volScalarField", rng.standard_normal(ncell))
    write_field(tdir / "U.air", "volVectorField", rng.standard_normal((ncell, 3)))
    mesh = root / "constant" / "polyMesh"
    mesh.mkdir(parents=True)
    axes = [np.linspace(0, length, count + 1) for length, count in zip(lengths, shape, strict=True)]
    zz, yy, xx = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")  # x fastest
    pts = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])
    write_cloud_file(mesh / "points", pts, "(%.12g %.12g %.12g)")
    x = rng.random((n, 3)) * lengths
    cell = np.zeros((n, 1))
    write_cloud_file(cloud / "positions", np.hstack([x, cell]), "(%.12g %.12g %.12g) %d")
    write_cloud_file(cloud / "U", rng.standard_normal((n, 3)), "(%.12g %.12g %.12g)")
    write_cloud_file(cloud / "d", np.full((n, 1), d_p), "%.12g")
    write_cloud_file(cloud / "origId", np.arange(n)[:, None], "%d")
    write_cloud_file(cloud / "origProcId", np.zeros((n, 1)), "%d")
    meta = {
        "case": "bench",
        "application": "DPMFoam",
        "d_p": d_p,
        "phi": 0.1,
        "dt": 1e-4,
        "shape": list(shape),
        "lengths": lengths.tolist(),
        "snapshot_times": [t],
        "pressure_jump": -1000.0,
        "material": {"rho_p": 1500.0, "rho_g": 1.3, "mu_g": 1.8e-5, "gravity": 9.81},
    }
    (root / "coarsedrag.json").write_text(json.dumps(meta))
    return t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--particles", type=float, default=1e6)
    args = ap.parse_args()
    n = int(args.particles)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        t0 = time.perf_counter()
        t = make_case(root, n)
        size = sum(f.stat().st_size for f in root.rglob("*") if f.is_file()) / 1e6
        print(
            f"# {platform.machine()}; {n:,} particles, 80x80x320 cells, {size:.0f} MB ascii "
            f"(written in {time.perf_counter() - t0:.1f} s)"
        )
        t1 = time.perf_counter()
        snap = openfoam.read_snapshot(root, t)
        t2 = time.perf_counter()
        snapshot.write(root / "s.h5", snap)
        t3 = time.perf_counter()
        back = snapshot.read(root / "s.h5")
        t4 = time.perf_counter()
        assert back.n_particles == n
        print(f"read OpenFOAM case      {t2 - t1:6.2f} s")
        mb = (root / "s.h5").stat().st_size / 1e6
        print(f"write HDF5 + XDMF       {t3 - t2:6.2f} s   ({mb:.0f} MB)")
        print(f"read + validate HDF5    {t4 - t3:6.2f} s")
        print(f"conversion total        {t3 - t1:6.2f} s")


if __name__ == "__main__":
    main()
