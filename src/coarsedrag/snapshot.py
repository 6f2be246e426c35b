"""The snapshot file: one HDF5 file per snapshot time, shared by every stage.

Layout (schema_version 1, SI units, gravity along -z; see docs/data-contract.md)::

    /                attrs schema_version, time, d_p, rho_p, rho_g, mu_g, gravity[3],
                           backend, source (+ optional scene, config)
    /grid            attrs origin[3], spacing[3], shape[3]   (fully periodic)
    /fields/phi      (nx, ny, nz)       solid volume fraction
    /fields/u_g      (nx, ny, nz, 3)    gas velocity
    /fields/p_g      (nx, ny, nz)       periodic part p'' of the gas pressure [Pa]
    /particles/x     (N, 3)             centres, wrapped into the box
    /particles/v     (N, 3)             velocities
    /particles/id    (N,)               stable ids
    /particles/f_drag (N, 3), optional  drag force per particle

Files are written to a temporary name and renamed when complete, so an interrupted
write never leaves a file that looks whole. :func:`read` validates everything
before any analysis sees the data.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
from numpy.typing import NDArray

SCHEMA_VERSION = 1
ROOT_ATTRS = (
    "schema_version",
    "time",
    "d_p",
    "rho_p",
    "rho_g",
    "mu_g",
    "gravity",
    "backend",
    "source",
)


class SnapshotError(ValueError):
    """A snapshot file that breaks the contract; the message names the file and the problem."""


@dataclass
class Snapshot:
    time: float
    d_p: float
    rho_p: float
    rho_g: float
    mu_g: float
    gravity: NDArray[np.float64]
    origin: NDArray[np.float64]
    spacing: NDArray[np.float64]
    phi: NDArray[np.float64]
    u_g: NDArray[np.float64]
    p_g: NDArray[np.float64]
    x: NDArray[np.float64]
    v: NDArray[np.float64]
    ids: NDArray[np.int64]
    f_drag: NDArray[np.float64] | None = None
    backend: str = "unknown"
    source: str = ""
    extra_attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, int, int]:
        s = self.phi.shape
        return (int(s[0]), int(s[1]), int(s[2]))

    @property
    def lengths(self) -> NDArray[np.float64]:
        return self.spacing * np.asarray(self.shape, dtype=np.float64)

    @property
    def n_particles(self) -> int:
        return int(self.x.shape[0])

    @property
    def particle_volume(self) -> float:
        return float(np.pi / 6.0 * self.d_p**3)

    def mean_slip(self) -> NDArray[np.float64]:
        """Domain mean gas velocity (volume-weighted by 1 - phi) minus mean particle velocity."""
        eps = 1.0 - self.phi
        ug = (eps[..., None] * self.u_g).sum(axis=(0, 1, 2)) / eps.sum()
        return np.asarray(ug - self.v.mean(axis=0))


def write(
    path: str | Path,
    snap: Snapshot,
    *,
    compression: str | None = "gzip",
    paraview: bool = True,
) -> Path:
    """Write ``snap`` atomically (temporary file, then rename).

    With ``paraview`` (default) the file also holds ``/paraview/*`` (the grid fields in
    XDMF's order) and a ``.xdmf`` sidecar is written beside it for ParaView.
    """
    from . import xdmf

    validate(snap, str(path))
    from .atomic import ensure_space, output

    path = Path(path)
    arrays = [snap.phi, snap.u_g, snap.p_g, snap.x, snap.v, snap.ids, snap.f_drag]
    raw = sum(np.asarray(a).nbytes for a in arrays if a is not None)
    # uncompressed size (+ the ParaView copies of the fields) is an upper bound of the file
    ensure_space(path, int(raw + (snap.phi.nbytes * 5 if paraview else 0) + 2**20))
    opts: dict[str, Any] = {"compression": compression, "shuffle": True} if compression else {}
    if compression == "gzip":
        opts["compression_opts"] = 1  # level 1: nearly the size of the default, twice as fast
    with output(path) as tmp, h5py.File(tmp, "w") as h5:
        h5.attrs.update(
            {
                "schema_version": SCHEMA_VERSION,
                "time": float(snap.time),
                "d_p": float(snap.d_p),
                "rho_p": float(snap.rho_p),
                "rho_g": float(snap.rho_g),
                "mu_g": float(snap.mu_g),
                "gravity": np.asarray(snap.gravity, dtype=np.float64),
                "backend": snap.backend,
                "source": snap.source,
                "units": "SI",
            }
        )
        for key, value in snap.extra_attrs.items():
            h5.attrs[key] = value
        grid = h5.create_group("grid")
        grid.attrs["origin"] = np.asarray(snap.origin, dtype=np.float64)
        grid.attrs["spacing"] = np.asarray(snap.spacing, dtype=np.float64)
        grid.attrs["shape"] = np.asarray(snap.shape, dtype=np.int64)
        fields = h5.create_group("fields")
        fields.create_dataset("phi", data=snap.phi, **opts)
        fields.create_dataset("u_g", data=snap.u_g, **opts)
        fields.create_dataset("p_g", data=snap.p_g, **opts)
        parts = h5.create_group("particles")
        parts.create_dataset("x", data=snap.x, **opts)
        parts.create_dataset("v", data=snap.v, **opts)
        parts.create_dataset("id", data=snap.ids, **opts)
        if snap.f_drag is not None:
            parts.create_dataset("f_drag", data=snap.f_drag, **opts)
        if paraview:
            xdmf.write_paraview_fields(h5, snap, **opts)
    if paraview:
        xdmf.write_sidecar(path, snap)
    return path


def _need(group: h5py.Group, name: str, where: str, integer: bool = False) -> NDArray[Any]:
    """A numeric dataset, converted: float64, or int64 with ``integer`` (then every value must
    be a whole finite number)."""
    full = f"{group.name.rstrip('/')}/{name}"
    if name not in group:
        raise SnapshotError(f"{where}: missing dataset {full}")
    data = np.asarray(group[name][...])
    if not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
        raise SnapshotError(f"{where}: dataset {full} has dtype {data.dtype}, expected numbers")
    if not integer:
        return data.astype(np.float64)
    if np.issubdtype(data.dtype, np.floating):
        if not np.all(np.isfinite(data)) or np.any(data != np.round(data)):
            raise SnapshotError(f"{where}: dataset {full} must hold whole numbers (ids)")
    return data.astype(np.int64)


def read(path: str | Path) -> Snapshot:
    """Read and validate a snapshot; SnapshotError names the file and what is wrong."""
    where = str(path)
    if not Path(path).is_file():
        raise SnapshotError(f"{where}: no such file")
    try:
        h5 = h5py.File(path, "r")
    except OSError as exc:
        raise SnapshotError(
            f"{where}: not a readable HDF5 file (truncated or corrupt?): {exc}"
        ) from None
    try:
        with h5:
            missing = [a for a in ROOT_ATTRS if a not in h5.attrs]
            if missing:
                raise SnapshotError(f"{where}: missing root attributes {', '.join(missing)}")
            if int(h5.attrs["schema_version"]) != SCHEMA_VERSION:
                raise SnapshotError(
                    f"{where}: schema_version {h5.attrs['schema_version']}, "
                    f"expected {SCHEMA_VERSION}"
                )
            for grp in ("grid", "fields", "particles"):
                if grp not in h5:
                    raise SnapshotError(f"{where}: missing group /{grp}")
            g = h5["grid"].attrs
            for a in ("origin", "spacing", "shape"):
                if a not in g:
                    raise SnapshotError(f"{where}: missing /grid attribute {a}")
            f, p = h5["fields"], h5["particles"]
            extra = {k: h5.attrs[k] for k in h5.attrs if k not in ROOT_ATTRS}
            snap = Snapshot(
                time=float(h5.attrs["time"]),
                d_p=float(h5.attrs["d_p"]),
                rho_p=float(h5.attrs["rho_p"]),
                rho_g=float(h5.attrs["rho_g"]),
                mu_g=float(h5.attrs["mu_g"]),
                gravity=np.asarray(h5.attrs["gravity"], dtype=np.float64),
                origin=np.asarray(g["origin"], dtype=np.float64),
                spacing=np.asarray(g["spacing"], dtype=np.float64),
                phi=_need(f, "phi", where),
                u_g=_need(f, "u_g", where),
                p_g=_need(f, "p_g", where),
                x=_need(p, "x", where),
                v=_need(p, "v", where),
                ids=_need(p, "id", where, integer=True),
                f_drag=_need(p, "f_drag", where) if "f_drag" in p else None,
                backend=str(h5.attrs["backend"]),
                source=str(h5.attrs["source"]),
                extra_attrs=extra,
            )
            shape = tuple(int(s) for s in g["shape"])
    except (OSError, KeyError) as exc:
        raise SnapshotError(f"{where}: unreadable ({exc})") from None
    if snap.shape != shape:
        raise SnapshotError(f"{where}: /fields/phi has shape {snap.shape}, /grid says {shape}")
    validate(snap, where)
    return snap


def validate(snap: Snapshot, where: str = "snapshot") -> None:
    """Check shapes, finiteness, ranges and that particles lie in the box."""
    problems = []
    if snap.phi.ndim != 3:
        raise SnapshotError(f"{where}: phi must be 3-D (nx, ny, nz), has shape {snap.phi.shape}")
    shape = snap.shape
    if snap.u_g.shape != (*shape, 3):
        problems.append(f"u_g has shape {snap.u_g.shape}, expected {(*shape, 3)}")
    if snap.p_g.shape != shape:
        problems.append(f"p_g has shape {snap.p_g.shape}, expected {shape}")
    n = snap.x.shape[0] if snap.x.ndim == 2 else -1
    if snap.x.ndim != 2 or snap.x.shape[1] != 3:
        problems.append(f"particles/x has shape {snap.x.shape}, expected (N, 3)")
    if snap.v.shape != snap.x.shape:
        problems.append(f"particles/v has shape {snap.v.shape}, expected {snap.x.shape}")
    if snap.ids.shape != (n,):
        problems.append(f"particles/id has shape {snap.ids.shape}, expected ({n},)")
    if snap.f_drag is not None and snap.f_drag.shape != snap.x.shape:
        problems.append(f"particles/f_drag has shape {snap.f_drag.shape}, expected {snap.x.shape}")
    if np.asarray(snap.spacing).shape != (3,) or np.any(np.asarray(snap.spacing) <= 0):
        problems.append(f"grid spacing {snap.spacing} must be three positive numbers")
    if snap.d_p <= 0 or snap.rho_p <= 0 or snap.rho_g <= 0 or snap.mu_g <= 0:
        problems.append("d_p, rho_p, rho_g and mu_g must be positive")
    if problems:
        raise SnapshotError(f"{where}: " + "; ".join(problems))
    for name, arr in (
        ("phi", snap.phi),
        ("u_g", snap.u_g),
        ("p_g", snap.p_g),
        ("particles/x", snap.x),
        ("particles/v", snap.v),
    ):
        bad = ~np.isfinite(arr)
        if bad.any():
            problems.append(f"{name} has {int(bad.sum())} non-finite values")
    if problems:
        raise SnapshotError(f"{where}: " + "; ".join(problems))
    if snap.phi.min() < 0 or snap.phi.max() >= 1:
        problems.append(f"phi outside [0, 1): min {snap.phi.min():.3g}, max {snap.phi.max():.3g}")
    lo = np.asarray(snap.origin)
    hi = lo + snap.lengths
    outside = np.any((snap.x < lo) | (snap.x >= hi), axis=1)
    if outside.any():
        problems.append(f"{int(outside.sum())} particles lie outside the box [{lo}, {hi})")
    if len(np.unique(snap.ids)) != n:
        problems.append("particle ids are not unique")
    if problems:
        raise SnapshotError(f"{where}: " + "; ".join(problems))
