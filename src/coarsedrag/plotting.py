"""Figures in one consistent style: PNG for the report, PDF for papers, CSV of what is drawn."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from . import correlations  # noqa: E402

STYLE = {
    "figure.figsize": (5.0, 3.8),
    "font.size": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8,
    "savefig.dpi": 150,
}
METHOD_TITLES = {
    "eulerian": "Eulerian (filtered TFM)",
    "lagrangian": "Lagrangian, fluid coarsening",
    "parcel": "Lagrangian, parcels",
}


def correction_vs_phi(
    table: pd.DataFrame,
    method: str,
    out_png: Path,
    *,
    direction: str = "z",
    v_t: float | None = None,
    d_p: float | None = None,
    gravity: float = 9.81,
    title: str | None = None,
) -> pd.DataFrame:
    """Normalised drag correction sum_num/sum_den against phi_f, one curve per width.

    Bins flagged unreliable are drawn as hollow grey markers. Writes ``out_png``,
    the PDF beside it and the CSV of the plotted points; returns that table.
    """
    sel = table[(table["method"] == method) & (table["direction"] == direction)]
    sel = sel[sel["n_used"] > 0].sort_values(["filter_cells", "phi_lo"])
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        widths = sorted(sel["filter_dp"].unique())
        colors = plt.cm.viridis(np.linspace(0.0, 0.85, max(1, len(widths))))
        for color, width in zip(colors, widths, strict=True):
            g = sel[sel["filter_dp"] == width]
            good = g[g["reliable"]]
            ax.plot(
                good["phi_mean"],
                good["ratio"],
                "o-",
                color=color,
                ms=3,
                label=rf"$\Delta_f/d_p$ = {width:g}",
            )
            bad = g[~g["reliable"]]
            ax.plot(bad["phi_mean"], bad["ratio"], "o", mfc="none", color="0.6", ms=3)
            if v_t is not None and d_p is not None:
                phi = np.linspace(0.0, 0.6, 200)
                ax.plot(
                    phi,
                    correlations.igci_correction(phi, width * d_p, v_t, gravity),
                    ":",
                    color=color,
                    lw=1,
                )
        ax.set_xlim(0.0, 0.6)
        finite = sel["ratio"].to_numpy(dtype=float)
        finite = finite[np.isfinite(finite)]
        top = max(1.1, float(finite.max()) + 0.05) if finite.size else 1.1
        bottom = min(0.0, float(finite.min()) - 0.05) if finite.size else 0.0
        ax.set_ylim(bottom, top)
        ax.set_xlabel(r"filtered solid fraction $\bar\phi$")
        ax.set_ylabel(r"$\langle\bar\beta_z\rangle / \langle\beta_{WY}(\bar\phi, \tilde w)\rangle$")
        ax.set_title(title or METHOD_TITLES.get(method, method), fontsize=9)
        handles, labels = ax.get_legend_handles_labels()
        if v_t is not None:
            handles.append(plt.Line2D([], [], ls=":", color="k"))
            labels.append("Igci & Sundaresan (2011)")
        handles.append(plt.Line2D([], [], ls="", marker="o", mfc="none", color="0.6"))
        labels.append("too few samples")
        ax.legend(handles, labels, loc="best")
        fig.tight_layout()
        out_png = Path(out_png)
        out_png.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out_png)
        fig.savefig(out_png.with_suffix(".pdf"))
        plt.close(fig)
    cols = [
        "method",
        "direction",
        "filter_dp",
        "phi_lo",
        "phi_hi",
        "phi_mean",
        "n_used",
        "ratio",
        "force_ratio",
        "reliable",
    ]
    plotted = sel[cols].reset_index(drop=True)
    plotted.to_csv(out_png.with_suffix(".csv"), index=False)
    return plotted


def parcel_vs_phi(
    table: pd.DataFrame,
    filter_cells: int,
    out_png: Path,
    *,
    direction: str = "z",
    title: str | None = None,
) -> pd.DataFrame:
    """Parcel corrections for every n_p at one filter width, with the Eulerian curve (Fig. 5)."""
    sel = table[(table["direction"] == direction) & (table["filter_cells"] == filter_cells)]
    sel = sel[sel["n_used"] > 0].sort_values(["method", "n_p", "phi_lo"])
    parcels = sel[sel["method"] == "parcel"]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        sizes = sorted(parcels["n_p"].unique())
        colors = plt.cm.plasma(np.linspace(0.0, 0.8, max(1, len(sizes))))
        for color, n_p in zip(colors, sizes, strict=True):
            g = parcels[parcels["n_p"] == n_p]
            good, bad = g[g["reliable"]], g[~g["reliable"]]
            ax.plot(
                good["phi_mean"], good["ratio"], "o-", ms=3, color=color, label=f"$n_p$ = {n_p}"
            )
            ax.plot(bad["phi_mean"], bad["ratio"], "o", mfc="none", ms=3, color="0.6")
        eul = sel[(sel["method"] == "eulerian") & sel["reliable"]]
        ax.plot(eul["phi_mean"], eul["ratio"], "ks--", ms=3, mfc="none", lw=1.2, label="Eulerian")
        ax.set_xlim(0.0, 0.6)
        finite = sel["ratio"].to_numpy(dtype=float)
        finite = finite[np.isfinite(finite)]
        ax.set_ylim(
            min(0.0, finite.min() - 0.05) if finite.size else 0.0,
            max(1.1, finite.max() + 0.05) if finite.size else 1.1,
        )
        ax.set_xlabel(r"filtered solid fraction $\bar\phi$")
        ax.set_ylabel(r"$\langle\bar\beta_z\rangle / \langle\beta_{WY}(\bar\phi, \tilde w)\rangle$")
        width_dp = sel["filter_dp"].iloc[0] if len(sel) else filter_cells
        ax.set_title(title or rf"Parcels at $\Delta_f/d_p$ = {width_dp:g}", fontsize=9)
        ax.legend(loc="best")
        fig.tight_layout()
        out_png = Path(out_png)
        out_png.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out_png)
        fig.savefig(out_png.with_suffix(".pdf"))
        plt.close(fig)
    cols = [
        "method",
        "direction",
        "filter_dp",
        "n_p",
        "phi_lo",
        "phi_hi",
        "phi_mean",
        "n_used",
        "ratio",
        "force_ratio",
        "reliable",
    ]
    plotted = sel[cols].reset_index(drop=True)
    plotted.to_csv(out_png.with_suffix(".csv"), index=False)
    return plotted
