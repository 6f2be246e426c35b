"""A self-contained HTML report: figures inline, correction tables, solver runs, provenance."""

from __future__ import annotations

import base64
import html
import json
import math
import platform
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import pandas as pd
import yaml


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for pkg in ("coarsedrag", "numpy", "scipy", "h5py", "pandas", "snakemake"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


CAPTIONS = {
    "eulerian": "Eulerian (filtered two-fluid) correction against filtered solid fraction, one "
    "curve per filter width (the paper's Fig. 3); dotted: Igci & Sundaresan (2011a).",
    "lagrangian": "Lagrangian correction with fluid coarsening (Eq. 15; the paper's Fig. 4).",
    "parcel": "Parcel corrections for each n_p with the Eulerian curve (Eq. 16; Fig. 5).",
    "width": "Correction against 1/(Delta_f/d_p - 3) and the line through the three largest "
    "widths; diamonds: the Delta_f -> infinity intercepts (Fig. 7).",
    "limit": "Delta_f -> infinity corrections with the fitted 1 - kappa h(phi), Parmentier et "
    "al.'s kappa = 3.1 and Igci & Sundaresan's limit (Fig. 8).",
    "limits": "Delta_f -> infinity limits for every Froude number, kappa fitted per Fr_p (Fig. 9).",
    "phi": "Solid fraction of the last snapshot, grey scale 0-0.64 (Fig. 2).",
    "checks": "Mean slip and total drag over buoyant weight against t/tau_p (1 at steady state).",
}


def _caption(path: Path) -> str:
    kind = Path(path).stem.rsplit("_", 1)[-1]
    return CAPTIONS.get(kind, Path(path).stem)


def write_html(
    out: Path,
    cfg: Mapping[str, Any],
    *,
    figures: Sequence[Path],
    analysis: Sequence[Path],
    summary: Path,
    runs: Sequence[Path],
    checks: Sequence[Path] = (),
    beyond: Path | None = None,
) -> Path:
    """Every figure with its caption, the kappa table, the corrections, runs and provenance."""
    tables = {Path(p).stem: pd.read_csv(p) for p in analysis if Path(p).stat().st_size > 1}
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        f"<title>coarsedrag: scene {html.escape(str(cfg['scene']))}</title>",
        "<style>body{font-family:sans-serif;max-width:64em;margin:2em auto}"
        "table{border-collapse:collapse;font-size:85%}td,th{border:1px solid #ccc;padding:2px 6px}"
        "img{max-width:100%}figcaption{font-size:90%;color:#333}</style></head><body>",
        f"<h1>coarsedrag report: scene <code>{html.escape(str(cfg['scene']))}</code></h1>",
        f"<p>Written {datetime.now(UTC):%Y-%m-%d %H:%M} UTC. Machine-readable results: "
        f"<code>{html.escape(str(summary))}</code>.</p>",
    ]
    info = json.loads(Path(summary).read_text()) if Path(summary).exists() else {}
    form = info.get("formulation", {})
    if form:
        parts.append("<h2>What the coefficients measure</h2><ul>")
        parts.append(f"<li>Resolved force: {html.escape(str(form.get('resolved', '')))}</li>")
        parts.append(
            f"<li>Fine solver's drag form: model {html.escape(str(form.get('solver_form')))}; "
            f"pressure-gradient terms: {html.escape(str(form.get('pressure_terms')))}</li>"
        )
        shown = html.escape(str(form.get("figures_form")))
        parts.append(
            f"<li>Figures normalise by Wen &amp; Yu model {shown}"
            "; the tables below and summary.json carry both forms (column <code>form</code>: "
            + "; ".join(f"{k}: {html.escape(v)}" for k, v in form.get("forms", {}).items())
            + ")</li>"
        )
        est = info.get("estimator", {})
        parts.append(
            f"<li>Bin value: <code>{html.escape(str(est.get('primary')))}</code> "
            + "; ".join(
                f"{html.escape(k)} = {html.escape(v)}" for k, v in est.items() if k != "primary"
            )
            + "</li>"
        )
        parts.append(f"<li>Intervals: {html.escape(str(info.get('interval', '')))}</li>")
        parts.append(f"<li>Reliability: {html.escape(str(info.get('reliability', '')))}</li>")
        base = info.get("baseline", {})
        parts.append(
            f"<li>Self-induced baseline: {html.escape(str(base.get('what', '')))}; "
            f"compared with the paper: {html.escape(str(base.get('compared_with_paper', '')))}"
            "</li></ul>"
        )
    from . import scene

    warned = scene.warnings(cfg)
    parts.append(f"<h2>Scene: purpose <code>{html.escape(str(cfg['purpose']))}</code></h2><ul>")
    parts += [f"<li>{html.escape(line)}</li>" for line in scene.physics_summary(cfg)]
    parts.append("</ul>")
    if warned:
        parts.append("<p><b>Warnings</b> (settings outside what the purpose needs):</p><ul>")
        parts += [f"<li>{html.escape(w)}</li>" for w in warned]
        parts.append("</ul>")
    base_table = tables.get("baseline")
    if base_table is not None and len(base_table):
        parts.append(
            "<h2>Self-induced-velocity baseline B(Delta_f)</h2><p>The correction of the early, "
            "still homogeneous snapshots: below 1 because each point particle's force goes "
            "into its own cell, where its gas velocity is sampled. Corrections divided by it "
            "are in <code>ratio_over_baseline</code>.</p>"
        )
        parts.append(base_table.to_html(index=False, float_format=lambda v: f"{v:.4g}"))
    parts.append("<h2>kappa of 1 - kappa h(phi)</h2>")
    parts += _unsteady_note(checks)
    kap = tables.get("kappa")
    if kap is not None and len(kap):
        parts.append(kap.to_html(index=False, float_format=lambda v: f"{v:.4g}"))
    else:
        parts.append("<p>No kappa: no bin had reliable values at the three largest widths.</p>")
    parts.append("<h2>Figures</h2>")
    for fig in figures:
        data = base64.b64encode(Path(fig).read_bytes()).decode()
        parts.append(
            f"<figure><img src='data:image/png;base64,{data}'>"
            f"<figcaption><b>{html.escape(Path(fig).stem)}</b>: "
            f"{html.escape(_caption(fig))}</figcaption></figure>"
        )
    if beyond is not None and Path(beyond).exists():
        parts += _beyond_section(Path(beyond), json.loads(Path(summary).read_text()))
    corr = tables.get("corrections")
    if corr is not None:
        parts.append("<h2>Corrections (populated bins)</h2>")
        cols = [
            "group",
            "method",
            "direction",
            "filter_dp",
            "n_p",
            "phi_lo",
            "phi_hi",
            "form",
            "n_used",
            "n_effective",
            "ratio",
            "ratio_lo",
            "ratio_hi",
            "force_ratio",
            "coefficient_ratio",
            "mean_ratio",
            "baseline",
            "ratio_over_baseline",
            "reliable",
        ]
        cols = [c for c in cols if c in corr]
        parts.append(
            "<p>The estimator's sensitivity: <code>force_ratio</code>, "
            "<code>coefficient_ratio</code> (the paper's) and <code>mean_ratio</code> (the "
            "authors' code) side by side; <code>ratio</code> with its interval is the primary "
            "one.</p>"
        )
        live = corr[corr["n_used"] > 0]
        parts.append(live[cols].to_html(index=False, float_format=lambda v: f"{v:.4g}"))
    parts.append("<h2>Per-case checks: steady state and momentum budget</h2><ul>")
    for path in checks:
        info = json.loads(Path(path).read_text())
        parts.append(
            f"<li><b>{html.escape(str(info['case']))}</b>: {html.escape(str(info['message']))}</li>"
        )
    parts.append("</ul>")
    parts.append("<h2>Solver runs</h2><ul>")
    for run in runs:
        info = json.loads(Path(run).read_text())
        parts.append(
            f"<li>{html.escape(str(info['case']))}: {len(info['written'])} written times "
            f"up to {info['end_time']:.5g} s</li>"
        )
    parts.append("</ul><h2>Provenance</h2><pre>")
    parts.append(
        html.escape(yaml.safe_dump({"versions": _versions(), "config": dict(cfg)}, sort_keys=False))
    )
    parts.append("</pre></body></html>")
    from .atomic import output

    with output(out) as tmp:
        tmp.write_text("\n".join(parts))
    return out


def _unsteady_note(checks: Sequence[Path]) -> list[str]:
    """A warning above the kappa table naming every case whose check found its slip still
    drifting over the snapshots: the intervals come from the correlation the window itself
    shows, and a fluctuation slower than the window is not in them."""
    drifting = []
    for path in checks:
        info = json.loads(Path(path).read_text())
        if not info.get("steady", True):
            drift = float(info.get("drift", math.nan))
            how = f"{100 * drift:.1f} %" if math.isfinite(drift) else "too few snapshots to tell"
            drifting.append(f"{info['case']} ({how})")
    if not drifting:
        return []
    return [
        "<p><b>Warning:</b> the slip of "
        + html.escape(", ".join(drifting))
        + " is not steady over the snapshots (the per-case check below). The intervals are "
        "statistical over this snapshot window only: a fluctuation about as slow as the "
        "window or slower is not in them, and a run of the same scene from another packing, "
        "or a later window of this run, may differ by more. A longer warm-up "
        "(schedule.warmup_tau) helps where the slip is still rising from the start; a "
        "longer snapshot window (schedule.snapshots) where it fluctuates slowly, or several "
        "runs from other packings (solver.seed). One run cannot tell the two apart; runs "
        "from other packings can, the mean over them at each time following the start-up "
        "alone (<code>coarsedrag startup RUNDIR...</code>).</p>"
    ]


def _beyond_section(path: Path, summary: Mapping[str, Any]) -> list[str]:
    """The two-marker corrections and the dynamic kappa (the summary's ``beyond``, else
    ``beyond.json``, and its figure)."""
    info = summary.get("beyond") or json.loads(path.read_text())
    out = ["<h2>Beyond the paper: a second marker and the dynamic kappa</h2>"]
    two = info.get("two_marker", {})
    markers = two.get("markers", {})
    names = "; ".join(f"{k}: {v.get('what', '')}" for k, v in markers.items())
    out.append(f"<p>Second markers: {html.escape(names)}. Explained: "
               f"{html.escape(str(two.get('explained_means', '')))}.</p>")  # fmt: skip
    ex = pd.DataFrame(two.get("explained", []))
    if len(ex) and "explained" in ex:
        if "marker" not in ex:
            ex["marker"] = "slip"
        piv = ex.pivot_table(
            index=["case", "method", "n_p", "filter_dp"], columns="marker", values="explained"
        )
        out.append(piv.to_html(float_format=lambda v: f"{v:.1%}"))
    png = path.parent / "two_marker.png"
    if png.exists():
        data = base64.b64encode(png.read_bytes()).decode()
        caption = (
            "correction(phi_f, second marker) = 1 - H: heat map and curves at a fixed marker "
            "bin, reliable bins, the first configured method (every method in two_marker.csv)"
        )
        out.append(f"<figure><img src='data:image/png;base64,{data}'>"
                   f"<figcaption>{caption}</figcaption></figure>")  # fmt: skip
    dyn = info.get("dynamic_kappa", {})
    out.append(f"<p>{html.escape(str(dyn.get('what', '')))}</p>")
    rows = dyn.get("per_width", [])
    if rows:
        frame = pd.DataFrame(rows)
        table = frame.drop(columns=["K_by_phi"], errors="ignore")
        out.append(table.to_html(index=False, float_format=lambda v: f"{v:.3g}"))
        by_phi = [
            {"case": r["case"], "filter_dp": r["filter_dp"],
             "phi": f"{b['phi_lo']:g}-{b['phi_hi']:g}", "K": b["K"]}
            for r in rows
            for b in r.get("K_by_phi", [])
        ]  # fmt: skip
        if by_phi:
            piv = pd.DataFrame(by_phi).pivot_table(
                index=["case", "filter_dp"], columns="phi", values="K"
            )
            out.append("<p>dynamic K per test-filtered phi bin (sum L M / sum M M):</p>")
            out.append(piv.to_html(float_format=lambda v: f"{v:.3g}"))
    fitted = dyn.get("fitted_kappa", [])
    if fitted:
        cols = ["group", "Fr_p", "baseline_divided", "kappa", "kappa_lo", "kappa_hi"]
        frame = pd.DataFrame(fitted)
        out.append("<p>kappa fitted to the full corrections (Delta_f -> infinity):</p>")
        out.append(frame[[c for c in cols if c in frame]].to_html(index=False,
                   float_format=lambda v: f"{v:.3g}"))  # fmt: skip
    return out
