"""ParaView-ready XDMF sidecars that point into the snapshot HDF5 (no copy of the particles).

XDMF numbers structured dimensions slowest first and ParaView draws the slowest one along
z, so the grid fields are referenced from ``/paraview/*``, copies of ``/fields/*`` stored
``[iz, iy, ix]`` (small next to the particles); the particles are referenced where they are.
Open ``<snapshot>.xdmf`` in ParaView with the "Xdmf3 Reader"; it shows two blocks, the
fluid grid (cell data phi, u_g, p_g) and the particles (point data v, id).
"""

from __future__ import annotations

import os
from pathlib import Path

import h5py
import numpy as np

from .snapshot import Snapshot

PARAVIEW_GROUP = "paraview"


def write_paraview_fields(h5: h5py.File, snap: Snapshot, **opts) -> None:
    """The grid fields in the [iz, iy, ix] order XDMF's structured meshes expect."""
    grp = h5.create_group(PARAVIEW_GROUP)
    grp.create_dataset("phi", data=np.ascontiguousarray(snap.phi.transpose(2, 1, 0)), **opts)
    grp.create_dataset("p_g", data=np.ascontiguousarray(snap.p_g.transpose(2, 1, 0)), **opts)
    grp.create_dataset("u_g", data=np.ascontiguousarray(snap.u_g.transpose(2, 1, 0, 3)), **opts)


def sidecar_text(h5_name: str, snap: Snapshot) -> str:
    nx, ny, nz = snap.shape
    n = snap.n_particles
    ox, oy, oz = (float(v) for v in snap.origin)
    dx, dy, dz = (float(v) for v in snap.spacing)

    def item(path: str, dims: str, ntype: str = "Float", precision: int = 8) -> str:
        return (
            f'<DataItem Dimensions="{dims}" NumberType="{ntype}" Precision="{precision}" '
            f'Format="HDF">{h5_name}:{path}</DataItem>'
        )

    cells = f"{nz} {ny} {nx}"
    return f"""<?xml version="1.0" ?>
<Xdmf Version="3.0">
 <Domain>
  <Grid Name="snapshot" GridType="Collection" CollectionType="Spatial">
   <Time Value="{snap.time:.12g}"/>
   <Grid Name="fluid" GridType="Uniform">
    <Topology TopologyType="3DCoRectMesh" Dimensions="{nz + 1} {ny + 1} {nx + 1}"/>
    <Geometry GeometryType="ORIGIN_DXDYDZ">
     <DataItem Dimensions="3" Format="XML">{oz:.12g} {oy:.12g} {ox:.12g}</DataItem>
     <DataItem Dimensions="3" Format="XML">{dz:.12g} {dy:.12g} {dx:.12g}</DataItem>
    </Geometry>
    <Attribute Name="phi" AttributeType="Scalar" Center="Cell">
     {item("/paraview/phi", cells)}
    </Attribute>
    <Attribute Name="p_g" AttributeType="Scalar" Center="Cell">
     {item("/paraview/p_g", cells)}
    </Attribute>
    <Attribute Name="u_g" AttributeType="Vector" Center="Cell">
     {item("/paraview/u_g", cells + " 3")}
    </Attribute>
   </Grid>
   <Grid Name="particles" GridType="Uniform">
    <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1"/>
    <Geometry GeometryType="XYZ">
     {item("/particles/x", f"{n} 3")}
    </Geometry>
    <Attribute Name="v" AttributeType="Vector" Center="Node">
     {item("/particles/v", f"{n} 3")}
    </Attribute>
    <Attribute Name="id" AttributeType="Scalar" Center="Node">
     {item("/particles/id", str(n), "Int", 8)}
    </Attribute>
   </Grid>
  </Grid>
 </Domain>
</Xdmf>
"""


def write_sidecar(h5_path: Path, snap: Snapshot) -> Path:
    """``<snapshot>.xdmf`` beside ``h5_path`` (atomic)."""
    h5_path = Path(h5_path)
    out = h5_path.with_suffix(".xdmf")
    tmp = out.with_name(f".{out.name}.part-{os.getpid()}")
    tmp.write_text(sidecar_text(h5_path.name, snap))
    os.replace(tmp, out)
    return out
