"""The particle-phase controls of the MP-PIC set-up, side by side from committed files: the
`clusters-small` scene (pSolid 0.1 Pa) and the same case with a stiffer HarrisCrighton stress
(bench/mppic-psolid*.yaml overlays), each run through the whole workflow, beside DPMFoam in the
same box (`clusters-dem`, contacts: the judge). Per MP-PIC run: Wallis'
ratio of the stress's dynamic wave speed to the kinematic one at <phi> (bench/wave_speeds.py),
the heterogeneity over its snapshots (the case check: std of phi at the grid and after 3, 5,
7-cell filters over the Poisson value, the noise-removed structure lengths across and along
gravity, the domain-mean slip over Wen & Yu), whether the slip was steady, and the Eulerian
and Lagrangian corrections (model B) in the phi_f bin holding <phi> = 0.1 at 9, 15, 21 d_p.

    .venv/bin/python bench/psolid_controls.py [--figures bench/figures] [PREFIX ...]

PREFIX defaults to every committed ``clusters-small*`` run that has a case check and a
corrections table. No solver runs.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

from coarsedrag import config, physics

ROOT = Path(__file__).resolve().parents[1]
CASE = "d50_phi0.100"


def span(values: list[float]) -> str:
    return f"{min(values):.2f}-{max(values):.2f}"


def scene_config(prefix: str) -> dict:
    """The validated configuration of a committed run: the scene, or the scene with the
    bench/mppic-<suffix>.yaml overlay its name carries."""
    cfg = config.load("clusters-small")
    if prefix != "clusters-small":
        overlay = ROOT / "bench" / f"mppic-{prefix.removeprefix('clusters-small-')}.yaml"
        cfg = config.merge(cfg, config.load_yaml(overlay))
    return config.validate(cfg)


def wallis_line(cfg: dict) -> str:
    """pSolid and Wallis' c_d / c_k at the scene's case (its d_p, <phi> and material)."""
    case = config.cases(cfg)[0]
    mp = cfg["solver"]["mppic"]
    ratio = physics.wallis_ratio(
        case.phi,
        case.d_p,
        case.material,
        p_solid=mp["p_solid"],
        beta=mp["beta"],
        alpha_packed=mp["alpha_packed"],
        eps=mp["eps"],
    )
    limiter = "" if mp.get("limiting", True) else ", packing limiter off"
    return f"MPPICFoam, pSolid {mp['p_solid']:g} Pa{limiter}, Wallis c_d/c_k {ratio:.2f}"


def describe(figures: Path, prefix: str) -> None:
    check = json.loads((figures / f"{prefix}_{CASE}.json").read_text())
    het = check["heterogeneity"]
    if prefix == "clusters-dem":
        cfg = config.validate(config.load("clusters-dem"))
        model = "DPMFoam, Hertz contacts (the DEM judge in the same box)"
    else:
        cfg = scene_config(prefix)
        model = wallis_line(cfg)
    tau = config.cases(cfg)[0].tau_p
    print(
        f"== {prefix}: {model}; {len(het)} snapshots at "
        f"{het[0]['time'] / tau:.0f}-{het[-1]['time'] / tau:.0f} tau_p"
    )
    grid = [h["phi_std"] / h["phi_std_poisson"] for h in het]
    filt = {
        w: [f["ratio"] for h in het for f in h["filtered"] if f["width"] == w] for w in (3, 5, 7)
    }
    print(
        f"   std/Poisson: grid {span(grid)}, "
        + ", ".join(f"{w} cells {span(v)}" for w, v in filt.items())
    )
    print(
        f"   structure (noise removed, cells): across "
        f"{span([h['structure_lateral_cells'] for h in het])}, along gravity "
        f"{span([h['structure_vertical_cells'] for h in het])}; slip / Wen & Yu "
        f"{span([h['slip_over_wen_yu'] for h in het])}; steady {check['steady']} (drift "
        f"{100 * check['drift']:.1f} %), largest Courant {check['courant_max']:.2f}"
    )
    rate = check.get("mixture_rate")
    print(
        f"   drag / buoyant weight over the snapshots {min(check['drag_over_weight']):.3f}-"
        f"{max(check['drag_over_weight']):.3f}; "
        "mixture momentum rate "
        + ("not measured" if rate is None else f"{100 * rate:+.2f} % of it")
    )
    corr = pd.read_csv(figures / f"{prefix}_corrections.csv")
    for line in correction_lines(corr, corr.filter_dp.isin([9.0, 15.0, 21.0]), baseline=True):
        print(line)


def correction_lines(corr: pd.DataFrame, widths: pd.Series, baseline: bool) -> list[str]:
    """Per method (Eulerian, Lagrangian; model B, n_p = 1), the correction with its interval
    in the phi_f bin holding <phi> = 0.1 at the ``widths`` rows, and the baselines."""
    sel = corr[
        (corr.form == "B")
        & (corr.n_p == 1)
        & (corr.phi_lo <= 0.1)
        & (corr.phi_hi > 0.1)
        & widths
        & corr.method.isin(["eulerian", "lagrangian"])
    ]
    lines = []
    for method, rows in sel.groupby("method"):
        parts = [
            f"{r.filter_dp:g} d_p {r.ratio:.3f} [{r.ratio_lo:.3f}, {r.ratio_hi:.3f}]"
            + ("" if r.reliable else " (unreliable)")
            for r in rows.itertuples()
        ]
        base = ", ".join(f"{r.baseline:.3f}" for r in rows.itertuples())
        lines.append(
            f"   {method} at phi_f {rows.phi_lo.iloc[0]:g}-{rows.phi_hi.iloc[0]:g}: "
            + "; ".join(parts)
            + (f" (baseline {base})" if baseline else "")
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("prefixes", nargs="*")
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    args = ap.parse_args(argv)
    prefixes = args.prefixes or ["clusters-dem"] + sorted(
        p.name.removesuffix(f"_{CASE}.json")
        for p in args.figures.glob(f"clusters-small*_{CASE}.json")
        if not p.name.startswith("clusters-small-c")  # the grid controls: grid_dependence.py
        if (args.figures / p.name.replace(f"_{CASE}.json", "_corrections.csv")).is_file()
    )
    for prefix in prefixes:
        describe(args.figures, prefix)
    return 0


if __name__ == "__main__":
    sys.exit(main())
