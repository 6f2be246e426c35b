"""A self-contained HTML report: figures inline, correction tables, solver runs, provenance."""

from __future__ import annotations

import base64
import html
import json
import platform
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from . import binning


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for pkg in ("coarsedrag", "numpy", "scipy", "h5py", "pandas", "snakemake"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def write_html(
    out: Path,
    cfg: Mapping[str, Any],
    *,
    figures: Sequence[Path],
    tables: Sequence[Path],
    runs: Sequence[Path],
) -> Path:
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        f"<title>coarsedrag: scene {html.escape(str(cfg['scene']))}</title>",
        "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
        "table{border-collapse:collapse;font-size:85%}td,th{border:1px solid #ccc;padding:2px 6px}"
        "img{max-width:100%}</style></head><body>",
        f"<h1>coarsedrag report: scene <code>{html.escape(str(cfg['scene']))}</code></h1>",
        f"<p>Written {datetime.now(UTC):%Y-%m-%d %H:%M} UTC.</p>",
        "<h2>Figures</h2>",
    ]
    for fig in figures:
        data = base64.b64encode(Path(fig).read_bytes()).decode()
        parts.append(
            f"<figure><img src='data:image/png;base64,{data}'>"
            f"<figcaption>{html.escape(Path(fig).stem)}</figcaption></figure>"
        )
    parts.append("<h2>Corrections (ratio of bin means; force ratio)</h2>")
    for path in tables:
        corr = binning.corrections(pd.read_parquet(path), cfg["analysis"]["min_bin_count"])
        corr = corr[corr["count"] > 0]
        cols = [
            "method",
            "direction",
            "filter_dp",
            "phi_lo",
            "phi_hi",
            "count",
            "n_used",
            "ratio",
            "force_ratio",
            "reliable",
        ]
        parts.append(f"<h3>{html.escape(Path(path).stem)}</h3>")
        parts.append(corr[cols].to_html(index=False, float_format=lambda v: f"{v:.4g}"))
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
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(parts))
    return out
