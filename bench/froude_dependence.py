"""Does the dynamic kappa follow the Froude dependence? (issue "Beyond the paper", the
question the paper leaves open.) Sets, per scene (one Fr_p each), the kappa fitted to the
Delta_f -> infinity corrections beside the a-priori dynamic K (Germano-type, from the
Delta-level fields only) and K_true (what the fine data's drift implies under the same
model), and the paper's kappa at that Fr_p (3.1, 2.8, 2.5 at Fr_p = 88.4, 709.8, 5656.3,
interpolated in log Fr_p; outside that range: the nearest end, said so).

    .venv/bin/python bench/froude_dependence.py [results/clusters results/clusters-fr88 ...]

Reads each scene's summary.json (its ``kappa`` and ``beyond`` entries). With two or more
Froude numbers it prints, per common filter width in d_p, the ratio of K between the
largest and the smallest Fr_p beside the ratio of the fitted kappa: a dynamic procedure that
captured the Froude dependence would move by the same factor.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

PAPER = {88.4: 3.1, 709.8: 2.8, 5656.3: 2.5}


def paper_kappa(fr: float) -> tuple[float, str]:
    """The paper's kappa at ``fr`` (log-linear between its three points) and a note."""
    xs = np.log(list(PAPER))
    ys = np.array(list(PAPER.values()))
    x = float(np.log(fr))
    note = "" if xs[0] <= x <= xs[-1] else " (outside the paper's Fr_p range: its nearest value)"
    return float(np.interp(x, xs, ys)), note


def scene_rows(res: Path) -> tuple[dict[str, object] | None, pd.DataFrame]:
    """(the fitted kappa row, the dynamic-K rows) of one scene, or (None, empty)."""
    path = res / "summary.json"
    if not path.is_file():
        print(f"{res}: no summary.json (the scene has not run to its end): skipped")
        return None, pd.DataFrame()
    summary = json.loads(path.read_text())
    beyond = summary.get("beyond")
    if not beyond:
        print(f"{res}: summary.json has no `beyond` entry (rerun the analysis): skipped")
        return None, pd.DataFrame()
    fitted = beyond["dynamic_kappa"].get("fitted_kappa", [])
    dyn = pd.DataFrame(beyond["dynamic_kappa"]["per_width"])
    dyn.insert(0, "scene", res.name)
    return (fitted[0] if fitted else None), dyn


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "results",
        nargs="*",
        type=Path,
        default=[Path("results/clusters"), Path("results/clusters-fr88")],
    )
    args = ap.parse_args()
    per_scene = []
    for res in args.results:
        fit, dyn = scene_rows(res)
        if fit is None and dyn.empty:
            continue
        fr = float(dyn["Fr_p"].iloc[0]) if len(dyn) else float(fit["Fr_p"])  # type: ignore[index,arg-type]
        paper, note = paper_kappa(fr)
        kap = (
            f"{fit['kappa']:.3g} [{fit['kappa_lo']:.3g}, {fit['kappa_hi']:.3g}]"
            f" ({'baseline-divided' if fit.get('baseline_divided') else 'raw'})"
            if fit
            else "none (no reliable Delta_f -> infinity bins)"
        )
        print(f"\n== {res.name}: Fr_p = {fr:.1f}; fitted kappa {kap}; paper {paper:.2f}{note}")
        if len(dyn):
            cols = ["filter_dp", "test_cells", "K_dynamic_mean", "K_dynamic_sd", "K_true_mean",
                    "K_true_sd", "snapshots"]  # fmt: skip
            print(dyn[cols].to_string(index=False, float_format=lambda v: f"{v:.3g}"))
            for _, r in dyn.iterrows():
                bins = r.get("K_by_phi")
                if isinstance(bins, list) and bins:
                    print(f"  K per phi^ bin at {r['filter_dp']:g} d_p: " + ", ".join(
                        f"{b['phi_lo']:g}-{b['phi_hi']:g}: {b['K']:.3g} ({b['weight']:.0%})"
                        for b in bins))  # fmt: skip
        per_scene.append((fr, fit, dyn))
    if len(per_scene) < 2:
        print(
            "\nOne Froude number only: whether the dynamic K follows the Froude dependence "
            "cannot be answered yet."
        )
        return 0
    per_scene.sort(key=lambda item: item[0])
    (fr_lo, fit_lo, dyn_lo), (fr_hi, fit_hi, dyn_hi) = per_scene[0], per_scene[-1]
    if fr_hi < 1.01 * fr_lo:
        print(
            f"\nThe scenes share one Froude number ({fr_lo:.1f}): nothing to compare across Fr_p."
        )
        return 0
    print(f"\n== from Fr_p {fr_lo:.1f} to {fr_hi:.1f}")
    if fit_lo and fit_hi:
        print(f"fitted kappa ratio {float(fit_hi['kappa']) / float(fit_lo['kappa']):.3f}")
    p_lo, p_hi = paper_kappa(fr_lo)[0], paper_kappa(fr_hi)[0]
    print(f"paper kappa ratio {p_hi / p_lo:.3f}")
    both = dyn_lo.merge(dyn_hi, on="filter_dp", suffixes=("_lo", "_hi"))
    for _, r in both.iterrows():
        print(
            f"Delta_f = {r['filter_dp']:g} d_p: K_dynamic ratio "
            f"{r['K_dynamic_mean_hi'] / r['K_dynamic_mean_lo']:.3f}, K_true ratio "
            f"{r['K_true_mean_hi'] / r['K_true_mean_lo']:.3f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
