"""The paper's figures in one consistent style: PNG for the report, PDF for papers, and a CSV
of exactly what each figure draws. Unreliable bins (too few samples, or a value its interval
does not pin down) are hollow grey, never solid; error bars are the analysis' 95 % intervals."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from . import correlations, fitting  # noqa: E402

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
# the y label of the correction figures, by the analysis' estimator (fitting.ESTIMATORS)
YLABELS = {
    "force_ratio": r"$\Sigma F_z \,/\, \Sigma \beta_{WY}(\bar\phi, \tilde w)\, \tilde w_z$",
    "coefficient_ratio": (
        r"$\langle\bar\beta_z\rangle / \langle\beta_{WY}(\bar\phi, \tilde w)\rangle$"
    ),
    "mean_ratio": r"$\langle \bar\beta_z / \beta_{WY}(\bar\phi, \tilde w) \rangle$",
}


def _ylabel(table: pd.DataFrame) -> str:
    est = table["estimator"].iloc[0] if "estimator" in table and len(table) else "force_ratio"
    return YLABELS.get(str(est), YLABELS["force_ratio"])


PHI_LABEL = r"filtered solid fraction $\bar\phi$"
GREY = "0.6"


def _save(fig, out_png: Path, plotted: pd.DataFrame) -> pd.DataFrame:
    from .atomic import output

    out_png = Path(out_png)
    fig.tight_layout()
    # the data first, the PNG (the declared output) last: a PNG on disk means all three exist
    with output(out_png.with_suffix(".csv")) as tmp:
        plotted.reset_index(drop=True).to_csv(tmp, index=False)
    with output(out_png.with_suffix(".pdf")) as tmp:
        fig.savefig(tmp, format="pdf")
    with output(out_png) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return plotted


def _ylim(ax, values: np.ndarray) -> None:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    top = max(1.1, float(v.max()) + 0.05) if v.size else 1.1
    bottom = min(0.0, float(v.min()) - 0.05) if v.size else 0.0
    ax.set_ylim(bottom, top)


def _points(ax, g: pd.DataFrame, x: str, color, label: str, style: str = "o-") -> None:
    """Reliable bins solid with error bars (when the table has them), the rest hollow grey."""
    good, bad = g[g["reliable"].astype(bool)], g[~g["reliable"].astype(bool)]
    if "ratio_lo" in g:
        err = np.vstack([good["ratio"] - good["ratio_lo"], good["ratio_hi"] - good["ratio"]])
        ax.errorbar(
            good[x],
            good["ratio"],
            yerr=np.clip(err, 0, None),
            fmt=style,
            ms=3,
            color=color,
            capsize=2,
            lw=1,
            label=label,
        )
    else:
        ax.plot(good[x], good["ratio"], style, ms=3, color=color, label=label)
    ax.plot(bad[x], bad["ratio"], "o", mfc="none", ms=3, color=GREY)


def _intercepts(ax, g: pd.DataFrame, fmt: str, color, label: str, ms: float = 4) -> None:
    """Delta_f -> infinity values: reliable bins with their intervals, the rest hollow grey."""
    good, bad = g[g["reliable"].astype(bool)], g[~g["reliable"].astype(bool)]
    err = np.vstack(
        [good["intercept"] - good["intercept_lo"], good["intercept_hi"] - good["intercept"]]
    )
    ax.errorbar(
        good["phi_mean"],
        good["intercept"],
        yerr=np.clip(err, 0, None),
        fmt=fmt,
        color=color,
        ms=ms,
        capsize=2,
        label=label,
    )
    ax.plot(bad["phi_mean"], bad["intercept"], fmt, mfc="none", color=GREY, ms=ms)


def _finish_limits(fig, ax, title: str, rows: list, out_png: Path) -> pd.DataFrame:
    """Axes, legend and files of the Delta_f -> infinity figures (Figs. 8 and 9)."""
    ax.set_xlim(0.0, 0.6)
    ax.set_ylim(0.0, 1.1)
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(r"$\Delta_f \to \infty$ correction")
    ax.set_title(title, fontsize=9)
    if ax.get_legend_handles_labels()[0]:  # none where no bin has enough data (extremes)
        # below the axes: inside, "best" put it over the dilute bins' intercepts
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=7)
    else:
        ax.text(0.5, 0.5, "no bin with enough data", ha="center", transform=ax.transAxes)
    return _save(fig, out_png, pd.concat(rows) if rows else pd.DataFrame())


def _grey_handle(handles: list, labels: list) -> None:
    handles.append(plt.Line2D([], [], ls="", marker="o", mfc="none", color=GREY))
    labels.append("unreliable (too few samples, or undetermined)")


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
    """Correction against phi_f, one curve per filter width (Figs. 3 and 4). When v_t and d_p
    are given, the published corrections at the same widths, each with u_t = v_t: Igci &
    Sundaresan (2011a) dotted, Radl & Sundaresan (2014) dashed, Schneiderbauer & Pirker
    (2014) at unit slip dash-dotted, the last only at widths with Delta* = Delta g/v_t^2 >=
    correlations.SP_MIN_DELTA_STAR (the legend says so where no width reaches it)."""
    sel = table[(table["method"] == method) & (table["direction"] == direction)]
    sel = sel[sel["n_used"] > 0].sort_values(["filter_cells", "phi_lo"])
    curves = v_t is not None and d_p is not None
    sp_drawn = False
    with plt.rc_context(STYLE):
        # taller with the correlations: their legend sits below the axes
        fig, ax = plt.subplots(figsize=(5.0, 4.6) if curves else None)
        widths = sorted(sel["filter_dp"].unique())
        colors = plt.cm.viridis(np.linspace(0.0, 0.85, max(1, len(widths))))
        for color, width in zip(colors, widths, strict=False):
            _points(
                ax,
                sel[sel["filter_dp"] == width],
                "phi_mean",
                color,
                rf"$\Delta_f/d_p$ = {width:g}",
            )
            if curves:
                phi = np.linspace(0.0, 0.6, 301)
                delta = width * d_p
                ax.plot(
                    phi,
                    correlations.igci_correction(phi, delta, v_t, gravity),
                    ":",
                    color=color,
                    lw=1,
                )
                # NaN outside each fit's range: matplotlib leaves those stretches blank
                rs = correlations.radl_sundaresan_correction(phi, delta, v_t, gravity, d_p)
                ax.plot(phi, rs, "--", color=color, lw=0.9)
                sp = correlations.schneiderbauer_pirker_correction(phi, delta, v_t, gravity)
                if np.isfinite(sp).any():
                    ax.plot(phi, sp, "-.", color=color, lw=0.9)
                    sp_drawn = True
        ax.set_xlim(0.0, 0.6)
        _ylim(ax, sel["ratio"])
        ax.set_xlabel(PHI_LABEL)
        ax.set_ylabel(_ylabel(table))
        ax.set_title(title or METHOD_TITLES.get(method, method), fontsize=9)
        handles, labels = ax.get_legend_handles_labels()
        _grey_handle(handles, labels)
        data_legend = ax.legend(handles, labels, loc="best", ncol=2 if len(widths) > 4 else 1)
        if curves:
            # the correlations' line styles in a second legend below the axes, off the data
            styles = [
                (":", 1.0, "Igci & Sundaresan (2011)"),
                ("--", 0.9, "Radl & Sundaresan 2014 (CFDEM-PFM code)"),
            ]
            if sp_drawn:
                styles.append(
                    (
                        "-.",
                        0.9,
                        "Schneiderbauer & Pirker 2014, slip 1 (filteredTFM code; "
                        rf"$\Delta^*$ ≥ {correlations.SP_MIN_DELTA_STAR:g} only)",
                    )
                )
            elif widths:
                top = float(
                    correlations.schneiderbauer_pirker_delta_star(max(widths) * d_p, v_t, gravity)
                )
                styles.append(
                    (
                        "",
                        0.9,
                        "Schneiderbauer & Pirker 2014: not drawn,\n"
                        rf"$\Delta^* = \Delta_f g / v_t^2$ ≤ {top:.2g} here "
                        rf"(valid from {correlations.SP_MIN_DELTA_STAR:g})",
                    )
                )
            ax.add_artist(data_legend)
            ax.legend(
                [plt.Line2D([], [], ls=ls, lw=lw, color="k") for ls, lw, _ in styles],
                [label for _, _, label in styles],
                loc="upper center",
                bbox_to_anchor=(0.5, -0.16),
                frameon=False,
                fontsize=7.5,
                handlelength=3.0,
                borderaxespad=0.0,
            )
        cols = [
            c
            for c in (
                "method",
                "direction",
                "filter_dp",
                "phi_lo",
                "phi_hi",
                "phi_mean",
                "n_used",
                "ratio",
                "ratio_lo",
                "ratio_hi",
                "force_ratio",
                "reliable",
            )
            if c in sel
        ]
        return _save(fig, out_png, sel[cols])


def parcel_vs_phi(
    table: pd.DataFrame,
    filter_cells: int | Sequence[int],
    out_png: Path,
    *,
    direction: str = "z",
    title: str | None = None,
) -> pd.DataFrame:
    """Parcel corrections for every n_p with the Eulerian curve, one panel per width (Fig. 5)."""
    widths = [filter_cells] if isinstance(filter_cells, int | np.integer) else list(filter_cells)
    plotted = []
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(widths), figsize=(5.0 * len(widths), 3.8), squeeze=False)
        for ax, w in zip(axes[0], widths, strict=False):
            sel = table[(table["direction"] == direction) & (table["filter_cells"] == w)]
            sel = sel[sel["n_used"] > 0].sort_values(["method", "n_p", "phi_lo"])
            parcels = sel[sel["method"] == "parcel"]
            sizes = sorted(parcels["n_p"].unique())
            colors = plt.cm.plasma(np.linspace(0.0, 0.8, max(1, len(sizes))))
            for color, n_p in zip(colors, sizes, strict=False):
                _points(ax, parcels[parcels["n_p"] == n_p], "phi_mean", color, f"$n_p$ = {n_p}")
            eul = sel[sel["method"] == "eulerian"]
            _points(ax, eul, "phi_mean", "k", "Eulerian", style="s--")
            ax.set_xlim(0.0, 0.6)
            _ylim(ax, sel["ratio"])
            ax.set_xlabel(PHI_LABEL)
            ax.set_ylabel(_ylabel(table))
            width_dp = sel["filter_dp"].iloc[0] if len(sel) else w
            ax.set_title(rf"$\Delta_f/d_p$ = {width_dp:g}", fontsize=9)
            handles, labels = ax.get_legend_handles_labels()
            _grey_handle(handles, labels)
            ax.legend(handles, labels, loc="best")
            plotted.append(sel)
        if title:
            fig.suptitle(title, fontsize=9)
        both = pd.concat(plotted) if plotted else pd.DataFrame()
        cols = [
            c
            for c in (
                "method",
                "direction",
                "filter_dp",
                "n_p",
                "phi_lo",
                "phi_hi",
                "phi_mean",
                "n_used",
                "ratio",
                "ratio_lo",
                "ratio_hi",
                "reliable",
            )
            if c in both
        ]
        return _save(fig, out_png, both[cols] if len(both) else both)


def correction_vs_width(
    corr: pd.DataFrame,
    ext: pd.DataFrame,
    out_png: Path,
    *,
    phis: Sequence[float] = (0.05, 0.1, 0.3),
    method: str = "eulerian",
    direction: str = "z",
    title: str = "",
) -> pd.DataFrame:
    """Correction against 1/(Delta_f/d_p - 3) in the bins holding ``phis``, with the line
    through the three largest widths and its intercept (Fig. 7)."""
    sel = corr[(corr["method"] == method) & (corr["direction"] == direction)]
    ex = ext[(ext["method"] == method) & (ext["direction"] == direction)]
    rows = []
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        colors = plt.cm.cividis(np.linspace(0.0, 0.8, len(phis)))
        for color, phi in zip(colors, phis, strict=False):
            g = sel[(sel["phi_lo"] <= phi) & (phi < sel["phi_hi"]) & (sel["n_used"] > 0)]
            g = fitting.coarsening(g)
            if g.empty:
                continue
            g = g.sort_values("filter_dp").assign(inverse_width=lambda d: 1 / (d["filter_dp"] - 3))
            _points(ax, g, "inverse_width", color, rf"$\bar\phi$ = {phi:g}", style="o")
            e = ex[(ex["phi_lo"] <= phi) & (phi < ex["phi_hi"])]
            if len(e) and np.isfinite(e["intercept"].iloc[0]):
                xs = np.linspace(0.0, g["inverse_width"].max(), 20)
                ax.plot(
                    xs, e["intercept"].iloc[0] + e["slope"].iloc[0] * xs, "-", color=color, lw=1
                )
                ax.errorbar(
                    [0.0],
                    e["intercept"].iloc[0],
                    yerr=[
                        [e["intercept"].iloc[0] - e["intercept_lo"].iloc[0]],
                        [e["intercept_hi"].iloc[0] - e["intercept"].iloc[0]],
                    ],
                    fmt="D",
                    color=color,
                    ms=4,
                    capsize=2,
                )
            rows.append(g.assign(phi_target=phi))
        ax.set_xlim(left=0.0)
        plotted = pd.concat(rows) if rows else pd.DataFrame(columns=["ratio"])
        _ylim(ax, plotted["ratio"])
        ax.set_xlabel(r"$1 / (\Delta_f/d_p - 3)$")
        ax.set_ylabel(_ylabel(corr))
        ax.set_title(
            f"{METHOD_TITLES[method]}: extrapolation to " r"$\Delta_f \to \infty$" "\n" + title,
            fontsize=9,
        )
        handles, labels = ax.get_legend_handles_labels()
        handles.append(plt.Line2D([], [], ls="", marker="D", color="k"))
        labels.append(r"intercept ($\Delta_f \to \infty$)")
        _grey_handle(handles, labels)
        ax.legend(handles, labels, loc="best")
        return _save(fig, out_png, plotted)


def limit_vs_phi(
    ext: pd.DataFrame,
    kappa: pd.DataFrame,
    out_png: Path,
    *,
    phi_max: float = correlations.PHI_MAX_PARMENTIER,
    direction: str = "z",
    title: str = "",
) -> pd.DataFrame:
    """Delta_f -> infinity corrections (Eulerian and the largest parcels) with the fitted
    1 - kappa h, Parmentier's kappa = 3.1 and Igci & Sundaresan's limit 1 - h2D (Fig. 8)."""
    phi = np.linspace(0.0, 0.6, 300)
    sel = ext[ext["direction"] == direction]
    largest = (
        int(sel.loc[sel["method"] == "parcel", "n_p"].max())
        if (sel["method"] == "parcel").any()
        else None
    )
    series = [("eulerian", 1, "k", "o", "Eulerian")]
    if largest is not None:
        series.append(("parcel", largest, "C3", "^", f"parcels, $n_p$ = {largest}"))
    rows = []
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.0, 4.8))
        for method, n_p, color, marker, label in series:
            g = sel[(sel["method"] == method) & (sel["n_p"] == n_p)]
            g = g[np.isfinite(g["intercept"])].sort_values("phi_lo")
            _intercepts(ax, g, marker, color, label)
            k = kappa[(kappa["method"] == method) & (kappa["n_p"] == n_p)] if len(kappa) else kappa
            if len(k):
                kv, klo, khi = (float(k[c].iloc[0]) for c in ("kappa", "kappa_lo", "kappa_hi"))
                ax.plot(
                    phi,
                    correlations.parmentier_correction(phi, kv, phi_max),
                    "-",
                    color=color,
                    lw=1,
                    label=rf"fit: $\kappa$ = {kv:.2f} "
                    + (
                        f"[{klo:.2f}, {khi:.2f}]"
                        if np.isfinite(klo) and np.isfinite(khi)
                        else "(no interval)"
                    ),
                )
            rows.append(g)
        ax.plot(
            phi,
            correlations.parmentier_correction(phi, 3.1, phi_max),
            "--",
            color="C0",
            label=r"Parmentier et al. (2012), $\kappa$ = 3.1",
        )
        ax.plot(
            phi,
            1 - correlations.igci_h2d(phi),
            ":",
            color="C2",
            label=r"Igci & Sundaresan (2011), $\Delta_f \to \infty$",
        )
        if not any(len(g) for g in rows):
            ax.text(
                0.5,
                0.52,
                "no reliable bin at the three largest widths:\n"
                "too few independent filter volumes (a small box, few snapshots)",
                ha="center",
                fontsize=8,
                transform=ax.transAxes,
            )
        return _finish_limits(fig, ax, title, rows, out_png)


def limits_by_froude(
    ext: pd.DataFrame,
    kappa: pd.DataFrame,
    out_png: Path,
    *,
    phi_max: float = correlations.PHI_MAX_PARMENTIER,
    method: str = "eulerian",
    direction: str = "z",
    subtitle: str = "",
) -> pd.DataFrame:
    """Delta_f -> infinity limits for every Froude number with kappa per Fr_p (Fig. 9)."""
    phi = np.linspace(0.0, 0.6, 300)
    sel = ext[(ext["method"] == method) & (ext["direction"] == direction) & (ext["n_p"] == 1)]
    rows = []
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.0, 4.8))
        frs = sorted(sel["Fr_p"].unique())
        colors = plt.cm.viridis(np.linspace(0.0, 0.85, max(1, len(frs))))
        for color, fr in zip(colors, frs, strict=False):
            g = sel[(sel["Fr_p"] == fr) & np.isfinite(sel["intercept"])].sort_values("phi_lo")
            _intercepts(ax, g, "o", color, f"Fr$_p$ = {fr:.1f}", ms=3)
            k = (
                kappa[(kappa["Fr_p"] == fr) & (kappa["method"] == method) & (kappa["n_p"] == 1)]
                if len(kappa)
                else kappa
            )
            if len(k):
                kv = float(k["kappa"].iloc[0])
                ax.plot(
                    phi,
                    correlations.parmentier_correction(phi, kv, phi_max),
                    "-",
                    color=color,
                    lw=1,
                    label=rf"$\kappa$ = {kv:.2f}",
                )
            rows.append(g)
        title = f"{METHOD_TITLES[method]}: limits per Froude number"
        return _finish_limits(fig, ax, title + (f"\n{subtitle}" if subtitle else ""), rows, out_png)


def checks_figure(
    times,
    slip,
    ratio,
    tau_p: float,
    out_png: Path,
    *,
    title: str = "",
    momentum=None,
    heterogeneity=None,
) -> Path:
    """Mean slip and drag / buoyant weight against t / tau_p (the per-case checks), where the
    run kept it the mixture momentum in units of (solids' buoyant weight x tau_p) (a flat
    line is a balanced drive, a slope of 1 an imbalance as large as that weight) and, given
    ``heterogeneity`` (structure.heterogeneity per snapshot), the std of phi at the grid and
    after box filters over its Poisson value (1: a random suspension; saturated clusters:
    a plateau well above 1)."""
    t = np.asarray(times) / tau_p
    series = bool(momentum and momentum.get("measured"))
    het = bool(heterogeneity)
    rows = 2 + int(series) + int(het)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(5.0, 2.2 + 1.8 * (rows - 1)))
        a, b = axes[0], axes[1]
        if series and "slip_z" in momentum:
            a.plot(np.asarray(momentum["t"]) / tau_p, momentum["slip_z"], color="C0", lw=0.6,
                   alpha=0.6, label="every step")  # fmt: skip
            a.plot(t, slip, "o", ms=3, color="C0", label="snapshots")
            a.legend(fontsize=7, loc="best")
        else:
            a.plot(t, slip, "o-", ms=3)
        a.set_ylabel("mean slip $w_z$ [m/s]")
        import textwrap

        a.set_title("\n".join(textwrap.wrap(title, 70)), fontsize=8)
        b.plot(t, ratio, "s-", ms=3, color="C3")
        b.axhline(1.0, color="k", lw=0.8, ls="--")
        b.set_ylabel("drag / buoyant weight")
        axes[-1].set_xlabel(r"$t / \tau_p$")
        plotted = pd.DataFrame({"t_over_tau": t, "slip_z": slip, "drag_over_weight": ratio})
        if series:
            c = axes[2]
            ts = np.asarray(momentum["t"]) / tau_p
            c.plot(ts, np.asarray(momentum["p_over_weight"]) / tau_p, color="C2", lw=1.0)
            for k, e in enumerate(momentum.get("corrections", [])):
                c.axvline(e["time"] / tau_p, color="C1", lw=0.8, ls=":",
                          label="drive corrected" if k == 0 else None)  # fmt: skip
            window = momentum.get("window")
            if window:
                c.axvspan(window["t0"] / tau_p, window["t1"] / tau_p, color="0.9", zorder=0,
                          label=f"rate {100 * window['rate']:+.2f} % of W")  # fmt: skip
            c.set_ylabel(r"$\Delta P_{mix} / (W \tau_p)$")
            c.legend(fontsize=7, loc="best")
            series_table = pd.DataFrame(
                {"t_over_tau": ts, "mixture_momentum_over_W_tau": np.asarray(
                    momentum["p_over_weight"]) / tau_p}
            )  # fmt: skip
            plotted = pd.concat([plotted, series_table], ignore_index=True)
        if het:
            d = axes[-1]
            grid = [h["phi_std"] / h["phi_std_poisson"] for h in heterogeneity]
            d.plot(t, grid, "o-", ms=3, color="k", label="grid")
            plotted["std_over_poisson_grid"] = np.nan
            plotted.loc[: len(grid) - 1, "std_over_poisson_grid"] = grid
            widths = sorted({f["width"] for h in heterogeneity for f in h["filtered"]})
            for k, w in enumerate(widths):
                vals = [
                    next((f["ratio"] for f in h["filtered"] if f["width"] == w), np.nan)
                    for h in heterogeneity
                ]
                d.plot(t, vals, "o-", ms=3, color=f"C{k + 4}", label=f"filter {w} cells")
                plotted[f"std_over_poisson_w{w}"] = np.nan
                plotted.loc[: len(vals) - 1, f"std_over_poisson_w{w}"] = vals
            d.axhline(1.0, color="k", lw=0.8, ls="--")
            d.set_ylabel(r"std $\phi$ / Poisson")
            d.legend(fontsize=7, loc="best")
        _save(fig, out_png, plotted)
    return Path(out_png)
