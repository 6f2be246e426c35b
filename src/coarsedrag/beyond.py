"""Beyond the paper, on a scene's snapshots: the two-marker correction C(phi_f, m2) with m2
the dimensionless filtered slip |w~_z|/v_t or the filtered phi variance
(:mod:`coarsedrag.twomarker`), Eulerian and Lagrangian, and the a-priori dynamic kappa
(:mod:`coarsedrag.dynamic`, Eulerian).

``run`` writes to ``results/<scene>/beyond/``: ``two_marker.csv`` (the 2-D bins with the
project's intervals, a ``marker`` column naming the second marker), ``two_marker.png`` (per
marker: heat map and curves at a fixed marker bin, per width, the primary method),
``dynamic_kappa.csv`` (K_dynamic and K_true per snapshot and width, with the sums L M and
M M per phi^ bin of ``K_PHI_EDGES``) and ``beyond.json`` (the
share of the one-marker scatter each marker explains per method and width, K per width as
mean and snapshot spread, what each number means). The analysis stage copies
``beyond.json`` into ``summary.json`` (key ``beyond``) beside the kappa it fitted.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import (
    atomic,
    binning,
    coarsening,
    config,
    dynamic,
    filtering,
    fitting,
    snapshot,
    stages,
    twomarker,
)

FILES = ("beyond.json", "two_marker.csv", "two_marker.png", "dynamic_kappa.csv")
#: the phi^ bins of the dynamic K per bin
K_PHI_EDGES = np.array([0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.45, 0.64])


def _settings(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The ``analysis.beyond`` block with its defaults (configs validated before the block
    existed lack it)."""
    got = dict(cfg["analysis"].get("beyond", {}))
    got.setdefault("markers", ["slip", "phi_variance"])
    got.setdefault("methods", ["eulerian", "lagrangian", "parcel"])
    got.setdefault("test_extra", 2)
    return got


def _markers(
    state: coarsening.GridState,
    samples: coarsening.Samples,
    where: np.ndarray | None,
    spacing: np.ndarray,
    v_t: float,
    kinds: Sequence[str],
) -> dict[str, dict[str, np.ndarray]]:
    """The second-marker values of ``samples`` for each marker kind (``where``: the sample
    positions of a particle or parcel method, where the phi variance is gathered)."""
    out: dict[str, dict[str, np.ndarray]] = {}
    for kind in kinds:
        if kind == "slip":
            out[kind] = twomarker.slip_marker(samples, v_t)
            continue
        var = twomarker.phi_variance(state.phi, samples.filter_cells)
        if where is not None:
            gather = state.convention.gather_phi
            var = filtering.interpolate(var, where, spacing, gather)  # type: ignore[arg-type]
        out[kind] = twomarker.variance_marker(samples, var)
    return out


def _method_samples(
    snap: snapshot.Snapshot,
    state: coarsening.GridState,
    method: str,
    width: int,
    parcel_sizes: Sequence[int],
    neighbours: dict[int, np.ndarray | None],
    seeds: np.ndarray | None = None,
) -> list[tuple[coarsening.Samples, np.ndarray | None]]:
    """The samples of one method and width with their positions (None on the grid); parcels
    of every size above one, seeded at ``seeds`` (None: every particle; ``neighbours``
    caches their indices across widths)."""
    if method == "eulerian":
        return [(coarsening.eulerian(snap, width, state=state), None)]
    if method == "lagrangian":
        return [(coarsening.lagrangian(snap, width, state=state), snap.x)]
    out: list[tuple[coarsening.Samples, np.ndarray | None]] = []
    for n_p in sorted({int(n) for n in parcel_sizes if n > 1}):
        got, centres, neighbours[n_p] = coarsening.parcels(
            snap, width, n_p, state=state, seeds=seeds, neighbours=neighbours.get(n_p)
        )
        out.append((got, centres))
    return out


def _per_case(
    paths: Sequence[Path],
    case: config.Case,
    cfg: Mapping[str, Any],
    settings: Mapping[str, Any],
    progress: Callable[[str], None] | None = None,
) -> tuple[dict[str, list[pd.DataFrame]], list[dict[str, Any]]]:
    ana = cfg["analysis"]
    edges = binning.bin_edges(ana["phi_bin_width"], ana["phi_bin_max"])
    widths = [w for w in ana["filter_cells"] if w > 1]
    test_extra = int(settings["test_extra"])
    tables: dict[str, list[pd.DataFrame]] = {k: [] for k in settings["markers"]}
    rows = []
    for n, path in enumerate(paths):
        if progress:
            progress(f"{case.name}: snapshot {n + 1}/{len(paths)} ({Path(path).name})")
        snap = snapshot.read(path)
        # the analysis's own convention, slip floor and parcel seeds: summed over the marker's
        # bins these tables are the analysis's one-marker tables
        state = coarsening.grid_state(snap, stages.convention(cfg, snap))
        seeds = coarsening.parcel_seeds(
            snap.n_particles, ana.get("parcel_seed_fraction", 1.0), ana.get("parcel_seed", 0)
        )
        h = float(snap.spacing[0])
        cell_dp = h / snap.d_p
        per: dict[str, list[pd.DataFrame]] = {k: [] for k in settings["markers"]}
        neighbours: dict[int, np.ndarray | None] = {}
        for w in widths:
            for method in settings["methods"]:
                sizes = ana.get("parcel_sizes", [1])
                got = _method_samples(snap, state, method, w, sizes, neighbours, seeds)
                for samples, where in got:
                    values = _markers(
                        state, samples, where, snap.spacing, case.v_t, settings["markers"]
                    )
                    for kind, marker in values.items():
                        bins = twomarker.MARKERS[kind][0]
                        per[kind].append(
                            twomarker.joint_table(
                                samples,
                                edges,
                                case.v_t,
                                cell_dp,
                                slip_edges=bins,
                                min_slip=ana["min_slip"],
                                marker=marker,
                            )
                        )
            t = w + test_extra
            if t > min(snap.shape):
                continue
            f_d, f_t, _ = dynamic.igci_levels(w * h, t * h, case.v_t, case.material.gravity)
            phi_bar, ug, us = dynamic.level_fields(state.phi, state.u_g, state.u_s, w)
            dyn = dynamic.germano(phi_bar, ug, us, t, f_d, f_t, phi_max=ana["phi_max"])
            k_bin, mm_bin = dynamic.binned_k(dyn, K_PHI_EDGES)
            rows.append(
                {
                    "case": case.name,
                    "Fr_p": case.froude,
                    "time": snap.time,
                    "filter_cells": w,
                    "filter_dp": w * cell_dp,
                    "test_cells": t,
                    "f_delta": f_d,
                    "f_test": f_t,
                    "K_dynamic": dyn.K,
                    "K_true": dynamic.true_k(
                        state.phi, state.u_g, state.u_s, w, f_d, phi_max=ana["phi_max"]
                    ),
                    # per phi^ bin: sum L M and sum M M (additive over snapshots)
                    **{
                        f"LM_{i}": float(k * m) if m > 0 else 0.0
                        for i, (k, m) in enumerate(zip(k_bin, mm_bin, strict=True))
                    },  # fmt: skip
                    **{f"MM_{i}": float(m) for i, m in enumerate(mm_bin)},
                }
            )
        for kind, got in per.items():
            if got:
                tables[kind].append(pd.concat(got, ignore_index=True))
    return tables, rows


def run(
    snapshots: Mapping[str, Sequence[Path]],
    cfg: Mapping[str, Any],
    outdir: Path,
    *,
    n_boot: int = 200,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Both analyses on the snapshots of every case; writes ``FILES`` to ``outdir``."""
    outdir = Path(outdir)
    ana = cfg["analysis"]
    settings = _settings(cfg)
    form = stages.primary_form(cfg)
    corr_all, ex_all, dyn_rows = [], [], []
    for name, paths in sorted(snapshots.items()):
        case = config.case_by_name(cfg, name)
        tables, rows = _per_case([Path(p) for p in sorted(paths)], case, cfg, settings, progress)
        dyn_rows += rows
        for kind, got in tables.items():
            if not got:
                continue
            st = fitting.stack({name: got}, keys=binning.KEYS2)
            corr, _ = fitting.correction_table(
                st, n_boot=n_boot, min_count=ana["min_bin_count"],
                max_width=ana["max_interval_width"],
            )  # fmt: skip
            corr.insert(0, "marker", kind)
            corr.insert(0, "Fr_p", case.froude)
            corr.insert(0, "case", name)
            corr_all.append(corr)
            ex = twomarker.explained(twomarker.combine(got))
            ex_all.append(ex.assign(case=name, Fr_p=case.froude, marker=kind))
    corr = pd.concat(corr_all, ignore_index=True) if corr_all else pd.DataFrame()
    ex = pd.concat(ex_all, ignore_index=True) if ex_all else pd.DataFrame()
    dyn = pd.DataFrame(dyn_rows)
    outdir.mkdir(parents=True, exist_ok=True)
    with atomic.output(outdir / "two_marker.csv") as tmp:  # the bins that hold samples
        (corr[corr["n_used"] > 0] if len(corr) else corr).to_csv(tmp, index=False)
    with atomic.output(outdir / "dynamic_kappa.csv") as tmp:
        dyn.to_csv(tmp, index=False)
    _figure(corr, form, cfg, settings, outdir / "two_marker.png")
    dyn_summary = []
    if len(dyn):
        for (case, fr, w), g in dyn.groupby(["case", "Fr_p", "filter_dp"]):
            dyn_summary.append(
                {
                    "case": case,
                    "Fr_p": fr,
                    "filter_dp": w,
                    "test_cells": int(g["test_cells"].iloc[0]),
                    "f_delta": float(g["f_delta"].iloc[0]),
                    "K_dynamic_mean": float(g["K_dynamic"].mean()),
                    "K_dynamic_sd": float(g["K_dynamic"].std(ddof=1)) if len(g) > 1 else None,
                    "K_true_mean": float(g["K_true"].mean()),
                    "K_true_sd": float(g["K_true"].std(ddof=1)) if len(g) > 1 else None,
                    "snapshots": int(len(g)),
                    "K_by_phi": _k_by_phi(g),
                }
            )
    out = {
        "scene": cfg.get("scene"),
        "form": form,
        "two_marker": {
            "markers": {
                k: {
                    "what": twomarker.MARKERS[k][1],
                    "bins": [float(v) for v in twomarker.MARKERS[k][0] if np.isfinite(v)],
                    "last_bin_open": bool(np.isinf(twomarker.MARKERS[k][0][-1])),
                }
                for k in settings["markers"]
            },
            "methods": list(settings["methods"]),
            "explained_means": (
                "1 - R_2D / R_1D, R the residual sum (F - H M)^2 of the force-ratio estimator "
                "within the bins: the share of the one-marker scatter the marker accounts for"
            ),
            "explained": stages._records(ex[ex["form"] == form]) if len(ex) else [],
        },
        "dynamic_kappa": {
            "what": (
                "Parmentier's Germano-type K from the Delta-level fields, test filter Delta + "
                f"{settings['test_extra']} cells, model H = K h(phi) f(Delta) with Igci & "
                "Sundaresan's f; K_true: the K the fine data's drift flux implies at Delta with "
                "the same model"
            ),
            "per_width": dyn_summary,
        },
    }
    atomic.write_json(outdir / "beyond.json", out)
    return out


def _k_by_phi(rows: pd.DataFrame) -> list[dict[str, float]]:
    """The dynamic K per phi^ bin over the snapshots of ``rows``: sum L M / sum M M, with the
    bin's share of the domain's sum M M (bins without weight left out)."""
    total = sum(float(rows[f"MM_{i}"].sum()) for i in range(len(K_PHI_EDGES) - 1))
    out = []
    for i in range(len(K_PHI_EDGES) - 1):
        mm = float(rows[f"MM_{i}"].sum())
        if mm > 0:
            out.append(
                {
                    "phi_lo": float(K_PHI_EDGES[i]),
                    "phi_hi": float(K_PHI_EDGES[i + 1]),
                    "K": float(rows[f"LM_{i}"].sum()) / mm,
                    "weight": mm / total,
                }
            )
    return out


def fitted_kappa(summary: Mapping[str, Any], form: str) -> list[dict[str, Any]]:
    """The Eulerian, single-particle kappa fits of ``summary`` in ``form`` (baseline-divided
    where the analysis divided), the reference the dynamic K is set beside."""
    kap = pd.DataFrame(summary.get("kappa", []))
    if not len(kap):
        return []
    divided = bool(kap["baseline_divided"].any())
    kap = kap[
        (kap["method"] == "eulerian")
        & (kap["form"] == form)
        & (kap["n_p"] == 1)
        & (kap["baseline_divided"] == divided)
    ]
    return stages._records(kap) if len(kap) else []


def _figure(
    corr: pd.DataFrame,
    form: str,
    cfg: Mapping[str, Any],
    settings: Mapping[str, Any],
    out_png: Path,
) -> None:
    """Per marker two rows (heat map; curves at fixed marker bins), one column per width,
    for the first configured method."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    widths = [w for w in cfg["analysis"]["filter_cells"] if w > 1] or [1]
    cell_dp = float(cfg["domain"]["cell_dp"])
    step = float(cfg["analysis"]["phi_bin_width"])
    method = settings["methods"][0]
    kinds = list(settings["markers"])
    names = {"slip": r"$|\tilde w_z|/v_t$", "phi_variance": r"$\langle\phi'^2\rangle$"}
    short = {"slip": "slip", "phi_variance": "var"}
    if len(corr):
        keep = (corr["form"] == form) & corr["reliable"] & (corr["method"] == method)
        sel = corr[keep]
    else:
        sel = corr
    fig, axes = plt.subplots(
        2 * len(kinds),
        len(widths),
        figsize=(4.3 * len(widths), 3.8 * 2 * len(kinds)),
        squeeze=False,
    )
    for r, kind in enumerate(kinds):
        part = sel[sel["marker"] == kind] if len(sel) else sel
        for k, w in enumerate(widths):
            g = part[part["filter_cells"] == w] if len(part) else part
            ax = axes[2 * r, k]
            ax.set_title(f"Δf = {w * cell_dp:g} d_p, by {short[kind]} (model {form})", fontsize=9)
            ax.set_xlabel(r"$\bar\phi$")
            ax.set_ylabel(f"{names[kind]} (bin)")
            if len(g):
                piv = g.pivot_table(index="m2_lo", columns="phi_lo", values="ratio")
                xs = np.append(piv.columns.to_numpy(float), float(piv.columns.max()) + step)
                im = ax.pcolormesh(
                    xs,
                    np.arange(len(piv.index) + 1),
                    piv.to_numpy(),
                    vmin=0,
                    vmax=1.2,
                    cmap="viridis",
                )
                ax.set_yticks(np.arange(len(piv.index)) + 0.5)
                tops = g.groupby("m2_lo")["m2_hi"].first()
                ax.set_yticklabels([f"{v:g}–{tops[v]:g}" for v in piv.index], fontsize=7)
                fig.colorbar(im, ax=ax, label="correction (force ratio) = 1 - H")
            else:
                ax.text(0.5, 0.5, "no reliable bin", ha="center", transform=ax.transAxes)
            ax = axes[2 * r + 1, k]
            for lo, gg in g.groupby("m2_lo") if len(g) else []:
                gg = gg.sort_values("phi_lo")
                ax.errorbar(
                    gg["phi_mean"],
                    gg["ratio"],
                    yerr=[gg["ratio"] - gg["ratio_lo"], gg["ratio_hi"] - gg["ratio"]],
                    marker="o",
                    ms=3,
                    capsize=2,
                    label=f"{short[kind]} {lo:g}–{gg['m2_hi'].iloc[0]:g}",
                )
            ax.set_xlabel(r"$\bar\phi$")
            ax.set_ylabel(f"correction at fixed {short[kind]} (95 %)")
            ax.set_ylim(0, 1.3)
            ax.grid(alpha=0.3)
            if len(g):
                ax.legend(fontsize=7)
    fig.suptitle(f"{cfg['scene']}: two-marker correction, {method}, reliable bins")
    fig.tight_layout()
    with atomic.output(out_png) as tmp:
        fig.savefig(tmp, format="png", dpi=100)
    plt.close(fig)
