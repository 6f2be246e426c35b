"""Beyond the paper, on a scene's snapshots: the two-marker correction C(phi_f, |w~_z|/v_t)
(:mod:`coarsedrag.twomarker`) and the a-priori dynamic kappa (:mod:`coarsedrag.dynamic`),
both Eulerian, beside the kappa the analysis fitted.

``run`` writes to ``results/<scene>/beyond/``: ``two_marker.csv`` (the 2-D bins with the
project's intervals), ``two_marker.png`` (heat map and fixed-slip curves per width),
``dynamic_kappa.csv`` (K_dynamic and K_true per snapshot and width) and ``beyond.json`` (the
share of the one-marker scatter the slip explains, K per width as mean and snapshot spread,
the fitted kappa for reference, what each number means).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import atomic, binning, coarsening, config, dynamic, fitting, snapshot, stages, twomarker

FILES = ("beyond.json", "two_marker.csv", "two_marker.png", "dynamic_kappa.csv")


def _per_case(
    paths: Sequence[Path], case: config.Case, cfg: Mapping[str, Any], test_extra: int
) -> tuple[list[pd.DataFrame], list[dict[str, Any]]]:
    ana = cfg["analysis"]
    edges = binning.bin_edges(ana["phi_bin_width"], ana["phi_bin_max"])
    widths = [w for w in ana["filter_cells"] if w > 1]
    tables, rows = [], []
    for path in paths:
        snap = snapshot.read(path)
        state = coarsening.grid_state(snap)
        h = float(snap.spacing[0])
        cell_dp = h / snap.d_p
        per = []
        for w in widths:
            samples = coarsening.eulerian(snap, w, state=state)
            per.append(twomarker.joint_table(samples, edges, case.v_t, cell_dp))
            t = w + test_extra
            if t > min(snap.shape):
                continue
            f_d, f_t, _ = dynamic.igci_levels(w * h, t * h, case.v_t, case.material.gravity)
            phi_bar, ug, us = dynamic.level_fields(state.phi, state.u_g, state.u_s, w)
            dyn = dynamic.germano(phi_bar, ug, us, t, f_d, f_t, phi_max=ana["phi_max"])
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
                }
            )
        if per:
            tables.append(pd.concat(per, ignore_index=True))
    return tables, rows


def run(
    snapshots: Mapping[str, Sequence[Path]],
    cfg: Mapping[str, Any],
    summary_path: Path,
    outdir: Path,
    *,
    test_extra: int = 2,
    n_boot: int = 200,
) -> dict[str, Any]:
    """Both analyses on the snapshots of every case; writes ``FILES`` to ``outdir``."""
    outdir = Path(outdir)
    summary = json.loads(Path(summary_path).read_text())
    ana = cfg["analysis"]
    form = stages.primary_form(cfg)
    corr_all, ex_all, dyn_rows = [], [], []
    for name, paths in sorted(snapshots.items()):
        case = config.case_by_name(cfg, name)
        tables, rows = _per_case([Path(p) for p in sorted(paths)], case, cfg, test_extra)
        dyn_rows += rows
        if not tables:
            continue
        st = fitting.stack({name: tables}, keys=binning.KEYS2)
        corr, _ = fitting.correction_table(st, n_boot=n_boot, min_count=ana["min_bin_count"])
        corr.insert(0, "Fr_p", case.froude)
        corr.insert(0, "case", name)
        corr_all.append(corr)
        ex = twomarker.explained(twomarker.combine(tables))
        ex_all.append(ex.assign(case=name, Fr_p=case.froude))
    corr = pd.concat(corr_all, ignore_index=True) if corr_all else pd.DataFrame()
    ex = pd.concat(ex_all, ignore_index=True) if ex_all else pd.DataFrame()
    dyn = pd.DataFrame(dyn_rows)
    outdir.mkdir(parents=True, exist_ok=True)
    with atomic.output(outdir / "two_marker.csv") as tmp:
        corr.to_csv(tmp, index=False)
    with atomic.output(outdir / "dynamic_kappa.csv") as tmp:
        dyn.to_csv(tmp, index=False)
    _figure(corr, form, cfg, outdir / "two_marker.png")
    kap = pd.DataFrame(summary.get("kappa", []))
    if len(kap):
        divided = bool(kap["baseline_divided"].any())
        kap = kap[
            (kap["method"] == "eulerian")
            & (kap["form"] == form)
            & (kap["n_p"] == 1)
            & (kap["baseline_divided"] == divided)
        ]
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
                }
            )
    out = {
        "scene": summary.get("scene"),
        "form": form,
        "two_marker": {
            "marker": "|w~_z| / v_t (v_t = tau_p g), Eulerian, bins "
            + ", ".join(f"{v:g}" for v in twomarker.SLIP_EDGES),
            "explained_means": (
                "1 - R_2D / R_1D, R the residual sum (F - H M)^2 of the force-ratio estimator "
                "within the bins: the share of the one-marker scatter the slip accounts for"
            ),
            "explained": stages._records(ex[ex["form"] == form]) if len(ex) else [],
        },
        "dynamic_kappa": {
            "what": (
                "Parmentier's Germano-type K from the Delta-level fields, test filter Delta + "
                f"{test_extra} cells, model H = K h(phi) f(Delta) with Igci & Sundaresan's f; "
                "K_true: the K the fine data's drift flux implies at Delta with the same model"
            ),
            "per_width": dyn_summary,
            "fitted_kappa": stages._records(kap) if len(kap) else [],
        },
    }
    atomic.write_json(outdir / "beyond.json", out)
    return out


def _figure(corr: pd.DataFrame, form: str, cfg: Mapping[str, Any], out_png: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    widths = [w for w in cfg["analysis"]["filter_cells"] if w > 1] or [1]
    cell_dp = float(cfg["domain"]["cell_dp"])
    step = float(cfg["analysis"]["phi_bin_width"])
    sel = corr[(corr["form"] == form) & corr["reliable"]] if len(corr) else corr
    fig, axes = plt.subplots(2, len(widths), figsize=(4.3 * len(widths), 7.6), squeeze=False)
    for k, w in enumerate(widths):
        g = sel[sel["filter_cells"] == w] if len(sel) else sel
        ax = axes[0, k]
        ax.set_title(f"Δf = {w * cell_dp:g} d_p (model {form})")
        ax.set_xlabel(r"$\bar\phi$")
        ax.set_ylabel(r"$|\tilde w_z|/v_t$ (bin)")
        if len(g):
            piv = g.pivot_table(index="m2_lo", columns="phi_lo", values="ratio")
            xs = np.append(piv.columns.to_numpy(float), float(piv.columns.max()) + step)
            im = ax.pcolormesh(
                xs, np.arange(len(piv.index) + 1), piv.to_numpy(), vmin=0, vmax=1.2, cmap="viridis"
            )
            ax.set_yticks(np.arange(len(piv.index)) + 0.5)
            tops = g.groupby("m2_lo")["m2_hi"].first()
            ax.set_yticklabels([f"{v:g}–{tops[v]:g}" for v in piv.index])
            fig.colorbar(im, ax=ax, label="correction (force ratio) = 1 - H")
        else:
            ax.text(0.5, 0.5, "no reliable bin", ha="center", transform=ax.transAxes)
        ax = axes[1, k]
        for lo, gg in g.groupby("m2_lo") if len(g) else []:
            gg = gg.sort_values("phi_lo")
            ax.errorbar(
                gg["phi_mean"],
                gg["ratio"],
                yerr=[gg["ratio"] - gg["ratio_lo"], gg["ratio_hi"] - gg["ratio"]],
                marker="o",
                ms=3,
                capsize=2,
                label=f"slip {lo:g}–{gg['m2_hi'].iloc[0]:g} v_t",
            )
        ax.set_xlabel(r"$\bar\phi$")
        ax.set_ylabel("correction at fixed slip (95 %)")
        ax.set_ylim(0, 1.3)
        ax.grid(alpha=0.3)
        if len(g):
            ax.legend(fontsize=7)
    fig.suptitle(f"{cfg['scene']}: two-marker correction, Eulerian, reliable bins")
    fig.tight_layout()
    with atomic.output(out_png) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    plt.close(fig)
