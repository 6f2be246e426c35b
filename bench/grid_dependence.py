"""Grid control of the MP-PIC structures, from committed files: the `clusters-2l` and
`clusters-small` scenes (cells of 3 d_p) beside the same cases on coarser and finer grids
(bench/grid-2l-c*.yaml, bench/grid-small-c*.yaml overlays: nothing else changed but filters
that fit the box), each run through the whole workflow. The issue's test: are the
structures set by the physics (their size in d_p stays when the cell changes) or by the grid
(their size in cells stays)? Per run: the cell, cells across, particles per cell, the
heterogeneity over its snapshots (std of phi over the Poisson value at the grid and after the
case check's 3-, 5-, 7-cell filters, with the widths in d_p), the noise-removed structure
lengths in cells and in d_p, the domain-mean slip over Wen & Yu, and the Eulerian and
Lagrangian corrections (model B) in the phi_f bin holding <phi> = 0.1 at every width. Then,
against its scene's 3 d_p grid, the exponent p of structure size (in d_p) ~ cell^p: 0 for a
size the physics sets, 1 for one the grid sets.

    .venv/bin/python bench/grid_dependence.py [--figures bench/figures] [PREFIX ...]

PREFIX defaults to each scene and its committed ``<scene>-c*`` runs. No solver runs.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import pandas as pd

from coarsedrag import config, physics

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the bench scripts beside this one
import psolid_controls  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE = "d50_phi0.100"
#: scene -> the name its grid overlays start with (bench/<overlay>-c<cell>.yaml)
BASES = {"clusters-2l": "grid-2l", "clusters-small": "grid-small"}


def span(values: list[float]) -> str:
    return f"{min(values):.2f}-{max(values):.2f}"


def mean(values: list[float]) -> float:
    return sum(values) / len(values)


def base_of(prefix: str) -> str:
    """The scene a committed run belongs to (the longest scene name it starts with)."""
    found = [b for b in BASES if prefix == b or prefix.startswith(b + "-c")]
    if not found:
        raise SystemExit(f"{prefix}: not one of {', '.join(BASES)} or their -c<cell> runs")
    return max(found, key=len)


def scene_config(prefix: str) -> dict:
    """The validated configuration of a committed run: the scene, or the scene with the
    bench/<overlay>-<suffix>.yaml overlay its name carries."""
    base = base_of(prefix)
    cfg = config.load(base)
    if prefix != base:
        overlay = ROOT / "bench" / f"{BASES[base]}-{prefix.removeprefix(base + '-')}.yaml"
        cfg = config.merge(cfg, config.load_yaml(overlay))
    return config.validate(cfg)


def describe(figures: Path, prefix: str) -> dict[str, float]:
    """Print one run's lines; return its cell (d_p) and mean structure sizes (d_p)."""
    cfg = scene_config(prefix)
    case = config.cases(cfg)[0]
    cell = float(cfg["domain"]["cell_dp"])
    across = float(cfg["domain"]["size_dp"][0]) / cell
    per_cell = case.phi * cell**3 / (math.pi / 6.0)
    lv = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material) ** 2 / case.material.gravity
    check = json.loads((figures / f"{prefix}_{CASE}.json").read_text())
    het = check["heterogeneity"]
    print(
        f"== {prefix}: cells of {cell:g} d_p ({across:g} across, {per_cell:.1f} particles per "
        f"cell at <phi>); {len(het)} snapshots at {het[0]['time'] / case.tau_p:.0f}-"
        f"{het[-1]['time'] / case.tau_p:.0f} tau_p"
    )
    grid = [h["phi_std"] / h["phi_std_poisson"] for h in het]
    widths = sorted({f["width"] for h in het for f in h["filtered"]})
    filt = {w: [f["ratio"] for h in het for f in h["filtered"] if f["width"] == w] for w in widths}
    print(
        f"   std/Poisson: grid {span(grid)}, "
        + ", ".join(f"{w} cells = {w * cell:g} d_p {span(v)}" for w, v in filt.items())
    )
    lat = [h["structure_lateral_cells"] for h in het]
    ver = [h["structure_vertical_cells"] for h in het]
    d_lat, d_ver = mean(lat) * cell, mean(ver) * cell
    print(
        f"   structure (noise removed): across {span(lat)} cells = {d_lat:.1f} d_p "
        f"({d_lat * case.d_p / lv:.2f} v_t^2/g), along gravity {span(ver)} cells = "
        f"{d_ver:.1f} d_p (means); slip / Wen & Yu {span([h['slip_over_wen_yu'] for h in het])}; "
        f"steady {check['steady']} (drift {100 * check['drift']:.1f} %), largest Courant "
        f"{check['courant_max']:.2f}, mixture-momentum rate {100 * check['mixture_rate']:+.2f} % "
        "of W over the snapshots"
    )
    corr = pd.read_csv(figures / f"{prefix}_corrections.csv")
    for line in psolid_controls.correction_lines(corr, corr.filter_cells > 1, baseline=False):
        print(line)
    return {"cell": cell, "across": d_lat, "along": d_ver}


def exponent(a: dict[str, float], b: dict[str, float], key: str) -> float:
    """p in size ~ cell^p between two runs."""
    return math.log(b[key] / a[key]) / math.log(b["cell"] / a["cell"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("prefixes", nargs="*")
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    args = ap.parse_args(argv)
    prefixes = args.prefixes or [
        name
        for base in BASES
        for name in [base]
        + sorted(
            p.name.removesuffix(f"_{CASE}.json")
            for p in args.figures.glob(f"{base}-c*_{CASE}.json")
            if (args.figures / p.name.replace(f"_{CASE}.json", "_corrections.csv")).is_file()
        )
    ]
    sizes = {prefix: describe(args.figures, prefix) for prefix in prefixes}
    for prefix, s in sizes.items():
        base = base_of(prefix)
        if prefix == base or base not in sizes:
            continue
        print(
            f"structure size ~ cell^p from {base} to {prefix}: across p = "
            f"{exponent(sizes[base], s, 'across'):.2f}, along gravity p = "
            f"{exponent(sizes[base], s, 'along'):.2f} (0: set by the physics, 1: by the grid)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
