"""A snapshot to files other tools read, through meshio: the grid as hexahedra with the
cell fields (phi, u_g, p_g and, where the snapshot has it, the resolved drag force density
sum f_drag / V_cell) and the particles as vertices with their velocity and drag.

``coarsedrag export SNAPSHOT.h5 -o out.vtu`` writes ``out.vtu`` (grid) and
``out.particles.vtu``; any meshio format with hexahedra and vertices works (``--format``).
ParaView also opens the snapshot itself through its XDMF sidecar; this is for tools that
read VTK, Gmsh, Xdmf, ... files only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .snapshot import Snapshot


def grid_mesh(snap: Snapshot):
    """The snapshot's grid as a meshio hexahedral mesh with its cell fields."""
    import meshio

    nx, ny, nz = snap.shape
    axes = [snap.origin[a] + snap.spacing[a] * np.arange(n + 1) for a, n in enumerate(snap.shape)]
    px, py, pz = np.meshgrid(*axes, indexing="ij")
    points = np.column_stack([px.ravel(), py.ravel(), pz.ravel()])

    def pid(i, j, k):
        return (i * (ny + 1) + j) * (nz + 1) + k

    i, j, k = (
        a.ravel() for a in np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    )
    hexes = np.column_stack(
        [
            pid(i, j, k),
            pid(i + 1, j, k),
            pid(i + 1, j + 1, k),
            pid(i, j + 1, k),
            pid(i, j, k + 1),
            pid(i + 1, j, k + 1),
            pid(i + 1, j + 1, k + 1),
            pid(i, j + 1, k + 1),
        ]
    )
    data = {
        "phi": [snap.phi.reshape(-1)],
        "u_g": [snap.u_g.reshape(-1, 3)],
        "p_g": [snap.p_g.reshape(-1)],
    }
    if snap.f_drag is not None:
        from . import kernels

        force = kernels.scatter(snap.x, snap.f_drag, snap.shape, snap.spacing, "cell")
        data["drag_density"] = [force.reshape(-1, 3) / float(np.prod(snap.spacing))]
    return meshio.Mesh(points, [("hexahedron", hexes)], cell_data=data)


def particle_mesh(snap: Snapshot):
    """The particles as meshio vertices with id, velocity and (where present) drag."""
    import meshio

    n = snap.n_particles
    data = {"id": [snap.ids.astype(np.int64)], "v": [snap.v]}
    if snap.f_drag is not None:
        data["f_drag"] = [snap.f_drag]
    return meshio.Mesh(snap.x, [("vertex", np.arange(n).reshape(-1, 1))], cell_data=data)


def export(snap: Snapshot, out: Path, file_format: str | None = None) -> list[Path]:
    """Write the grid to ``out`` and the particles next to it (``<stem>.particles<suffix>``)."""
    out = Path(out)
    parts = out.with_name(f"{out.stem}.particles{out.suffix}")
    from .atomic import output

    written = []
    for mesh, path in ((grid_mesh(snap), out), (particle_mesh(snap), parts)):
        with output(path) as tmp:
            tmp_named = tmp.with_suffix(path.suffix)  # meshio picks the format by suffix
            mesh.write(tmp_named, file_format=file_format)
            tmp_named.replace(tmp)
        written.append(path)
    return written
