"""The closure file: what a coarse-solver developer copies values from.

``results/<scene>/closure/`` holds

* ``correction.csv`` -- the fitted correction C(phi_f, Delta_f) = <beta_f>/<beta_WY(phi_f)>
  per particle size (``group``, with its ``Fr_p``), method (``eulerian``: filtered two-fluid;
  ``lagrangian``/``parcel``: coarse Euler-Lagrange, with ``n_p``), Wen & Yu form, filter width
  (``filter_dp`` = Delta_f/d_p, ``filter_over_L`` = Delta_f g/v_t^2) and phi_f bin, with its 95 %
  interval and whether the bin is reliable. The rows with ``filter_dp = inf`` are the
  Delta_f -> infinity intercepts. ``correction`` is normalised as ``closure.json`` says:
  divided by the self-induced-velocity baseline B(Delta_f) where the scene measured one (what
  is compared with the paper), the raw ratio otherwise; the raw ratio is kept beside it.
* ``closure.json`` -- the metadata (scene, Fr_p and v_t per group, the normalisation, the
  estimator, the forms, the interval rule, the warnings) and the kappa fits of 1 - kappa h(phi).

:func:`correction` (or :meth:`Closure.correction`) reads it back and interpolates: linearly in
phi_f between the reliable bins' mean phi_f, and between filter widths linearly in the paper's
abscissa 1/(Delta_f/d_p - 3), the Delta_f -> infinity intercept sitting at 0. Outside the
tabulated phi_f range or below the smallest tabulated width it returns NaN: no
extrapolation is invented. At a tabulated (bin mean, width) it returns the tabulated value
exactly (tested).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

FILES = ("correction.csv", "closure.json")

COLUMNS = {
    "group": "particle size group (d<d_p in um>)",
    "d_p": "particle diameter [m]",
    "Fr_p": "particle Froude number v_t^2 / (g d_p), v_t = tau_p g (the paper's)",
    "v_t": "the Stokes terminal velocity tau_p g [m/s] used for Fr_p and L",
    "method": "eulerian | lagrangian | parcel",
    "form": "Wen & Yu form the correction is normalised by (A or B)",
    "direction": "component of the drag (z: along gravity)",
    "n_p": "particles per parcel (1: fluid coarsening only)",
    "filter_cells": "filter width in fine cells (0 for the Delta_f -> infinity rows)",
    "filter_dp": "filter width Delta_f / d_p (inf: the Delta_f -> infinity intercept)",
    "filter_over_L": "Delta_f g / v_t^2",
    "phi_lo": "phi_f bin lower edge",
    "phi_hi": "phi_f bin upper edge",
    "phi_mean": "mean phi_f of the bin's samples",
    "correction": "<beta_f> / <beta_WY(phi_f)> (1 - H in the paper), normalised per closure.json",
    "correction_lo": "95 % interval, lower",
    "correction_hi": "95 % interval, upper",
    "raw": "the raw ratio (not divided by the baseline)",
    "baseline": "the self-induced-velocity baseline B(Delta_f) (NaN where not measured)",
    "reliable": (
        "enough independent filter volumes and a determined value (an interval no wider than "
        "analysis.max_interval_width x the value; intercepts: three reliable widths)"
    ),
}


def _inverse_width(filter_dp: ArrayLike) -> NDArray[np.float64]:
    """The paper's abscissa 1 / (Delta_f/d_p - 3): 0 at Delta_f -> infinity."""
    w = np.asarray(filter_dp, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(np.isinf(w), 0.0, 1.0 / (w - 3.0))


def _bool(series: pd.Series) -> pd.Series:
    return series.astype(str).str.lower().isin(["true", "1"])


def build(
    analysis_dir: Path, summary_path: Path, outdir: Path, cfg: Mapping[str, Any]
) -> list[Path]:
    """Write ``correction.csv`` and ``closure.json`` from the analysis tables and summary."""
    from . import atomic, config, stages

    analysis_dir, outdir = Path(analysis_dir), Path(outdir)
    summary = json.loads(Path(summary_path).read_text())
    corr = pd.read_csv(analysis_dir / "corrections.csv")
    ext = pd.read_csv(analysis_dir / "extrapolation.csv")
    kap_path = analysis_dir / "kappa.csv"
    kap = pd.read_csv(kap_path) if kap_path.stat().st_size > 1 else pd.DataFrame()
    divided = "ratio_over_baseline" in corr and bool(corr["ratio_over_baseline"].notna().any())
    v_t = {}
    for c in config.cases(cfg):
        v_t[stages.group_name(c.d_p)] = c.v_t
    g = float(cfg["material"]["gravity"])
    rows = corr.assign(
        raw=corr["ratio"],
        baseline=corr["baseline"] if "baseline" in corr else np.nan,
        reliable=_bool(corr["reliable"]),
    )
    if divided:
        rows = rows.assign(
            correction=corr["ratio_over_baseline"],
            correction_lo=corr["ratio_over_baseline_lo"],
            correction_hi=corr["ratio_over_baseline_hi"],
        )
    else:
        rows = rows.assign(
            correction=corr["ratio"], correction_lo=corr["ratio_lo"], correction_hi=corr["ratio_hi"]
        )
    lim = ext[_bool(ext["baseline_divided"]) == divided] if len(ext) else ext
    lim = lim.assign(
        filter_cells=0,
        filter_dp=np.inf,
        correction=lim["intercept"],
        correction_lo=lim["intercept_lo"],
        correction_hi=lim["intercept_hi"],
        raw=np.nan,
        baseline=np.nan,
        reliable=_bool(lim["reliable"]),
    )
    table = pd.concat([rows, lim], ignore_index=True)
    table["v_t"] = table["group"].map(v_t)
    table["filter_over_L"] = table["filter_dp"] * table["d_p"] * g / table["v_t"] ** 2
    table = table[list(COLUMNS)].sort_values(
        ["group", "method", "form", "direction", "n_p", "filter_dp", "phi_lo"], kind="stable"
    )
    if len(kap):
        kap = kap[_bool(kap["baseline_divided"]) == divided]
    meta = {
        "scene": summary.get("scene"),
        "purpose": summary.get("purpose"),
        "normalisation": (
            "divided by the self-induced-velocity baseline B(Delta_f) measured on the early, "
            "homogeneous snapshots (what is compared with the paper)"
            if divided
            else "raw: no baseline was measured in this scene"
        ),
        "baseline_divided": divided,
        "estimator": summary.get("estimator"),
        "formulation": summary.get("formulation"),
        "figures_form": stages.primary_form(cfg),
        "forms": stages.FORM_NAMES,
        "interval": summary.get("interval"),
        "reliability": summary.get("reliability"),
        "warnings": summary.get("warnings", []),
        "physics": summary.get("physics", []),
        "groups": {
            name: {"d_p": c.d_p, "Fr_p": c.froude, "v_t": c.v_t, "L": c.v_t**2 / g}
            for c in config.cases(cfg)
            for name in [stages.group_name(c.d_p)]
        },
        "gravity": g,
        "kappa": stages._records(kap) if len(kap) else [],
        "columns": COLUMNS,
        "interpolation": (
            "linear in phi_f between reliable bins' phi_mean; between widths linear in "
            "1/(Delta_f/d_p - 3), the Delta_f -> infinity intercept at 0; NaN outside the "
            "tabulated range (coarsedrag.closure.correction)"
        ),
    }
    outdir.mkdir(parents=True, exist_ok=True)
    with atomic.output(outdir / "correction.csv") as tmp:
        table.to_csv(tmp, index=False)
    atomic.write_json(outdir / "closure.json", meta)
    return [outdir / name for name in FILES]


@dataclass
class Closure:
    """A closure directory read back: ``table`` (correction.csv) and ``meta`` (closure.json)."""

    table: pd.DataFrame
    meta: dict[str, Any]

    @classmethod
    def load(cls, directory: str | Path) -> Closure:
        d = Path(directory)
        for name in FILES:
            if not (d / name).is_file():
                raise FileNotFoundError(f"{d}: no {name} (run the workflow's closure target)")
        table = pd.read_csv(d / "correction.csv")
        table["reliable"] = _bool(table["reliable"])
        return cls(table, json.loads((d / "closure.json").read_text()))

    def select(
        self,
        *,
        group: str | None = None,
        method: str = "eulerian",
        form: str | None = None,
        n_p: int = 1,
        direction: str = "z",
    ) -> pd.DataFrame:
        """The rows of one (group, method, form, n_p, direction)."""
        t = self.table
        groups = sorted(t["group"].unique())
        if group is None:
            if len(groups) != 1:
                raise ValueError(f"several particle sizes {groups}: say which (group=...)")
            group = groups[0]
        form = form or self.meta.get("figures_form", "B")
        sel = t[
            (t["group"] == group)
            & (t["method"] == method)
            & (t["form"] == form)
            & (t["n_p"] == n_p)
            & (t["direction"] == direction)
        ]
        if sel.empty:
            raise ValueError(
                f"no rows for group={group} method={method} form={form} n_p={n_p} "
                f"direction={direction}; the table has groups {groups}, methods "
                f"{sorted(t['method'].unique())}, n_p {sorted(t['n_p'].unique())}"
            )
        return sel

    def correction(
        self,
        phi_f: ArrayLike,
        filter_size: ArrayLike,
        *,
        units: str = "m",
        reliable_only: bool = True,
        **which: Any,
    ) -> NDArray[np.float64]:
        """The correction (1 - H) at filtered solid fraction ``phi_f`` and filter width
        ``filter_size`` (in metres, or ``units="dp"`` (Delta_f/d_p) or ``"L"``
        (Delta_f g/v_t^2)); ``which``: group,
        method, form, n_p, direction as in :meth:`select`. NaN outside the table."""
        sel = self.select(**which)
        if reliable_only:
            sel = sel[sel["reliable"]]
        d_p = float(sel["d_p"].iloc[0]) if len(sel) else np.nan
        size = np.asarray(filter_size, dtype=float)
        if units == "m":
            width_dp = size / d_p
        elif units == "dp":
            width_dp = size
        elif units == "L":
            length = self.meta["groups"][str(sel["group"].iloc[0])]["L"] if len(sel) else np.nan
            width_dp = size * length / d_p
        else:
            raise ValueError(f"units {units!r}: m, dp or L")
        phi = np.asarray(phi_f, dtype=float)
        phi, width_dp = np.broadcast_arrays(phi, width_dp)
        widths = np.array(sorted(sel["filter_dp"].unique()))
        per_width = {}
        for w in widths:
            rows = sel[(sel["filter_dp"] == w) & np.isfinite(sel["correction"])]
            rows = rows.sort_values("phi_mean")
            xp, fp = rows["phi_mean"].to_numpy(float), rows["correction"].to_numpy(float)
            if xp.size:
                per_width[w] = np.where(
                    (phi >= xp[0]) & (phi <= xp[-1]), np.interp(phi, xp, fp), np.nan
                )
        out = np.full(phi.shape, np.nan)
        finite = [w for w in widths if w in per_width]
        for w in finite:  # exactly a tabulated width (3 d_p included)
            hit = np.isclose(width_dp, w, rtol=1e-12, atol=0) | (np.isinf(w) & np.isinf(width_dp))
            out = np.where(hit, per_width[w], out)
        wide = [w for w in finite if w > 3.0]  # the abscissa needs widths > 3 d_p
        x_tab = _inverse_width(wide)  # decreasing with width
        x = _inverse_width(width_dp)
        for lo, hi, xlo, xhi in zip(wide[:-1], wide[1:], x_tab[:-1], x_tab[1:], strict=True):
            inside = (width_dp > lo) & (width_dp < hi)
            t = (x - xlo) / (xhi - xlo)
            out = np.where(inside, (1 - t) * per_width[lo] + t * per_width[hi], out)
        return out


def correction(
    phi_f: ArrayLike, filter_size: ArrayLike, closure_dir: str | Path, **kwargs: Any
) -> NDArray[np.float64]:
    """The correction <beta_f>/<beta_WY> at (phi_f, Delta_f) from ``closure_dir``
    (``results/<scene>/closure``); see :meth:`Closure.correction` for the keywords. Example::

        from coarsedrag import closure
        h = closure.correction([0.05, 0.1], 0.002, "results/clusters/closure")  # 2 mm cells
    """
    return Closure.load(closure_dir).correction(phi_f, filter_size, **kwargs)
