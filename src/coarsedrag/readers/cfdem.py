"""Reading a coarsedrag-generated CFDEMcoupling case into a snapshot.

The gas comes from ``CFD/<time>/`` (``U``, ``p``, ``voidfraction``; reconstructed ascii,
parsed like the DPMFoam fields), the particles from the LIGGGHTS ``dump custom`` written
at the same moment (``DEM/post/dump.<step>``, step = time / DEM step). cfdemSolverPimple is
incompressible: ``p`` is kinematic and, with the ``staticPressure`` drive, already the
periodic part, so p_g = rho_g p with its mean removed. The drag per particle is recomputed
from the fields with the solver's Wen & Yu (model A) because the dump's coupling force also
holds the pressure-gradient and static-pressure forces.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..snapshot import Snapshot
from . import liggghts, openfoam


def dump_for_time(case: Path, meta: dict[str, object], time: float) -> Path:
    """The dump file written at ``time`` (nearest step, within one coupling interval)."""
    prefix = Path(case) / str(meta["dump"])
    dt_dem = float(meta["dem_dt"])  # type: ignore[arg-type]
    want = time / dt_dem
    have = liggghts.frames(prefix)
    if not have:
        raise liggghts.DumpError(f"{prefix}.*: no LIGGGHTS dump files")
    step = min(have, key=lambda s: abs(s - want))
    if abs(step - want) > int(meta["couple_every"]) + 1:  # type: ignore[call-overload]
        raise liggghts.DumpError(
            f"{prefix}.*: no dump at t = {time:.6g} s (step {want:.0f}); nearest is step {step}"
        )
    return have[step]


def read_snapshot(case: Path, time: float, *, check_mesh: bool = True) -> Snapshot:
    case = Path(case)
    meta = openfoam.case_metadata(case)
    cfd = case / "CFD"
    shape = tuple(int(s) for s in meta["shape"])  # type: ignore[union-attr]
    lengths = np.asarray(meta["lengths"], dtype=np.float64)
    n_cells = int(np.prod(shape))
    if check_mesh:
        openfoam.check_uniform_mesh(cfd, shape, lengths)  # type: ignore[arg-type]
    tdir = openfoam.nearest_time(cfd, time, 0.5 * float(meta["dt"]))  # type: ignore[arg-type]
    eps = openfoam.to_grid(
        openfoam.read_internal_field(tdir / "voidfraction", n_cells, 1),
        shape,  # type: ignore[arg-type]
    )
    u_g = openfoam.to_grid(
        openfoam.read_internal_field(tdir / "U", n_cells, 3),
        shape,  # type: ignore[arg-type]
    )
    p_kin = openfoam.to_grid(
        openfoam.read_internal_field(tdir / "p", n_cells, 1),
        shape,  # type: ignore[arg-type]
    )
    mat = meta["material"]
    assert isinstance(mat, dict)
    rho_g = float(mat["rho_g"])
    frame = liggghts.read_frame(
        dump_for_time(case, meta, float(tdir.name)),
        require=("id", "x", "y", "z", "vx", "vy", "vz"),
    )
    n = int(meta["n_particles"])  # type: ignore[call-overload]
    if frame.n != n:
        raise liggghts.DumpError(
            f"{case}: the dump at t = {tdir.name} s holds {frame.n} particles, the case {n} "
            "(lost particles?)"
        )
    if "radius" in frame.columns:
        d = 2.0 * frame.columns["radius"]
        if np.abs(d - float(meta["d_p"])).max() > 1e-9 * float(meta["d_p"]):  # type: ignore[arg-type]
            raise liggghts.DumpError(
                f"{case}: the dump's particle diameters differ from d_p = {meta['d_p']} m"
            )
    x = np.mod(frame.vector("x", "y", "z") - frame.box[:, 0], lengths)
    x[x >= lengths] = 0.0
    p = rho_g * p_kin
    return Snapshot(
        time=float(tdir.name),
        **openfoam.snapshot_constants(meta),  # type: ignore[arg-type]
        spacing=lengths / np.asarray(shape),
        phi=1.0 - eps,
        u_g=u_g,
        p_g=p - p.mean(),
        x=x,
        v=frame.vector("vx", "vy", "vz"),
        ids=frame.columns["id"].astype(np.int64),
        backend=str(meta["application"]),
        source=f"{tdir.resolve()} + LIGGGHTS step {frame.step}",
    )
