"""The two-marker correction H(phi_f, |w~_z|/v_t) on a scene's snapshots (Eulerian), with
the project's intervals (snapshot bootstrap, inflated for the time correlation), a heat map
and curves at fixed slip per filter width, and the share of the one-marker scatter the slip
explains. Writes ``<out>/<scene>_two_marker.csv`` and ``.png``; prints the numbers.

    .venv/bin/python bench/two_marker.py results/clusters [--out bench/figures]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from coarsedrag import binning, coarsening, config, fitting, snapshot, stages, twomarker  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("--out", type=Path, default=Path("bench/figures"))
    args = ap.parse_args()
    res = args.results
    summary = json.loads((res / "summary.json").read_text())
    cfg = config.validate(config.load(summary["scene"]))
    form = stages.primary_form(cfg)
    ana = cfg["analysis"]
    edges = binning.bin_edges(ana["phi_bin_width"], ana["phi_bin_max"])
    widths = [w for w in ana["filter_cells"] if w > 1]
    frames, explained = [], []
    for case in config.cases(cfg):
        per_snap = []
        for path in sorted((res / "snapshots" / case.name).glob("[0-9]*.h5")):
            snap = snapshot.read(path)
            state = coarsening.grid_state(snap)
            cell_dp = float(snap.spacing[0] / snap.d_p)
            tables = [
                twomarker.joint_table(
                    coarsening.eulerian(snap, w, state=state), edges, case.v_t, cell_dp
                )
                for w in widths
            ]
            per_snap.append(pd.concat(tables, ignore_index=True))
        st = fitting.stack({case.name: per_snap}, keys=binning.KEYS2)
        corr, _ = fitting.correction_table(st, n_boot=200, min_count=ana["min_bin_count"])
        corr.insert(0, "Fr_p", case.froude)
        corr.insert(0, "case", case.name)
        frames.append(corr)
        ex = twomarker.explained(twomarker.combine(per_snap))
        explained.append(ex.assign(case=case.name, Fr_p=case.froude))
    corr = pd.concat(frames, ignore_index=True)
    ex = pd.concat(explained, ignore_index=True)
    args.out.mkdir(parents=True, exist_ok=True)
    scene = summary["scene"]
    corr.to_csv(args.out / f"{scene}_two_marker.csv", index=False)
    sel = corr[(corr["form"] == form) & corr["reliable"]]
    fig, axes = plt.subplots(2, len(widths), figsize=(4.2 * len(widths), 7.5), squeeze=False)
    for k, w in enumerate(widths):
        g = sel[sel["filter_cells"] == w]
        ax = axes[0, k]
        piv = g.pivot_table(index="m2_lo", columns="phi_lo", values="ratio")
        if len(piv):
            im = ax.pcolormesh(
                np.append(piv.columns.to_numpy(), piv.columns.max() + ana["phi_bin_width"]),
                np.arange(len(piv.index) + 1),
                piv.to_numpy(),
                vmin=0,
                vmax=1.2,
                cmap="viridis",
            )
            ax.set_yticks(np.arange(len(piv.index)) + 0.5)
            ax.set_yticklabels([f"{v:g}" for v in piv.index])
            fig.colorbar(im, ax=ax, label="H (force ratio)")
        ax.set_title(f"Δf = {w * cell_dp:g} d_p, model {form}")
        ax.set_xlabel(r"$\bar\phi$")
        ax.set_ylabel(r"$|\tilde w_z|/v_t$ (bin lower edge)")
        ax = axes[1, k]
        for lo, gg in g.groupby("m2_lo"):
            gg = gg.sort_values("phi_lo")
            ax.errorbar(
                gg["phi_mean"],
                gg["ratio"],
                yerr=[gg["ratio"] - gg["ratio_lo"], gg["ratio_hi"] - gg["ratio"]],
                marker="o",
                ms=3,
                capsize=2,
                label=f"slip ≥ {lo:g} v_t",
            )
        ax.set_xlabel(r"$\bar\phi$")
        ax.set_ylabel("H at fixed slip (95 %)")
        ax.set_ylim(0, 1.3)
        ax.grid(alpha=0.3)
        if len(g):
            ax.legend(fontsize=7)
    fig.suptitle(f"{scene}: two-marker correction (Eulerian, reliable bins only)")
    fig.tight_layout()
    fig.savefig(args.out / f"{scene}_two_marker.png", dpi=110)
    print(f"scene {scene}, form {form}; share of the one-marker scatter the slip explains:")
    for _, r in ex[(ex["form"] == form)].iterrows():
        print(f"  {r['case']} Fr_p {r['Fr_p']:.1f}, Delta_f = {r['filter_dp']:g} d_p: "
              f"{r['explained']:.1%}")  # fmt: skip
    for w in widths:
        g = sel[(sel["filter_cells"] == w) & (sel["phi_lo"] <= 0.1) & (sel["phi_hi"] > 0.1)]
        cells = zip(g["m2_lo"], g["m2_hi"], g["ratio"], g["ratio_lo"], g["ratio_hi"], strict=True)
        text = ", ".join(
            f"slip {a:g}-{b:g}: {r:.3f} [{lo:.3f}, {hi:.3f}]" for a, b, r, lo, hi in cells
        )
        print(f"  phi_f ~ 0.1, {w * cell_dp:g} d_p: {text}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
