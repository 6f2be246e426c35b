"""Grid operations on fully periodic, uniform, cell-centred grids.

* :func:`box_filter` - mean over a cube of ``width`` cells (odd) centred on each
  cell, periodic wrap, separable moving sums (scipy's uniform_filter1d, a running
  sum in C): cost independent of the width.
* :func:`map_to_grid` - particle quantities to cells with the mollification kernel
  of Pepiot & Desjardins (2012) over its full 5-cell support per direction, or
  trilinear (cloud-in-cell); weights renormalised so the mapped total equals the
  particle total to round-off, also across periodic faces.
* :func:`interpolate` - grid values at points, ``trilinear`` or ``cell`` (the value
  of the containing cell, as OpenFOAM's ``cell`` interpolation).
* :func:`gradient` - periodic central differences.

Grids are indexed ``[ix, iy, iz, ...]``; trailing axes (vector components) are
carried along.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage

FloatArray = NDArray[np.float64]
Mapping = Literal["kernel", "trilinear"]
Interpolation = Literal["trilinear", "cell"]


def box_filter(field: ArrayLike, width: int) -> FloatArray:
    """Periodic box mean over ``width``^3 cells (``width`` odd) of a grid field.

    ``width = 1`` returns the field unchanged (exactly).
    """
    a = np.asarray(field, dtype=np.float64)
    if width < 1 or width % 2 == 0:
        raise ValueError(f"filter width must be an odd number of cells >= 1, got {width}")
    if width == 1:
        return a.copy()
    for axis in range(3):
        if width > a.shape[axis]:
            raise ValueError(
                f"filter width {width} exceeds the grid's {a.shape[axis]} cells along axis {axis}"
            )
        a = ndimage.uniform_filter1d(a, width, axis=axis, mode="wrap")
    return a


def box_filter_reference(field: ArrayLike, width: int) -> FloatArray:
    """Straightforward O(width^3) periodic box mean (reference for tests)."""
    a = np.asarray(field, dtype=np.float64)
    h = width // 2
    out = np.zeros_like(a)
    for i in range(-h, h + 1):
        for j in range(-h, h + 1):
            for k in range(-h, h + 1):
                out += np.roll(a, shift=(i, j, k), axis=(0, 1, 2))
    return out / width**3


def favre_filter(
    weight: FloatArray, value: FloatArray, width: int
) -> tuple[FloatArray, FloatArray]:
    """(filtered weight, weight-averaged filtered value): <w q>_G / <w>_G.

    Where the filtered weight is zero the value is 0.
    """
    wf = box_filter(weight, width)
    w = weight[..., None] if value.ndim == weight.ndim + 1 else weight
    num = box_filter(w * value, width)
    den = wf[..., None] if value.ndim == weight.ndim + 1 else wf
    with np.errstate(invalid="ignore", divide="ignore"):
        q = np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)
    return wf, q


def gradient(field: ArrayLike, spacing: ArrayLike) -> FloatArray:
    """Periodic central-difference gradient of a scalar grid field -> (..., 3)."""
    a = np.asarray(field, dtype=np.float64)
    dx = np.asarray(spacing, dtype=np.float64)
    return np.stack(
        [(np.roll(a, -1, axis=ax) - np.roll(a, 1, axis=ax)) / (2.0 * dx[ax]) for ax in range(3)],
        axis=-1,
    )


def kernel_weights(s: ArrayLike) -> FloatArray:
    """Pepiot-Desjardins kernel weights of the 5 cells at offsets -2..2 for a point at
    ``s`` cells from the centre of its own cell (-0.5 <= s < 0.5). Shape (..., 5); rows sum to 1.
    """
    s = np.asarray(s, dtype=np.float64)
    offs = np.arange(-2, 3, dtype=np.float64)
    lengths = np.abs(offs - s[..., None])
    return pepiot_kernel(lengths)


def pepiot_kernel(distance: ArrayLike) -> FloatArray:
    """The 1-D mollification kernel xi(L), L = |distance| / cell size."""
    L = np.abs(np.asarray(distance, dtype=np.float64))
    inner = L**4 / 4.0 - 5.0 * L**2 / 8.0 + 115.0 / 192.0
    mid = -(L**4) / 6.0 + 5.0 * L**3 / 6.0 - 5.0 * L**2 / 4.0 + 5.0 * L / 24.0 + 55.0 / 96.0
    outer = (2.5 - L) ** 4 / 24.0
    return np.where(L <= 0.5, inner, np.where(L <= 1.5, mid, np.where(L <= 2.5, outer, 0.0)))


def _stencil(
    x: FloatArray, spacing: FloatArray, shape: tuple[int, int, int], scheme: str
) -> tuple[list[NDArray[np.int64]], list[FloatArray]]:
    """Per-direction cell indices (N, m) and weights (N, m) of the stencil of each point."""
    idx, wts = [], []
    for ax in range(3):
        u = x[:, ax] / spacing[ax]
        if scheme == "kernel":
            base = np.floor(u).astype(np.int64)
            s = u - (base + 0.5)
            w = kernel_weights(s)
            cells = base[:, None] + np.arange(-2, 3)
        elif scheme == "trilinear":
            base = np.floor(u - 0.5).astype(np.int64)
            t = u - 0.5 - base
            w = np.stack([1.0 - t, t], axis=1)
            cells = base[:, None] + np.arange(0, 2)
        elif scheme == "cell":
            cells = np.floor(u).astype(np.int64)[:, None]
            w = np.ones((len(u), 1))
        else:
            raise ValueError(f"unknown stencil {scheme!r}")
        idx.append(np.mod(cells, shape[ax]))
        wts.append(w)
    return idx, wts


def map_to_grid(
    x: ArrayLike,
    values: ArrayLike,
    shape: tuple[int, int, int],
    spacing: ArrayLike,
    scheme: Mapping = "kernel",
) -> FloatArray:
    """Sum of particle ``values`` (N,) or (N, k) distributed to cells; returns (nx, ny, nz[, k]).

    The weights of each particle are renormalised to sum to exactly one, so
    ``result.sum() == values.sum()`` to round-off. Positions must be in the box.
    """
    x = np.asarray(x, dtype=np.float64)
    vals = np.asarray(values, dtype=np.float64)
    vec = vals.ndim == 2
    v2 = vals if vec else vals[:, None]
    dx = np.asarray(spacing, dtype=np.float64)
    (ix, iy, iz), (wx, wy, wz) = _stencil(x, dx, shape, scheme)
    total = (wx.sum(1) * wy.sum(1) * wz.sum(1))[:, None]
    ncell = shape[0] * shape[1] * shape[2]
    out = np.zeros((ncell, v2.shape[1]))
    for a in range(ix.shape[1]):
        for b in range(iy.shape[1]):
            wab = wx[:, a] * wy[:, b]
            flat_ab = (ix[:, a] * shape[1] + iy[:, b]) * shape[2]
            for c in range(iz.shape[1]):
                w = (wab * wz[:, c])[:, None] / total
                flat = flat_ab + iz[:, c]
                for k in range(v2.shape[1]):
                    out[:, k] += np.bincount(flat, weights=w[:, 0] * v2[:, k], minlength=ncell)
    out = out.reshape(*shape, v2.shape[1])
    return out if vec else out[..., 0]


def interpolate(
    field: ArrayLike, x: ArrayLike, spacing: ArrayLike, scheme: Interpolation = "trilinear"
) -> FloatArray:
    """Grid ``field`` (nx, ny, nz[, k]) at points ``x`` (N, 3), periodic."""
    f = np.asarray(field, dtype=np.float64)
    shape = (f.shape[0], f.shape[1], f.shape[2])
    x = np.asarray(x, dtype=np.float64)
    (ix, iy, iz), (wx, wy, wz) = _stencil(x, np.asarray(spacing, dtype=np.float64), shape, scheme)
    out = np.zeros((len(x), *f.shape[3:]))
    for a in range(ix.shape[1]):
        for b in range(iy.shape[1]):
            for c in range(iz.shape[1]):
                w = wx[:, a] * wy[:, b] * wz[:, c]
                vals = f[ix[:, a], iy[:, b], iz[:, c]]
                out += (w.reshape(-1, *([1] * (f.ndim - 3)))) * vals
    return out
