"""Filtering engine at paper scale: Eulerian + Lagrangian for all widths, and parcels.

A synthetic snapshot the size of the paper's largest (80 x 80 x 320 cells, 31.5 million
particles at <phi> = 0.3) with a clustered phi field: particles are drawn cell by cell with
probability proportional to a smoothed random field. Prints wall time and peak memory per
stage, then the same work the straightforward way (scipy.ndimage.uniform_filter,
RegularGridInterpolator, cKDTree): the grid filtering and the tree build in full, the
per-particle work on a random subset of the particles scaled to the full count (the only
part that scales with it), and the speed ratios.

    .venv/bin/python bench/filtering_engine.py                 # paper scale
    .venv/bin/python bench/filtering_engine.py --particles 2e6 # quicker
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import resource
import time

import numba
import numpy as np
from scipy import ndimage
from scipy.interpolate import RegularGridInterpolator
from scipy.spatial import cKDTree

from coarsedrag import binning, checks, coarsening
from coarsedrag.snapshot import Snapshot


def peak_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024**2


def synthetic(n: int, shape=(80, 80, 320), d_p=75e-6, seed=0) -> Snapshot:
    rng = np.random.default_rng(seed)
    h = 3 * d_p
    spacing = np.full(3, h)
    noise = ndimage.uniform_filter(rng.random(shape), 9, mode="wrap")
    noise = (noise - noise.min()) / (noise.max() - noise.min())
    vp = np.pi / 6 * d_p**3
    cap = 0.55 * h**3 / vp  # particles per cell at phi = 0.55
    for power in (6, 5, 4, 3, 2, 1):  # as clustered as the packing limit allows
        weight = noise**power
        if n * weight.max() / weight.sum() < cap:
            break
    counts = rng.multinomial(n, (weight / weight.sum()).ravel())
    cell = np.repeat(np.arange(counts.size), counts)
    ijk = np.column_stack(np.unravel_index(cell, shape)).astype(np.float64)
    x = (ijk + rng.random((n, 3))) * h
    del ijk, cell
    phi = np.clip(counts.reshape(shape) * vp / h**3, 0, 0.62)
    u_g = np.zeros((*shape, 3))
    u_g[..., 2] = 0.5 - 0.6 * (phi - phi.mean())
    u_g += 0.02 * rng.standard_normal(u_g.shape)
    v = 0.05 * rng.standard_normal((n, 3))
    v[:, 2] -= 0.2
    snap = Snapshot(
        time=0.0,
        d_p=d_p,
        rho_p=1500.0,
        rho_g=1.3,
        mu_g=1.8e-5,
        gravity=np.array([0, 0, -9.81]),
        origin=np.zeros(3),
        spacing=spacing,
        phi=phi,
        u_g=u_g,
        p_g=ndimage.uniform_filter(rng.standard_normal(shape), 5, mode="wrap"),
        x=x,
        v=v,
        ids=np.arange(n),
        backend="synthetic",
        source="bench",
    )
    # the drag the solver would have applied (Wen & Yu B, cell values): the default path
    return dataclasses.replace(snap, f_drag=checks.solver_drag(snap, "cell"))


def timed(label: str, fn):
    t0 = time.perf_counter()
    out = fn()
    dt = time.perf_counter() - t0
    print(f"{label:<52} {dt:9.1f} s   peak {peak_gb():5.2f} GB", flush=True)
    return out, dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--particles", type=float, default=31.5e6)
    ap.add_argument("--widths", type=int, nargs="+", default=[3, 5, 7, 9, 11, 13, 15, 17])
    ap.add_argument("--parcel-size", type=int, default=125)
    ap.add_argument("--baseline-particles", type=float, default=1e6)
    ap.add_argument("--skip-parcels", action="store_true")
    args = ap.parse_args()
    n = int(args.particles)
    print(
        f"# {platform.machine()}, {os.cpu_count()} cores, numba threads "
        f"{numba.get_num_threads()}; {n:,} particles, 80x80x320 cells, widths {args.widths}"
    )
    snap, _ = timed("synthetic snapshot", lambda: synthetic(n))
    edges = binning.bin_edges(0.02, 0.64)
    # warm the compiled kernels on a tiny problem so that the timings exclude compilation
    small = synthetic(20_000)
    coarsening.lagrangian_tables(
        small, [3], edges, parcel_sizes=(8,), state=coarsening.grid_state(small)
    )
    state, t_map = timed(
        "particles to cells (phi u_s and the solver's drag)",
        lambda: coarsening.grid_state(snap),
    )
    _, t_eul = timed(
        f"Eulerian, {len(args.widths)} widths",
        lambda: [
            binning.bin_samples(coarsening.eulerian(snap, w, state=state), edges, 3.0)
            for w in args.widths
        ],
    )
    _, t_lag = timed(
        f"Lagrangian, {len(args.widths)} widths",
        lambda: coarsening.lagrangian_tables(snap, args.widths, edges, state=state),
    )
    total = t_map + t_eul + t_lag
    print(f"{'=> Eulerian + Lagrangian':<52} {total:9.1f} s")
    t_par = float("nan")
    if not args.skip_parcels:
        _, t_par = timed(
            f"parcels n_p = {args.parcel_size}, {len(args.widths)} widths, all particles",
            lambda: coarsening.lagrangian_tables(
                snap,
                args.widths,
                edges,
                state=state,
                parcel_sizes=(args.parcel_size,),
            ),
        )
    # the straightforward way: the grid work (filtering every field at every width) done
    # once, in full; the particle work (interpolation, neighbour queries) measured on a random
    # subset of the particles (random, so that the subset is not spatially sorted and gets
    # no cache advantage) and scaled by particle count, the only part that scales with it
    m = min(n, int(args.baseline_particles))
    scale = n / m
    pick = np.sort(np.random.default_rng(1).choice(n, size=m, replace=False))
    xs = snap.x[pick]
    h = snap.spacing[0]
    centres = [(np.arange(s) + 0.5) * h for s in snap.shape]
    axes = [np.concatenate([[c[0] - h], c, [c[-1] + h]]) for c in centres]

    def filtered_fields():
        out = []
        for w in args.widths:
            fields = [ndimage.uniform_filter(state.phi, w, mode="wrap")]
            fields += [
                ndimage.uniform_filter((1 - state.phi) * state.u_g[..., k], w, mode="wrap")
                for k in range(3)
            ]
            fields.append(ndimage.uniform_filter(state.grad_p[..., 2], w, mode="wrap"))
            out.append([np.pad(f, 1, mode="wrap") for f in fields])
        return out

    grids, t_base_grid = timed(
        f"straightforward: uniform_filter, 5 fields x {len(args.widths)} widths (full)",
        filtered_fields,
    )

    def interpolate(grids):
        for fields in grids:
            for f in fields:
                RegularGridInterpolator(axes, f)(xs)

    _, t_base_rgi = timed(
        f"straightforward: RegularGridInterpolator at {m:,} random particles",
        lambda: interpolate(grids),
    )
    grids = None  # free the filtered fields
    t_base_lag_full = t_base_grid + t_base_rgi * scale
    t_base_knn_full = t_tree = float("nan")
    if not args.skip_parcels:
        tree, t_tree = timed(
            f"straightforward: cKDTree of all {n:,} particles (periodic)",
            lambda: cKDTree(snap.x, boxsize=snap.lengths),
        )
        _, t_knn = timed(
            f"straightforward: k = {args.parcel_size} query at {m:,} random particles (2 workers)",
            lambda: tree.query(xs, k=args.parcel_size, workers=2),
        )
        t_base_knn_full = t_tree + t_knn * scale
    print(f"\n{'stage':<40} {'coarsedrag [s]':>15} {'straightforward [s]':>20} {'ratio':>7}")
    print(
        f"{'Lagrangian, all widths':<40} {t_lag:15.1f} {t_base_lag_full:20.1f} "
        f"{t_base_lag_full / t_lag:7.1f}"
    )
    if not args.skip_parcels:
        print(
            f"{'parcel neighbours + binning':<40} {t_par:15.1f} {t_base_knn_full:20.1f} "
            f"{t_base_knn_full / t_par:7.1f}"
        )
    print(
        f"(straightforward Lagrangian: grid filtering {t_base_grid:.1f} s in full + interpolation "
        f"measured at {m:,} random particles x {scale:.1f}; it bins nothing, coarsedrag's "
        f"figure includes the binning. Parcels: tree build {t_tree:.1f} s in full + the "
        f"neighbour query x {scale:.1f}, the query alone, no binning)"
    )
    print(f"peak memory {peak_gb():.2f} GB")


if __name__ == "__main__":
    main()
