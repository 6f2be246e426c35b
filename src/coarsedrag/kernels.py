"""Compiled (numba) loops over particles for paper-scale snapshots.

The numpy versions in :mod:`coarsedrag.filtering` and :mod:`coarsedrag.coarsening`
are the references the tests compare these with. Everything here works on
positions already wrapped into ``[0, L)`` and periodic grids indexed ``[ix, iy, iz]``.

* :func:`scatter` - particle values to cells, kernel (5^3 stencil) or trilinear,
  per-thread private grids then a sum (no atomics), weights renormalised.
* :func:`gather` - grid fields at points, trilinear or cell.
* :func:`bin_lagrangian` - the fused per-sample loop of Eq. 15/16: gathers the
  filtered fields at each sample (cell, trilinear or kernel), evaluates Wen & Yu at the
  filtered values in both forms (A, B) and adds the sample straight into per-thread bin
  sums, so no per-particle array of filtered values is ever stored.
* :func:`knn` - the k nearest neighbours of each query point under periodic
  distances, sorted by distance, with a cell list.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange

KERNEL, TRILINEAR, CELL = 0, 1, 2
SCHEMES = {"kernel": KERNEL, "trilinear": TRILINEAR, "cell": CELL}
# columns of the per-bin sums of bin_lagrangian (see binning.SUMS)
N_SUMS = 16


@njit(cache=True, inline="always")
def _xi(L: float) -> float:
    L = abs(L)
    if L <= 0.5:
        return L**4 / 4.0 - 5.0 * L**2 / 8.0 + 115.0 / 192.0
    if L <= 1.5:
        return -(L**4) / 6.0 + 5.0 * L**3 / 6.0 - 5.0 * L**2 / 4.0 + 5.0 * L / 24.0 + 55.0 / 96.0
    if L <= 2.5:
        return (2.5 - L) ** 4 / 24.0
    return 0.0


@njit(cache=True, inline="always")
def _stencil1(u: float, n: int, scheme: int, idx: np.ndarray, w: np.ndarray) -> int:
    """Cells and weights along one axis for a point at u (in cells); returns the stencil size."""
    if scheme == KERNEL:
        base = math.floor(u)
        s = u - (base + 0.5)
        for m in range(5):
            idx[m] = (base + m - 2) % n
            w[m] = _xi(m - 2 - s)
        return 5
    if scheme == TRILINEAR:
        base = math.floor(u - 0.5)
        t = u - 0.5 - base
        idx[0] = base % n
        idx[1] = (base + 1) % n
        w[0] = 1.0 - t
        w[1] = t
        return 2
    idx[0] = math.floor(u) % n
    w[0] = 1.0
    return 1


@njit(cache=True, parallel=True)
def _scatter(x, values, shape, spacing, scheme, nthreads):
    nx, ny, nz = shape[0], shape[1], shape[2]
    nv = values.shape[1]
    n = x.shape[0]
    grids = np.zeros((nthreads, nx, ny, nz, nv))
    chunk = (n + nthreads - 1) // nthreads
    for t in prange(nthreads):
        ix = np.empty(5, np.int64)
        iy = np.empty(5, np.int64)
        iz = np.empty(5, np.int64)
        wx = np.empty(5)
        wy = np.empty(5)
        wz = np.empty(5)
        g = grids[t]
        for p in range(t * chunk, min(n, (t + 1) * chunk)):
            mx = _stencil1(x[p, 0] / spacing[0], nx, scheme, ix, wx)
            my = _stencil1(x[p, 1] / spacing[1], ny, scheme, iy, wy)
            mz = _stencil1(x[p, 2] / spacing[2], nz, scheme, iz, wz)
            sx = 0.0
            sy = 0.0
            sz = 0.0
            for a in range(mx):
                sx += wx[a]
            for b in range(my):
                sy += wy[b]
            for c in range(mz):
                sz += wz[c]
            norm = 1.0 / (sx * sy * sz)
            for a in range(mx):
                for b in range(my):
                    wab = wx[a] * wy[b] * norm
                    for c in range(mz):
                        wabc = wab * wz[c]
                        for k in range(nv):
                            g[ix[a], iy[b], iz[c], k] += wabc * values[p, k]
    out = np.zeros((nx, ny, nz, nv))
    for t in range(nthreads):
        out += grids[t]
    return out


def scatter(x, values, shape, spacing, scheme="kernel"):
    """Sum of particle ``values`` (N,) or (N, k) over cells -> (nx, ny, nz[, k])."""
    vals = np.ascontiguousarray(values, dtype=np.float64)
    vec = vals.ndim == 2
    v2 = vals if vec else vals[:, None]
    out = _scatter(
        np.ascontiguousarray(x, dtype=np.float64),
        np.ascontiguousarray(v2),
        np.asarray(shape, dtype=np.int64),
        np.asarray(spacing, dtype=np.float64),
        SCHEMES[scheme],
        numba.get_num_threads(),
    )
    return out if vec else out[..., 0]


@njit(cache=True, parallel=True)
def _gather(fields, x, spacing, scheme):
    nf, nx, ny, nz = fields.shape
    n = x.shape[0]
    out = np.empty((n, nf))
    for p in prange(n):
        ix = np.empty(5, np.int64)
        iy = np.empty(5, np.int64)
        iz = np.empty(5, np.int64)
        wx = np.empty(5)
        wy = np.empty(5)
        wz = np.empty(5)
        mx = _stencil1(x[p, 0] / spacing[0], nx, scheme, ix, wx)
        my = _stencil1(x[p, 1] / spacing[1], ny, scheme, iy, wy)
        mz = _stencil1(x[p, 2] / spacing[2], nz, scheme, iz, wz)
        for f in range(nf):
            acc = 0.0
            for a in range(mx):
                for b in range(my):
                    wab = wx[a] * wy[b]
                    for c in range(mz):
                        acc += wab * wz[c] * fields[f, ix[a], iy[b], iz[c]]
            out[p, f] = acc
    return out


def gather(fields, x, spacing, scheme="trilinear"):
    """Fields (nf, nx, ny, nz) at points x (N, 3) -> (N, nf)."""
    return _gather(
        np.ascontiguousarray(fields, dtype=np.float64),
        np.ascontiguousarray(x, dtype=np.float64),
        np.asarray(spacing, dtype=np.float64),
        SCHEMES[scheme],
    )


@njit(cache=True, inline="always")
def _wen_yu_particle(phi, w, d_p, rho_g, mu_g, vp):
    eps = 1.0 - phi
    re = eps * rho_g * w * d_p / mu_g
    cdre = 24.0 * (1.0 + 0.15 * re**0.687) if re < 1000.0 else 0.44 * re
    return 0.75 * cdre * mu_g * vp / (eps * d_p * d_p) * eps**-1.65


@njit(cache=True, inline="always")
def _gather1(fields, f, ix, iy, iz, wx, wy, wz, mx, my, mz):
    v = 0.0
    for a in range(mx):
        for b in range(my):
            wab = wx[a] * wy[b]
            for c in range(mz):
                v += wab * wz[c] * fields[f, ix[a], iy[b], iz[c]]
    return v


@njit(cache=True, parallel=True)
def _bin_lagrangian(
    xs,
    vs,
    a_res,
    fields,
    spacing,
    axis,
    edges,
    d_p,
    rho_g,
    mu_g,
    vp,
    min_slip,
    phi_empty,
    scheme_u,
    scheme_phi,
    pressure,
    nthreads,
):
    """fields: (5, nx, ny, nz) = u~_gx, u~_gy, u~_gz, phi_f, d_axis <p>; a_res: the resolved
    force. Gas velocity and pressure gradient are gathered with ``scheme_u``, phi_f with
    ``scheme_phi``. Sums for form A (index 0) and B (index 1, Wen & Yu / eps)."""
    nf, nx, ny, nz = fields.shape
    nb = edges.shape[0] - 1
    n = xs.shape[0]
    acc = np.zeros((nthreads, 2, nb, N_SUMS))
    chunk = (n + nthreads - 1) // nthreads
    for t in prange(nthreads):
        ix = np.empty(5, np.int64)
        iy = np.empty(5, np.int64)
        iz = np.empty(5, np.int64)
        wx = np.empty(5)
        wy = np.empty(5)
        wz = np.empty(5)
        val = np.empty(5)
        s = acc[t]
        for p in range(t * chunk, min(n, (t + 1) * chunk)):
            mx = _stencil1(xs[p, 0] / spacing[0], nx, scheme_u, ix, wx)
            my = _stencil1(xs[p, 1] / spacing[1], ny, scheme_u, iy, wy)
            mz = _stencil1(xs[p, 2] / spacing[2], nz, scheme_u, iz, wz)
            for f in range(3):
                val[f] = _gather1(fields, f, ix, iy, iz, wx, wy, wz, mx, my, mz)
            val[4] = _gather1(fields, 4, ix, iy, iz, wx, wy, wz, mx, my, mz) if pressure else 0.0
            if scheme_phi != scheme_u:
                mx = _stencil1(xs[p, 0] / spacing[0], nx, scheme_phi, ix, wx)
                my = _stencil1(xs[p, 1] / spacing[1], ny, scheme_phi, iy, wy)
                mz = _stencil1(xs[p, 2] / spacing[2], nz, scheme_phi, iz, wz)
            val[3] = _gather1(fields, 3, ix, iy, iz, wx, wy, wz, mx, my, mz)
            phi = val[3]
            # bin: phi_f in [edges[k], edges[k+1]), the top bin takes everything above
            k = 0
            if phi >= edges[nb]:
                k = nb - 1
            else:
                lo, hi = 0, nb
                while hi - lo > 1:
                    mid = (lo + hi) // 2
                    if phi >= edges[mid]:
                        lo = mid
                    else:
                        hi = mid
                k = lo
            if phi < phi_empty:
                s[0, k, 3] += 1.0
                s[1, k, 3] += 1.0
                continue
            wxs = val[0] - vs[p, 0]
            wys = val[1] - vs[p, 1]
            wzs = val[2] - vs[p, 2]
            slip = wxs if axis == 0 else (wys if axis == 1 else wzs)
            wmag = math.sqrt(wxs * wxs + wys * wys + wzs * wzs)
            beta_a = _wen_yu_particle(phi, wmag, d_p, rho_g, mu_g, vp)
            force = a_res[p] + vp * val[4]
            small = abs(slip) < min_slip
            for form in range(2):
                beta = beta_a if form == 0 else beta_a / (1.0 - phi)
                model_force = beta * slip
                r = s[form]
                r[k, 0] += 1.0
                r[k, 4] += phi
                if small:
                    r[k, 2] += 1.0
                else:
                    num = force / slip
                    r[k, 1] += 1.0
                    r[k, 5] += num
                    r[k, 6] += beta
                    r[k, 7] += num * num
                    r[k, 8] += beta * beta
                    r[k, 9] += num * beta
                    r[k, 15] += num / beta
                r[k, 10] += force
                r[k, 11] += model_force
                r[k, 12] += force * force
                r[k, 13] += model_force * model_force
                r[k, 14] += force * model_force
    return acc.sum(axis=0)


def bin_lagrangian(
    xs,
    vs,
    a_res,
    fields,
    spacing,
    axis,
    edges,
    d_p,
    rho_g,
    mu_g,
    min_slip,
    phi_empty,
    *,
    gather_u="trilinear",
    gather_phi="trilinear",
    pressure=True,
):
    """Per-form, per-bin sums (2, nb, N_SUMS) in the column order of ``binning.SUMS``
    (form A first, then B)."""
    return _bin_lagrangian(
        np.ascontiguousarray(xs, dtype=np.float64),
        np.ascontiguousarray(vs, dtype=np.float64),
        np.ascontiguousarray(a_res, dtype=np.float64),
        np.ascontiguousarray(fields),
        np.asarray(spacing, dtype=np.float64),
        int(axis),
        np.asarray(edges, dtype=np.float64),
        float(d_p),
        float(rho_g),
        float(mu_g),
        float(np.pi / 6.0 * d_p**3),
        float(min_slip),
        float(phi_empty),
        SCHEMES[gather_u],
        SCHEMES[gather_phi],
        bool(pressure),
        numba.get_num_threads(),
    )


# ------------------------------------------------------------------ nearest neighbours


@njit(cache=True)
def _cell_list(x, lengths, nbins):
    n = x.shape[0]
    cell = np.empty(n, np.int64)
    for p in range(n):
        cx = min(int(x[p, 0] / lengths[0] * nbins[0]), nbins[0] - 1)
        cy = min(int(x[p, 1] / lengths[1] * nbins[1]), nbins[1] - 1)
        cz = min(int(x[p, 2] / lengths[2] * nbins[2]), nbins[2] - 1)
        cell[p] = (cx * nbins[1] + cy) * nbins[2] + cz
    order = np.argsort(cell, kind="mergesort")
    ncell = nbins[0] * nbins[1] * nbins[2]
    start = np.zeros(ncell + 1, np.int64)
    for p in range(n):
        start[cell[p] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    return order, start


@njit(cache=True, inline="always")
def _wrap(i, n):
    """i mod n for -n <= i < 2n, without an integer division (the hot loop's main cost)."""
    if i < 0:
        return i + n
    if i >= n:
        return i - n
    return i


@njit(cache=True, inline="always")
def _select(bd, bi, n, k):
    """Reorder bd[:n] (and bi with it) so that its k smallest come first, the k-th at k-1
    (quickselect, Hoare partition); returns that k-th smallest value."""
    lo, hi = 0, n - 1
    target = k - 1
    while lo < hi:
        mid = (lo + hi) // 2
        # median of three as the pivot
        a, b, c = bd[lo], bd[mid], bd[hi]
        pivot = max(min(a, b), min(max(a, b), c))
        i, j = lo, hi
        while i <= j:
            while bd[i] < pivot:
                i += 1
            while bd[j] > pivot:
                j -= 1
            if i <= j:
                bd[i], bd[j] = bd[j], bd[i]
                bi[i], bi[j] = bi[j], bi[i]
                i += 1
                j -= 1
        if target <= j:
            hi = j
        elif target >= i:
            lo = i
        else:
            break
    return bd[target]


@njit(cache=True, inline="always")
def _scan_bin(c, start, xs, order, lengths, half, qx, qy, qz, bd, bi, n, tau, k):
    """Append the particles of bin c closer than tau; tighten tau when the buffer fills."""
    cap = bd.shape[0]
    for m in range(start[c], start[c + 1]):
        dx = xs[m, 0] - qx
        dy = xs[m, 1] - qy
        dz = xs[m, 2] - qz
        if dx > half[0]:
            dx -= lengths[0]
        elif dx < -half[0]:
            dx += lengths[0]
        if dy > half[1]:
            dy -= lengths[1]
        elif dy < -half[1]:
            dy += lengths[1]
        if dz > half[2]:
            dz -= lengths[2]
        elif dz < -half[2]:
            dz += lengths[2]
        d2 = dx * dx + dy * dy + dz * dz
        if d2 < tau:
            if n == cap:
                tau = _select(bd, bi, n, k)
                n = k
                if d2 >= tau:
                    continue
            bd[n] = d2
            bi[n] = order[m]
            n += 1
    if n >= k and tau == np.inf:
        tau = _select(bd, bi, n, k)
        n = k
    return n, tau


@njit(cache=True, inline="always")
def _sift_down(bd, bi, root, end):
    """Restore the max-heap property of bd[:end] below ``root`` (bi follows bd)."""
    while True:
        child = 2 * root + 1
        if child >= end:
            return
        if child + 1 < end and bd[child + 1] > bd[child]:
            child += 1
        if bd[root] >= bd[child]:
            return
        bd[root], bd[child] = bd[child], bd[root]
        bi[root], bi[child] = bi[child], bi[root]
        root = child


@njit(cache=True, inline="always")
def _heapsort(bd, bi, n):
    """Sort bd[:n] ascending in place (and bi with it)."""
    for root in range(n // 2 - 1, -1, -1):
        _sift_down(bd, bi, root, n)
    for end in range(n - 1, 0, -1):
        bd[0], bd[end] = bd[end], bd[0]
        bi[0], bi[end] = bi[end], bi[0]
        _sift_down(bd, bi, 0, end)


@njit(cache=True, parallel=True, fastmath=True)
def _knn(xs, order, start, queries, lengths, k, nbins, offsets, lower, cheb, nthreads, ordered):
    """k nearest of each query (nearest first when ``ordered``). Bins are visited in order of
    their lower-bound distance (``offsets``/``lower``: every offset of Chebyshev norm <=
    ``cheb``) and only particles closer than the current k-th distance are kept, in a
    buffer that quickselect trims; beyond ``cheb``, whole shells (very sparse regions)."""
    nq = queries.shape[0]
    out = np.empty((nq, k), np.int64)
    bw = lengths / nbins
    half = lengths / 2.0
    bmin = min(bw[0], min(bw[1], bw[2]))
    lo = np.empty(3, np.int64)
    hi = np.empty(3, np.int64)
    for a in range(3):
        lo[a] = -((nbins[a] - 1) // 2)
        hi[a] = nbins[a] // 2
    max_shell = max(nbins[0], max(nbins[1], nbins[2])) // 2 + 1
    chunk = (nq + nthreads - 1) // nthreads
    for t in prange(nthreads):
        bd = np.empty(4 * k)
        bi = np.empty(4 * k, np.int64)
        for q in range(t * chunk, min(nq, (t + 1) * chunk)):
            n = 0
            tau = np.inf
            qx, qy, qz = queries[q, 0], queries[q, 1], queries[q, 2]
            cx = min(int(qx / bw[0]), nbins[0] - 1)
            cy = min(int(qy / bw[1]), nbins[1] - 1)
            cz = min(int(qz / bw[2]), nbins[2] - 1)
            done = False
            for o in range(offsets.shape[0]):
                if lower[o] >= tau:
                    done = True
                    break
                c = (
                    _wrap(cx + offsets[o, 0], nbins[0]) * nbins[1]
                    + _wrap(cy + offsets[o, 1], nbins[1])
                ) * nbins[2] + _wrap(cz + offsets[o, 2], nbins[2])
                n, tau = _scan_bin(
                    c, start, xs, order, lengths, half, qx, qy, qz, bd, bi, n, tau, k
                )
            if not done and not (tau <= (cheb * bmin) ** 2):
                for shell in range(cheb + 1, max_shell + 1):
                    for ox in range(-shell, shell + 1):
                        for oy in range(-shell, shell + 1):
                            for oz in range(-shell, shell + 1):
                                if max(abs(ox), max(abs(oy), abs(oz))) != shell:
                                    continue
                                if ox < lo[0] or ox > hi[0] or oy < lo[1] or oy > hi[1]:
                                    continue
                                if oz < lo[2] or oz > hi[2]:
                                    continue
                                c = (
                                    ((cx + ox) % nbins[0]) * nbins[1] + (cy + oy) % nbins[1]
                                ) * nbins[2] + (cz + oz) % nbins[2]
                                n, tau = _scan_bin(
                                    c,
                                    start,
                                    xs,
                                    order,
                                    lengths,
                                    half,
                                    qx,
                                    qy,
                                    qz,
                                    bd,
                                    bi,
                                    n,
                                    tau,
                                    k,
                                )
                    if tau <= (shell * bmin) ** 2:
                        break
            if n > k:
                _select(bd, bi, n, k)
                n = k
            if ordered:
                _heapsort(bd, bi, n)
            for m in range(k):
                out[q, m] = bi[m] if m < n else -1
    return out


def _offset_table(nbins: np.ndarray, bw: np.ndarray, cheb: int):
    """Every bin offset of Chebyshev norm <= cheb (each bin once under periodic wrap),
    sorted by the smallest squared distance any point of the centre bin can have to it."""
    axes = []
    for a in range(3):
        lo, hi = -((int(nbins[a]) - 1) // 2), int(nbins[a]) // 2
        axes.append(np.arange(max(lo, -cheb), min(hi, cheb) + 1))
    o = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    gap = np.maximum(np.abs(o) - 1, 0) * bw
    lower = (gap**2).sum(axis=1)
    s = np.argsort(lower, kind="stable")
    return np.ascontiguousarray(o[s]), np.ascontiguousarray(lower[s])


class NeighbourIndex:
    """A cell list over particle positions for repeated k-nearest queries."""

    def __init__(self, x, lengths, k, per_bin: float = 2.5, cheb: int = 16):
        self.x = np.ascontiguousarray(x, dtype=np.float64)
        self.lengths = np.asarray(lengths, dtype=np.float64)
        self.k = int(k)
        n = len(self.x)
        density = n / float(np.prod(self.lengths))
        # small bins (a few particles each) visited nearest-first: little overshoot of the
        # k-th neighbour's sphere
        width = (per_bin / density) ** (1.0 / 3.0)
        self.nbins = np.maximum(1, (self.lengths / width).astype(np.int64))
        self.order, self.start = _cell_list(self.x, self.lengths, self.nbins)
        self.sorted_x = np.ascontiguousarray(self.x[self.order])
        self.cheb = int(cheb)
        self.offsets, self.lower = _offset_table(self.nbins, self.lengths / self.nbins, self.cheb)

    def query(self, queries, ordered: bool = True):
        """Indices (Q, k) of the k nearest particles of each query point, nearest first
        (``ordered=False``: the same k in no particular order, a little faster)."""
        if self.k > len(self.x):
            raise ValueError(f"k = {self.k} exceeds the {len(self.x)} particles")
        return _knn(
            self.sorted_x,
            self.order,
            self.start,
            np.ascontiguousarray(queries, dtype=np.float64),
            self.lengths,
            self.k,
            self.nbins,
            self.offsets,
            self.lower,
            self.cheb,
            numba.get_num_threads(),
            bool(ordered),
        )


@njit(cache=True, parallel=True)
def _parcel_means(x, v, a_res, seeds, nbr, sizes, lengths):
    """Parcel centres (unwrapped about the seed, then wrapped), mean velocities and mean
    resolved force of the first ``sizes[s]`` neighbours of every seed."""
    nq = nbr.shape[0]
    ns = sizes.shape[0]
    px = np.empty((ns, nq, 3))
    pv = np.empty((ns, nq, 3))
    pa = np.empty((ns, nq))
    for q in prange(nq):
        i = seeds[q]
        sx = 0.0
        sy = 0.0
        sz = 0.0
        vx = 0.0
        vy = 0.0
        vz = 0.0
        sa = 0.0
        s = 0
        for m in range(nbr.shape[1]):
            j = nbr[q, m]
            dx = x[j, 0] - x[i, 0]
            dy = x[j, 1] - x[i, 1]
            dz = x[j, 2] - x[i, 2]
            sx += dx - lengths[0] * np.rint(dx / lengths[0])
            sy += dy - lengths[1] * np.rint(dy / lengths[1])
            sz += dz - lengths[2] * np.rint(dz / lengths[2])
            vx += v[j, 0]
            vy += v[j, 1]
            vz += v[j, 2]
            sa += a_res[j]
            while s < ns and sizes[s] == m + 1:
                inv = 1.0 / (m + 1)
                px[s, q, 0] = (x[i, 0] + sx * inv) % lengths[0]
                px[s, q, 1] = (x[i, 1] + sy * inv) % lengths[1]
                px[s, q, 2] = (x[i, 2] + sz * inv) % lengths[2]
                pv[s, q, 0] = vx * inv
                pv[s, q, 1] = vy * inv
                pv[s, q, 2] = vz * inv
                pa[s, q] = sa * inv
                s += 1
    return px, pv, pa


def parcel_means(x, v, a_res, seeds, nbr, sizes, lengths):
    """(centres, velocities, resolved force) per parcel size: arrays (len(sizes), Q, ...)."""
    sizes = np.asarray(sorted(sizes), dtype=np.int64)
    return _parcel_means(
        np.ascontiguousarray(x),
        np.ascontiguousarray(v),
        np.ascontiguousarray(a_res),
        np.asarray(seeds, dtype=np.int64),
        np.ascontiguousarray(nbr),
        sizes,
        np.asarray(lengths, dtype=np.float64),
    )
