"""Filtered drag coefficients of one snapshot (method.md section 4).

Each method returns, per sample (a cell for ``eulerian``, a particle for
``lagrangian``) and per direction, the filtered solid fraction ``phi_f``, the
filtered drag force component ``force`` (the right-hand side of the method's
equation), the filtered slip component ``slip`` and the Wen & Yu coefficient at
the filtered quantities ``beta_model``. The filtered coefficient is
``force / slip``; binning (:mod:`coarsedrag.binning`) applies the near-zero-slip
rule.

Conventions: the Eulerian coefficient is per unit mixture volume (Wen & Yu
volume form); the Lagrangian one per particle (particle form). The mean-gradient
part of the gas pressure cancels exactly from both (it is linear, so
``-<phi dp> + phi_f d<p>`` vanishes for it): the periodic p'' of the snapshot is
enough.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from . import filtering, physics
from .snapshot import Snapshot

FloatArray = NDArray[np.float64]
AXES = {"x": 0, "y": 1, "z": 2}


@dataclass
class Samples:
    method: str
    filter_cells: int
    n_p: int
    phi_f: FloatArray
    force: dict[str, FloatArray]
    slip: dict[str, FloatArray]
    beta_model: FloatArray


@dataclass
class GridState:
    """Particle data mapped to the grid, shared by every filter width."""

    phi: FloatArray
    u_s: FloatArray
    u_g: FloatArray
    p_g: FloatArray
    grad_p: FloatArray
    beta: FloatArray
    spacing: FloatArray


def grid_state(snap: Snapshot, mapping: filtering.Mapping = "kernel") -> GridState:
    """Solid fraction and particle velocity mapped to cells, Wen & Yu per cell."""
    v_cell = float(np.prod(snap.spacing))
    vp = snap.particle_volume
    vols = np.full(snap.n_particles, vp)
    from . import kernels  # compiled mapping; filtering.map_to_grid is its reference

    both = kernels.scatter(
        snap.x, np.column_stack([vols, vp * snap.v]), snap.shape, snap.spacing, mapping
    )
    phi = both[..., 0] / v_cell
    mom = both[..., 1:] / v_cell
    if phi.max() >= 1.0:
        raise ValueError(
            f"particles mapped to the grid give a solid fraction of {phi.max():.3g} >= 1 in "
            f"{int((phi >= 1).sum())} cells: particles overlap, or the cells "
            f"({snap.spacing[0] / snap.d_p:.3g} d_p) are too small for the {mapping} mapping"
        )
    safe = np.where(phi > 0, phi, 1.0)[..., None]
    u_s = np.where(phi[..., None] > 0, mom / safe, 0.0)
    slip = np.linalg.norm(snap.u_g - u_s, axis=-1)
    beta = physics.wen_yu_beta_volume(phi, slip, snap.d_p, snap.rho_g, snap.mu_g)
    grad_p = filtering.gradient(snap.p_g, snap.spacing)
    return GridState(phi, u_s, snap.u_g, snap.p_g, grad_p, beta, np.asarray(snap.spacing))


def eulerian(
    snap: Snapshot,
    width: int,
    directions: tuple[str, ...] = ("z",),
    state: GridState | None = None,
    mapping: filtering.Mapping = "kernel",
) -> Samples:
    """Filtered two-fluid drag per cell:
    beta_f (u~_g - u~_s) = <beta (u_g - u_s)>_G - <phi dp>_G + phi_f d<p>_G."""
    st = state or grid_state(snap, mapping)
    _, ug_f = filtering.favre_filter(1.0 - st.phi, st.u_g, width)
    phi_f, us_f = filtering.favre_filter(st.phi, st.u_s, width)
    grad_pf = filtering.box_filter(st.grad_p, width)  # = gradient of the filtered p
    slip_vec = ug_f - us_f
    force, slip = {}, {}
    for d in directions:
        a = AXES[d]
        drag = filtering.box_filter(st.beta * (st.u_g[..., a] - st.u_s[..., a]), width)
        force[d] = (
            drag - filtering.box_filter(st.phi * st.grad_p[..., a], width) + phi_f * grad_pf[..., a]
        ).ravel()
        slip[d] = slip_vec[..., a].ravel()
    beta_model = physics.wen_yu_beta_volume(
        phi_f, np.linalg.norm(slip_vec, axis=-1), snap.d_p, snap.rho_g, snap.mu_g
    ).ravel()
    return Samples("eulerian", width, 1, phi_f.ravel(), force, slip, beta_model)


def lagrangian(
    snap: Snapshot,
    width: int,
    directions: tuple[str, ...] = ("z",),
    state: GridState | None = None,
    mapping: filtering.Mapping = "kernel",
    resolved: Literal["cell", "trilinear"] = "trilinear",
) -> Samples:
    """Fluid coarsening per particle (Eq. 15):
    beta_f (u~_g|i - v_i) = beta_i (u_g|i - v_i) - V_p dp|i + V_p d<p>|i.

    Resolved gas values at the particles use ``resolved`` interpolation (the
    solver's), filtered ones trilinear; with ``resolved='trilinear'`` a width of
    one cell gives exactly beta_f = beta_i.
    """
    st = state or grid_state(snap, mapping)
    vp = snap.particle_volume
    _, ug_f = filtering.favre_filter(1.0 - st.phi, st.u_g, width)
    phi_f = filtering.box_filter(st.phi, width)
    grad_pf = filtering.box_filter(st.grad_p, width)
    x = snap.x
    h = snap.spacing
    ug_i = filtering.interpolate(st.u_g, x, h, resolved)
    phi_i = filtering.interpolate(st.phi, x, h, resolved)
    gp_i = filtering.interpolate(st.grad_p, x, h, resolved)
    ugf_i = filtering.interpolate(ug_f, x, h, "trilinear")
    phif_i = filtering.interpolate(phi_f, x, h, "trilinear")
    gpf_i = filtering.interpolate(grad_pf, x, h, "trilinear")
    beta_i = physics.wen_yu_beta_particle(
        phi_i, np.linalg.norm(ug_i - snap.v, axis=1), snap.d_p, snap.rho_g, snap.mu_g
    )
    slip_vec = ugf_i - snap.v
    force, slip = {}, {}
    for d in directions:
        a = AXES[d]
        force[d] = beta_i * (ug_i[:, a] - snap.v[:, a]) - vp * gp_i[:, a] + vp * gpf_i[:, a]
        slip[d] = slip_vec[:, a]
    beta_model = physics.wen_yu_beta_particle(
        phif_i, np.linalg.norm(slip_vec, axis=1), snap.d_p, snap.rho_g, snap.mu_g
    )
    return Samples("lagrangian", width, 1, phif_i, force, slip, beta_model)


# ------------------------------------------------------------ paper-scale fast path


def filtered_fields(state: GridState, width: int, axis: int) -> FloatArray:
    """(5, nx, ny, nz): Favre-filtered gas velocity (3), phi_f, d_axis of the filtered p."""
    _, ug_f = filtering.favre_filter(1.0 - state.phi, state.u_g, width)
    phi_f = filtering.box_filter(state.phi, width)
    dpf = filtering.box_filter(state.grad_p[..., axis], width)
    return np.ascontiguousarray(
        np.stack([ug_f[..., 0], ug_f[..., 1], ug_f[..., 2], phi_f, dpf], axis=0)
    )


def resolved_force(
    snap: Snapshot,
    state: GridState,
    axis: int,
    resolved: Literal["cell", "trilinear"] = "trilinear",
    chunk: int = 2_000_000,
) -> FloatArray:
    """beta_i (u_g|i - v_i) - V_p dp|i along ``axis``, per particle (streamed in chunks)."""
    from . import kernels

    fields = np.ascontiguousarray(
        np.stack([*np.moveaxis(state.u_g, -1, 0), state.phi, state.grad_p[..., axis]], axis=0)
    )
    out = np.empty(snap.n_particles)
    vp = snap.particle_volume
    for lo in range(0, snap.n_particles, chunk):
        hi = min(snap.n_particles, lo + chunk)
        g = kernels.gather(fields, snap.x[lo:hi], snap.spacing, resolved)
        rel = g[:, :3] - snap.v[lo:hi]
        beta = physics.wen_yu_beta_particle(
            g[:, 3], np.linalg.norm(rel, axis=1), snap.d_p, snap.rho_g, snap.mu_g
        )
        out[lo:hi] = beta * rel[:, axis] - vp * g[:, 4]
    return out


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
    mapping: filtering.Mapping = "kernel",
    resolved: Literal["cell", "trilinear"] = "trilinear",
    min_slip: float = 1e-6,
    seed_fraction: float = 1.0,
    seed: int = 0,
    chunk: int = 500_000,
    progress=None,
):
    """Binned tables of the Lagrangian (Eq. 15) and parcel (Eq. 16) coefficients.

    The compiled path of :func:`lagrangian` (its reference) and of parcels: parcels of
    ``n_p`` are each seed particle and its ``n_p - 1`` nearest neighbours (periodic),
    the seeds being all particles or a random ``seed_fraction`` of them. Work and
    memory are bounded by streaming the seeds in chunks.
    """
    import pandas as pd

    from . import binning, kernels

    st = state or grid_state(snap, mapping)
    cell_dp = float(snap.spacing[0] / snap.d_p)
    lengths = snap.lengths
    tables = []
    sums: dict[tuple[str, int, int, str], np.ndarray] = {}
    res = {d: resolved_force(snap, st, AXES[d], resolved) for d in directions}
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
        n = snap.n_particles
        if seed_fraction < 1.0:
            rng = np.random.default_rng(seed)
            seeds = np.sort(
                rng.choice(n, size=max(1, int(round(seed_fraction * n))), replace=False)
            )
        else:
            seeds = np.arange(n)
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
        tables.append(
            binning.table_from_sums(
                s, method=method, direction=d, filter_cells=w, cell_dp=cell_dp, n_p=n_p, edges=edges
            )
        )
    return pd.concat(tables, ignore_index=True)
