"""Filtered drag coefficients of one snapshot (method.md section 4).

Each method returns, per sample (a cell for ``eulerian``, a particle or parcel for
``lagrangian``) and per direction, the filtered solid fraction ``phi_f``, the filtered
drag force component ``force`` (the right-hand side of the method's equation), the
filtered slip component ``slip`` and Wen & Yu at the filtered quantities in both forms
(``beta_model["A"]``: the paper's, eps^-1.65; ``beta_model["B"]``: OpenFOAM's
``WenYuDrag``, eps^-2.65). The filtered coefficient is ``force / slip``; binning
(:mod:`coarsedrag.binning`) applies the near-zero-slip rule.

Which resolved quantities (:class:`Convention`, method.md "Which resolved quantities"):

* ``resolved_force='solver'`` (default): the force the fine simulation applied. The
  solver's own phi (``fields/phi``); u_s per cell from the particles in the cell; the
  Lagrangian resolved force is the snapshot's ``particles/f_drag``, the Eulerian one
  sum_{i in cell} f_drag,i / V_cell; filtered values are gathered at a particle as the
  solver gathered the resolved ones (phi of the particle's cell, u_g by the solver's
  interpolation). A one-cell filter then gives exactly 1 for the Lagrangian coefficient.
* ``resolved_force='recomputed'``: the paper's authors' convention (their public
  ``coarseningFoam``): phi and u_s re-mapped from the particles with the
  Pepiot-Desjardins kernel (``mapping``), Wen & Yu model A recomputed with the gas values
  at each particle taken as the kernel-weighted mean over the same cells, and the filtered
  values gathered with the same kernel (so that one cell gives exactly 1 as well).
* Pressure-gradient terms follow the fine solver's formulation (``solver_form``):
  DPMFoam and MPPICFoam are model B (the particles feel no pressure-gradient force; its
  effect sits inside f_drag): no resolved pressure term. CFDEMcoupling is model A
  (``gradPForce``): Eq. 15/16's -V_p dp|_i + V_p d<p>|_i and the Eulerian
  -<phi dp>_G + phi_f d<p>_G apply. The mean-gradient part of p cancels exactly from
  both (it is linear), so the snapshot's periodic p'' is enough.

Conventions: the Eulerian coefficient is per unit mixture volume, the Lagrangian one
per particle.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from . import filtering, physics
from .snapshot import Snapshot

FloatArray = NDArray[np.float64]
AXES = {"x": 0, "y": 1, "z": 2}
FORMS = ("A", "B")
ResolvedForce = Literal["solver", "recomputed"]


class MissingDragError(ValueError):
    """The snapshot has no per-particle drag, which ``resolved_force='solver'`` needs."""


@dataclass(frozen=True)
class Convention:
    """How resolved and filtered quantities are defined (see the module docstring).

    ``interpolation``: the solver's gas interpolation at particles (``cell`` or
    ``trilinear``); ``filtered_interpolation``: ``consistent`` (gather the filtered values
    as the resolved ones were) or ``trilinear``."""

    resolved_force: ResolvedForce = "solver"
    solver_form: Literal["A", "B"] = "B"
    interpolation: Literal["cell", "trilinear"] = "cell"
    mapping: filtering.Mapping = "kernel"
    filtered_interpolation: Literal["consistent", "trilinear"] = "consistent"

    @property
    def pressure_terms(self) -> bool:
        """Explicit resolved pressure-gradient terms: only for a model-A fine solver."""
        return self.solver_form == "A"

    @property
    def gather_u(self) -> str:
        """Scheme gathering the filtered gas velocity (and pressure gradient) at a particle."""
        if self.filtered_interpolation == "trilinear":
            return "trilinear"
        return self.interpolation if self.resolved_force == "solver" else self.mapping

    @property
    def gather_phi(self) -> str:
        """Scheme gathering the filtered phi at a particle (the solver: its own cell)."""
        if self.filtered_interpolation == "trilinear":
            return "trilinear"
        return "cell" if self.resolved_force == "solver" else self.mapping

    def describe(self) -> dict[str, str | bool]:
        return {
            "resolved_force": self.resolved_force,
            "solver_form": self.solver_form,
            "pressure_terms": self.pressure_terms,
            "interpolation": self.interpolation,
            "mapping": self.mapping if self.resolved_force == "recomputed" else "cell count",
            "filtered_at_particle": f"u_g: {self.gather_u}, phi: {self.gather_phi}",
        }


def solver_form(snap: Snapshot) -> Literal["A", "B"]:
    """The fine solver's drag form: ``A`` for CFDEMcoupling, ``B`` for DPMFoam/MPPICFoam."""
    form = str(snap.extra_attrs.get("drag_form", ""))
    if form in ("A", "B"):
        return form  # type: ignore[return-value]
    return "A" if "cfdem" in snap.backend.lower() else "B"


def convention_for(
    snap: Snapshot,
    resolved_force: ResolvedForce = "solver",
    interpolation: str | None = None,
    mapping: filtering.Mapping = "kernel",
    filtered_interpolation: str = "consistent",
) -> Convention:
    """The convention for ``snap``: its solver's drag form and gas interpolation (from the
    snapshot's attributes, which the conversion writes; ``interpolation`` overrides)."""
    interp = interpolation or str(snap.extra_attrs.get("interpolation", "cell"))
    return Convention(
        resolved_force,
        solver_form(snap),
        "cell" if interp == "cell" else "trilinear",  # type: ignore[arg-type]
        mapping,
        filtered_interpolation,  # type: ignore[arg-type]
    )


def model_betas(
    phi_f: FloatArray, slip_mag: FloatArray, d_p: float, rho_g: float, mu_g: float, volume: bool
) -> dict[str, FloatArray]:
    """Wen & Yu at filtered values in both forms, per particle or (``volume``) per mixture
    volume: A = beta_i (eps^-1.65), B = A / eps (OpenFOAM's WenYuDrag)."""
    a = physics.wen_yu_beta_particle(phi_f, slip_mag, d_p, rho_g, mu_g)
    if volume:
        a = a * phi_f / physics.particle_volume(d_p)
    return {"A": a, "B": a / (1.0 - phi_f)}


@dataclass
class Samples:
    method: str
    filter_cells: int
    n_p: int
    phi_f: FloatArray
    force: dict[str, FloatArray]
    slip: dict[str, FloatArray]
    beta_model: dict[str, FloatArray] = field(default_factory=dict)


@dataclass
class GridState:
    """The resolved grid fields of one snapshot, shared by every filter width.

    ``force``: the resolved drag force density per cell (N/m^3), ``(nx, ny, nz, 3)``."""

    phi: FloatArray
    u_s: FloatArray
    u_g: FloatArray
    p_g: FloatArray
    grad_p: FloatArray
    force: FloatArray
    spacing: FloatArray
    convention: Convention


def _need_drag(snap: Snapshot) -> FloatArray:
    if snap.f_drag is None:
        raise MissingDragError(
            f"{snap.source or 'snapshot'}: no particles/f_drag, which "
            "analysis.resolved_force: solver needs (the force the solver applied); convert the "
            "run again with this version, or set analysis.resolved_force: recomputed"
        )
    return np.asarray(snap.f_drag, dtype=np.float64)


def grid_state(snap: Snapshot, conv: Convention | None = None) -> GridState:
    """phi, u_s and the resolved force density per cell under ``conv``."""
    from . import kernels  # compiled mapping; filtering.map_to_grid is its reference

    conv = conv or convention_for(snap)
    v_cell = float(np.prod(snap.spacing))
    vp = snap.particle_volume
    solver = conv.resolved_force == "solver"
    columns = [np.full(snap.n_particles, vp), vp * snap.v]
    if solver:
        columns.append(_need_drag(snap))
    both = (
        kernels.scatter(
            snap.x,
            np.column_stack(columns),
            snap.shape,
            snap.spacing,
            "cell" if solver else conv.mapping,
        )
        / v_cell
    )
    deposited, mom = both[..., 0], both[..., 1:4]
    if solver:
        phi = np.asarray(snap.phi, dtype=np.float64)
        force = both[..., 4:7]
    else:
        phi = deposited
        if phi.max() >= 1.0:
            raise ValueError(
                f"particles mapped to the grid give a solid fraction of {phi.max():.3g} >= 1 "
                f"in {int((phi >= 1).sum())} cells: particles overlap, or the cells "
                f"({snap.spacing[0] / snap.d_p:.3g} d_p) are too small for the "
                f"{conv.mapping} mapping"
            )
    safe = np.where(deposited > 0, deposited, 1.0)[..., None]
    u_s = np.where(deposited[..., None] > 0, mom / safe, 0.0)
    if not solver:
        rel = snap.u_g - u_s
        beta = model_betas(
            phi, np.linalg.norm(rel, axis=-1), snap.d_p, snap.rho_g, snap.mu_g, volume=True
        )["A"]
        force = beta[..., None] * rel
    grad_p = filtering.gradient(snap.p_g, snap.spacing)
    return GridState(phi, u_s, snap.u_g, snap.p_g, grad_p, force, np.asarray(snap.spacing), conv)


def eulerian(
    snap: Snapshot,
    width: int,
    directions: tuple[str, ...] = ("z",),
    state: GridState | None = None,
) -> Samples:
    """Filtered two-fluid drag per cell:
    beta_f (u~_g - u~_s) = <F>_G [- <phi dp>_G + phi_f d<p>_G for a model-A solver]."""
    st = state or grid_state(snap)
    _, ug_f = filtering.favre_filter(1.0 - st.phi, st.u_g, width)
    phi_f, us_f = filtering.favre_filter(st.phi, st.u_s, width)
    slip_vec = ug_f - us_f
    force, slip = {}, {}
    grad_pf = filtering.box_filter(st.grad_p, width) if st.convention.pressure_terms else None
    for d in directions:
        a = AXES[d]
        f = filtering.box_filter(st.force[..., a], width)
        if grad_pf is not None:
            f = (
                f
                - filtering.box_filter(st.phi * st.grad_p[..., a], width)
                + phi_f * grad_pf[..., a]
            )
        force[d] = f.ravel()
        slip[d] = slip_vec[..., a].ravel()
    betas = model_betas(
        phi_f, np.linalg.norm(slip_vec, axis=-1), snap.d_p, snap.rho_g, snap.mu_g, volume=True
    )
    return Samples(
        "eulerian", width, 1, phi_f.ravel(), force, slip, {k: b.ravel() for k, b in betas.items()}
    )


def resolved_particle_force(snap: Snapshot, state: GridState, axis: int) -> FloatArray:
    """The resolved force on each particle along ``axis`` (Eq. 15's first terms): the
    solver's f_drag [- V_p dp|_i for a model-A solver], or Wen & Yu model A recomputed
    with kernel-gathered gas values (``recomputed``)."""
    from . import kernels

    conv = state.convention
    vp = snap.particle_volume
    if conv.resolved_force == "solver":
        out = _need_drag(snap)[:, axis].copy()
    else:
        fields = np.stack([*np.moveaxis(state.u_g, -1, 0), state.phi], axis=0)
        g = kernels.gather(fields, snap.x, snap.spacing, conv.mapping)
        rel = g[:, :3] - snap.v
        beta = physics.wen_yu_beta_particle(
            g[:, 3], np.linalg.norm(rel, axis=1), snap.d_p, snap.rho_g, snap.mu_g
        )
        out = beta * rel[:, axis]
    if conv.pressure_terms:
        gp = kernels.gather(state.grad_p[..., axis][None], snap.x, snap.spacing, conv.gather_u)
        out -= vp * gp[:, 0]
    return out


def lagrangian(
    snap: Snapshot,
    width: int,
    directions: tuple[str, ...] = ("z",),
    state: GridState | None = None,
) -> Samples:
    """Fluid coarsening per particle (Eq. 15), the straightforward numpy version:
    beta_f (u~_g|i - v_i) = F_i [+ V_p d<p>|i for a model-A solver]."""
    st = state or grid_state(snap)
    conv = st.convention
    vp = snap.particle_volume
    _, ug_f = filtering.favre_filter(1.0 - st.phi, st.u_g, width)
    phi_f = filtering.box_filter(st.phi, width)
    x, h = snap.x, snap.spacing
    ugf_i = filtering.interpolate(ug_f, x, h, conv.gather_u)  # type: ignore[arg-type]
    phif_i = filtering.interpolate(phi_f, x, h, conv.gather_phi)  # type: ignore[arg-type]
    slip_vec = ugf_i - snap.v
    force, slip = {}, {}
    for d in directions:
        a = AXES[d]
        f = resolved_particle_force(snap, st, a)
        if conv.pressure_terms:
            gpf = filtering.box_filter(st.grad_p[..., a], width)
            f = f + vp * filtering.interpolate(gpf, x, h, conv.gather_u)  # type: ignore[arg-type]
        force[d] = f
        slip[d] = slip_vec[:, a]
    betas = model_betas(
        phif_i, np.linalg.norm(slip_vec, axis=1), snap.d_p, snap.rho_g, snap.mu_g, volume=False
    )
    return Samples("lagrangian", width, 1, phif_i, force, slip, betas)


def parcel_seeds(n: int, fraction: float = 1.0, seed: int = 0) -> NDArray[np.int64]:
    """The particles that seed a parcel: all ``n``, or a random ``fraction`` of them (sorted;
    the same for the same ``seed``)."""
    if fraction >= 1.0:
        return np.arange(n)
    rng = np.random.default_rng(seed)
    return np.sort(rng.choice(n, size=max(1, int(round(fraction * n))), replace=False))


NEIGHBOUR_BYTES = 2**28
"""The largest (Q, n_p) neighbour array :func:`parcels` holds at once (256 MiB): beyond it the
seeds go in chunks and the indices are not kept (31.5 M particles at n_p = 125 would be 31 GB)."""


def parcels(
    snap: Snapshot,
    width: int,
    n_p: int,
    directions: tuple[str, ...] = ("z",),
    state: GridState | None = None,
    seeds: NDArray[np.int64] | None = None,
    neighbours: NDArray[np.int64] | None = None,
    max_neighbour_bytes: int = NEIGHBOUR_BYTES,
) -> tuple[Samples, FloatArray, NDArray[np.int64] | None]:
    """Parcels of ``n_p`` (Eq. 16) as samples, the straightforward path beside
    :func:`lagrangian_tables` (whose binned parcel rows it repeats; tested): each seed (all
    particles, or ``seeds``) and its ``n_p - 1`` nearest neighbours (periodic), the mean
    resolved force and velocity, filtered values gathered at the parcel's centre. Returns the
    samples, the centres (Q, 3) where a second marker is gathered, and the (Q, n_p)
    neighbour indices (``neighbours``: those of a previous call with the same seeds, reused
    across widths), or None where they would exceed ``max_neighbour_bytes``: then the seeds
    are taken in chunks of that size and the indices found again at the next call."""
    from . import kernels

    st = state or grid_state(snap)
    conv = st.convention
    vp = snap.particle_volume
    x, h = snap.x, snap.spacing
    seeds = np.arange(snap.n_particles) if seeds is None else np.asarray(seeds, dtype=np.int64)
    forces = {d: resolved_particle_force(snap, st, AXES[d]) for d in directions}
    chunk = max(1, int(max_neighbour_bytes) // (8 * n_p))
    keep = neighbours is not None or len(seeds) <= chunk
    index = None if neighbours is not None else kernels.NeighbourIndex(x, snap.lengths, n_p)
    parts: list[tuple[FloatArray, FloatArray, dict[str, FloatArray]]] = []
    kept: list[NDArray[np.int64]] = []
    step = max(1, len(seeds) if keep else chunk)
    for lo in range(0, len(seeds), step):
        part = seeds[lo : lo + step]
        nbr = neighbours if neighbours is not None else index.query(x[part], ordered=False)  # type: ignore[union-attr]
        if keep:
            kept.append(nbr)
        got: dict[str, FloatArray] = {}
        for d in directions:
            px, pv, pa = kernels.parcel_means(x, snap.v, forces[d], part, nbr, (n_p,), snap.lengths)
            got[d] = pa[0]
        parts.append((px[0], pv[0], got))
    if not parts:  # no seeds: empty samples
        parts = [(np.empty((0, 3)), np.empty((0, 3)), {d: np.empty(0) for d in directions})]
        kept = [np.empty((0, n_p), dtype=np.int64)]
    centres = np.concatenate([c for c, _, _ in parts])
    vbar = np.concatenate([v for _, v, _ in parts])
    mean_force = {d: np.concatenate([g[d] for _, _, g in parts]) for d in directions}
    _, ug_f = filtering.favre_filter(1.0 - st.phi, st.u_g, width)
    phi_f = filtering.box_filter(st.phi, width)
    phi_c = filtering.interpolate(phi_f, centres, h, conv.gather_phi)  # type: ignore[arg-type]
    ug_c = filtering.interpolate(ug_f, centres, h, conv.gather_u)  # type: ignore[arg-type]
    slip_vec = ug_c - vbar
    force, slip = {}, {}
    for d in directions:
        a = AXES[d]
        f = mean_force[d]
        if conv.pressure_terms:
            gpf = filtering.box_filter(st.grad_p[..., a], width)
            f = f + vp * filtering.interpolate(gpf, centres, h, conv.gather_u)  # type: ignore[arg-type]
        force[d] = f
        slip[d] = slip_vec[:, a]
    betas = model_betas(
        phi_c, np.linalg.norm(slip_vec, axis=1), snap.d_p, snap.rho_g, snap.mu_g, volume=False
    )
    out_nbr = kept[0] if keep and kept else None
    return Samples("parcel", width, n_p, phi_c, force, slip, betas), centres, out_nbr


# ------------------------------------------------------------ paper-scale fast path


def filtered_fields(state: GridState, width: int, axis: int) -> FloatArray:
    """(5, nx, ny, nz): Favre-filtered gas velocity (3), phi_f, d_axis of the filtered p
    (zero where the convention has no pressure terms)."""
    _, ug_f = filtering.favre_filter(1.0 - state.phi, state.u_g, width)
    phi_f = filtering.box_filter(state.phi, width)
    if state.convention.pressure_terms:
        dpf = filtering.box_filter(state.grad_p[..., axis], width)
    else:
        dpf = np.zeros_like(phi_f)
    return np.ascontiguousarray(
        np.stack([ug_f[..., 0], ug_f[..., 1], ug_f[..., 2], phi_f, dpf], axis=0)
    )


def particle_order(snap: Snapshot) -> NDArray[np.int64]:
    """Particle indices sorted by the fluid cell that holds them (stable)."""
    ijk = np.floor(snap.x / snap.spacing).astype(np.int64)
    nx, ny, nz = snap.shape
    cell = (np.clip(ijk[:, 0], 0, nx - 1) * ny + np.clip(ijk[:, 1], 0, ny - 1)) * nz + np.clip(
        ijk[:, 2], 0, nz - 1
    )
    return np.argsort(cell, kind="stable")


def lagrangian_tables(
    snap: Snapshot,
    widths: list[int],
    edges: FloatArray,
    *,
    directions: tuple[str, ...] = ("z",),
    parcel_sizes: tuple[int, ...] = (),
    state: GridState | None = None,
    min_slip: float = 1e-6,
    seed_fraction: float = 1.0,
    seed: int = 0,
    chunk: int = 500_000,
    progress=None,
):
    """Binned tables of the Lagrangian (Eq. 15) and parcel (Eq. 16) coefficients.

    The compiled path of :func:`lagrangian` (its reference) and of parcels: parcels of
    ``n_p`` are each seed particle and its ``n_p - 1`` nearest neighbours (periodic),
    the seeds being all particles or a random ``seed_fraction`` of them; a parcel's
    resolved force is the mean of its particles', its filtered values are gathered at its
    centre. Work and memory are bounded by streaming the seeds in chunks.
    """
    import pandas as pd

    from . import binning, kernels

    st = state or grid_state(snap)
    conv = st.convention
    cell_dp = float(snap.spacing[0] / snap.d_p)
    lengths = snap.lengths
    tables = []
    sums: dict[tuple[str, int, int, str], np.ndarray] = {}
    res = {d: resolved_particle_force(snap, st, AXES[d]) for d in directions}
    fields = {(d, w): filtered_fields(st, w, AXES[d]) for d in directions for w in widths}

    def add(key, xs, vs, a, d, w):
        s = kernels.bin_lagrangian(
            xs,
            vs,
            a,
            fields[(d, w)],
            snap.spacing,
            AXES[d],
            edges,
            snap.d_p,
            snap.rho_g,
            snap.mu_g,
            min_slip,
            binning.PHI_EMPTY,
            gather_u=conv.gather_u,
            gather_phi=conv.gather_phi,
            pressure=conv.pressure_terms,
        )
        sums[key] = sums.get(key, 0) + s

    # samples in fluid-cell order: the gathers of neighbouring samples then share cache
    # lines, and parcels of n_p = 1 (seeded in the same order) repeat these sums bit for bit
    order = particle_order(snap)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    xs, vs = snap.x[order], snap.v[order]
    for d in directions:
        for w in widths:
            add(("lagrangian", w, 1, d), xs, vs, res[d][order], d, w)
    del xs, vs
    sizes = tuple(sorted(set(parcel_sizes)))
    if sizes:
        seeds = parcel_seeds(snap.n_particles, seed_fraction, seed)
        index = kernels.NeighbourIndex(snap.x, lengths, max(sizes))
        seeds = seeds[np.argsort(rank[seeds], kind="stable")]  # grid order: cache-friendly
        for lo in range(0, len(seeds), chunk):
            part = seeds[lo : lo + chunk]
            # one parcel size: the k nearest need no order (nested sizes need it)
            nbr = index.query(snap.x[part], ordered=len(sizes) > 1)
            for d in directions:
                px, pv, pa = kernels.parcel_means(snap.x, snap.v, res[d], part, nbr, sizes, lengths)
                for s_i, n_p in enumerate(sizes):
                    for w in widths:
                        add(("parcel", w, n_p, d), px[s_i], pv[s_i], pa[s_i], d, w)
            if progress is not None:
                progress(min(len(seeds), lo + chunk), len(seeds))
    for (method, w, n_p, d), s in sums.items():
        for f_i, form in enumerate(FORMS):
            tables.append(
                binning.table_from_sums(
                    s[f_i],
                    method=method,
                    direction=d,
                    filter_cells=w,
                    cell_dp=cell_dp,
                    n_p=n_p,
                    edges=edges,
                    form=form,
                )
            )
    return pd.concat(tables, ignore_index=True)
