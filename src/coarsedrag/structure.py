"""How heterogeneous a snapshot is: the measures that tell clusters from a homogeneous
suspension and from artefacts (issue "Clusters on a workstation").

* ``std`` of phi at the grid and after box filters of a few widths, each against the
  Poisson value of a random suspension with the same particles per filter volume
  (``phi / sqrt(particles per volume)``): clusters are meso-scale, so the test of
  "clustered" is the filtered phi at widths near v_t^2/g, not the grid-cell spread;
* the lateral integral length of the two-point correlation of phi' (cells): a structure of
  many cells, not one (a grid-scale instability collapses into single-cell clumps);
* the layer-averaged profile phi(z) and whether it is pinned to the jump patch (the layers
  next to z = 0 and z = L_z far from the others, in units of their spread, in most
  snapshots: an artefact of the drive, not a cluster -- clusters make bands anywhere);
* the domain-mean slip over Wen & Yu's at <phi> (the macroscopic drag reduction).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import filtering, physics
from .snapshot import Snapshot

PINNED_Z = 3.0  # end layers this many spreads of the other layers from them: pinned


def correlation_length(phi: np.ndarray) -> float:
    """Integral length [cells] of the lateral (x, y) two-point correlation r of phi':
    r(0)/2 + sum of r up to its first zero (trapezoidal; white noise: 0.5 cell)."""
    f = np.asarray(phi, dtype=float) - float(np.mean(phi))
    var = float(f.var())
    if var <= 0:
        return 0.0
    spec = np.fft.rfftn(f)
    ac = np.fft.irfftn(spec * np.conj(spec), s=f.shape, axes=(0, 1, 2)) / f.size / var
    half = min(f.shape[0], f.shape[1]) // 2 + 1
    r = 0.5 * (ac[:half, 0, 0] + ac[0, :half, 0])
    stop = int(np.argmax(r <= 0)) if np.any(r <= 0) else r.size
    return float(r[:stop].sum() - 0.5)


def structure_lengths(phi: np.ndarray, noise_var: float) -> dict[str, float]:
    """The two-point correlation of phi' with the counting noise taken out [cells].

    Particle counting adds white noise of variance ``noise_var`` (Poisson: <phi>^2 / particles
    per cell) to the zero lag only, so :func:`correlation_length` sees a structure of ``l``
    cells as about ``l (1 - noise share)``: with ~5 particles per cell and phi std twice the
    Poisson value a quarter of the variance is noise. Here r(k) = C(k) / (C(0) - noise_var)
    for k >= 1: ``lateral`` and ``vertical`` (along z, gravity) are 1/2 + sum of r up to its
    first zero, ``lateral_extent`` that first zero (the lag at which phi' decorrelates
    across gravity; NaN where it does not within half the box: box-limited, the sums then
    run to half the box). All NaN where the variance is under 1.2x the noise."""
    f = np.asarray(phi, dtype=float) - float(np.mean(phi))
    var = float(f.var())
    nan = {"lateral": float("nan"), "vertical": float("nan"), "lateral_extent": float("nan")}
    if not var > 1.2 * noise_var:
        return nan
    spec = np.fft.rfftn(f)
    c = np.fft.irfftn(spec * np.conj(spec), s=f.shape, axes=(0, 1, 2)) / f.size
    signal = var - noise_var

    def integral(r: np.ndarray) -> tuple[float, float]:
        r = np.r_[1.0, r[1:] / signal]
        if not np.any(r <= 0):  # not decorrelated within half the box: box-limited
            return float(r.sum() - 0.5), float("nan")
        stop = int(np.argmax(r <= 0))
        return float(r[:stop].sum() - 0.5), float(stop)

    half = min(f.shape[0], f.shape[1]) // 2 + 1
    lateral, extent = integral(0.5 * (c[:half, 0, 0] + c[0, :half, 0]))
    vertical, _ = integral(c[0, 0, : f.shape[2] // 2 + 1])
    return {"lateral": lateral, "vertical": vertical, "lateral_extent": extent}


def heterogeneity(snap: Snapshot, widths: Sequence[int] = (3, 5, 7)) -> dict[str, Any]:
    """The measures of the module docstring for one snapshot (widths that fit the box)."""
    phi = np.asarray(snap.phi, dtype=float)
    mean = float(phi.mean())
    per_cell = snap.n_particles / phi.size
    poisson = mean / np.sqrt(per_cell) if per_cell > 0 else float("nan")
    out: dict[str, Any] = {
        "time": float(snap.time),
        "phi_std": float(phi.std()),
        "phi_std_poisson": float(poisson),
        "filtered": [],
        "correlation_length_cells": correlation_length(phi),
    }
    lengths = structure_lengths(phi, poisson**2)
    out["structure_lateral_cells"] = lengths["lateral"]
    out["structure_vertical_cells"] = lengths["vertical"]
    out["structure_extent_cells"] = lengths["lateral_extent"]
    for w in widths:
        if w > min(snap.shape) or w % 2 == 0:
            continue
        std = float(filtering.box_filter(phi, w).std())
        ref = poisson / w**1.5
        out["filtered"].append(
            {"width": int(w), "std": std, "poisson": float(ref), "ratio": float(std / ref)}
        )
    profile = phi.mean(axis=(0, 1))
    layer_poisson = poisson / np.sqrt(phi.shape[0] * phi.shape[1])
    ends = np.r_[profile[:2], profile[-2:]]
    rest = profile[2:-2] if profile.size > 6 else profile
    # how far the layers next to the jump patch sit from the others, in units of the spread
    # of the other layers (never below counting noise): clusters make bands anywhere in z,
    # a lost drive makes one at the patch, snapshot after snapshot
    spread = max(float(rest.std()), float(layer_poisson))
    z = (float(ends.mean()) - float(rest.mean())) / spread
    out["layer_std"] = float(profile.std())
    out["layer_std_poisson"] = float(layer_poisson)
    out["end_layers_z"] = float(z)
    out["pinned_to_jump"] = bool(abs(z) > PINNED_Z)
    mat = physics.Material(
        rho_p=snap.rho_p, rho_g=snap.rho_g, mu_g=snap.mu_g, gravity=abs(float(snap.gravity[2]))
    )
    w_ref = physics.wen_yu_terminal_velocity(snap.d_p, mean, mat, model="B")
    out["slip_over_wen_yu"] = float(snap.mean_slip()[2] / w_ref)
    return out


def summary_line(series: Sequence[dict[str, Any]]) -> str:
    """One sentence on the last snapshot's heterogeneity (and a pinned profile, if any)."""
    if not series:
        return ""
    last = series[-1]
    filt = ", ".join(f"{f['ratio']:.1f}x at {f['width']} cells" for f in last["filtered"])
    text = (
        f" Heterogeneity at the last snapshot: phi std {last['phi_std']:.3g} "
        f"({last['phi_std'] / last['phi_std_poisson']:.1f}x Poisson); filtered {filt}; "
        f"lateral correlation length {last['correlation_length_cells']:.2g} cells "
        f"({_structure_text(last)}); "
        f"domain-mean slip {last['slip_over_wen_yu']:.2f}x Wen & Yu at <phi>."
    )
    if pinned_profile(series):
        z = float(np.median([s["end_layers_z"] for s in series]))
        text = (
            " WARNING: the mean-phi profile is pinned to the jump patch (the layers next to "
            f"it sit {z:+.1f} layer spreads from the others in most snapshots): an artefact "
            "of the drive (a fixedJump lost on part of the patch?), not a cluster." + text
        )
    return text


def _structure_text(h: dict[str, Any]) -> str:
    lat = h.get("structure_lateral_cells", float("nan"))
    if lat is None or not np.isfinite(lat):
        return "no structure above counting noise"
    extent = h.get("structure_extent_cells")
    where = (
        f"decorrelated at {extent:.0f} cells across"
        if extent is not None and np.isfinite(extent)
        else "not decorrelated within half the box across: box-limited"
    )
    return (
        f"counting noise removed: {lat:.2g} across, {h['structure_vertical_cells']:.2g} along "
        f"gravity, {where}"
    )


def pinned_profile(series: Sequence[dict[str, Any]]) -> bool:
    """A profile pinned to the jump patch in at least half the snapshots, the same way."""
    flags = [np.sign(s["end_layers_z"]) for s in series if s["pinned_to_jump"]]
    if not flags:
        return False
    return max(flags.count(1.0), flags.count(-1.0)) >= max(1, (len(series) + 1) // 2)
