"""Does the dynamic kappa follow the Froude dependence? (issue "Beyond the paper", the
question the paper leaves open.) Sets, per scene (one Fr_p each), the kappa fitted to the
Delta_f -> infinity corrections beside the a-priori dynamic K (Germano-type, from the
Delta-level fields only) and K_true (what the fine data's drift implies under the same
model), and the paper's kappa at that Fr_p (3.1, 2.8, 2.5 at Fr_p = 88.4, 709.8, 5656.3,
interpolated in log Fr_p; outside that range: the nearest end, said so).

    .venv/bin/python bench/froude_dependence.py [results/clusters results/clusters-fr88 ...]

Reads each scene's summary.json (its ``kappa`` and ``beyond`` entries), from a results
directory or a committed copy (``bench/figures/<scene>_summary.json``). With two or more
Froude numbers it prints, per common filter width in d_p, the ratio of K between the
largest and the smallest Fr_p beside the ratio of the fitted kappa: a dynamic procedure that
captured the Froude dependence would move by the same factor.

K multiplies h f(Delta) in the model (H = 1 - K h f, Igci & Sundaresan's f of the filter
Froude number v_t^2 / (g Delta)): at one width in d_p, f is several times smaller at 75 um
than at 50 um (the ``f_delta`` column), which inflates K by about that factor. K f(Delta),
the coefficient of h at that width (-> kappa as Delta -> infinity, where f -> 1), is printed
beside K; it is what the fitted kappa's ratio compares with.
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
    path = res if res.is_file() else res / "summary.json"  # a results dir or a committed copy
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
    dyn.insert(0, "scene", res.name.removesuffix("_summary.json"))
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
        name = res.name.removesuffix("_summary.json")
        box = box_lengths(name)  # (v_t^2/g, d_p) across, once per scene
        kap = (
            f"{fit['kappa']:.3g} [{fit['kappa_lo']:.3g}, {fit['kappa_hi']:.3g}]"
            f" ({'baseline-divided' if fit.get('baseline_divided') else 'raw'})"
            if fit
            else "none (no reliable Delta_f -> infinity bins)"
        )
        print(
            f"\n== {name}: Fr_p = {fr:.1f}, box {box[0]:.2f} v_t^2/g across; "
            f"fitted kappa {kap}; paper {paper:.2f}{note}"
        )
        if len(dyn):
            if "f_delta" in dyn:
                dyn["Kf_dynamic"] = dyn["K_dynamic_mean"] * dyn["f_delta"]
                dyn["Kf_true"] = dyn["K_true_mean"] * dyn["f_delta"]
            cols = ["filter_dp", "test_cells", "K_dynamic_mean", "K_dynamic_sd", "K_true_mean",
                    "K_true_sd", "f_delta", "Kf_dynamic", "Kf_true", "snapshots"]  # fmt: skip
            cols = [c for c in cols if c in dyn]
            print(dyn[cols].to_string(index=False, float_format=lambda v: f"{v:.3g}"))
            for _, r in dyn.iterrows():
                bins = r.get("K_by_phi")
                if isinstance(bins, list) and bins:
                    print(f"  K per phi^ bin at {r['filter_dp']:g} d_p: " + ", ".join(
                        f"{b['phi_lo']:g}-{b['phi_hi']:g}: {b['K']:.3g} ({b['weight']:.0%})"
                        for b in bins))  # fmt: skip
        per_scene.append((fr, fit, dyn, box, name))
    if len(per_scene) < 2:
        print(
            "\nOne scene only: whether the dynamic K follows the Froude dependence "
            "cannot be answered yet."
        )
        return 0
    # every pair: a change of Fr_p in the same box (in v_t^2/g) is the paper's question; a
    # change of box at one Fr_p is the control that says how much of a K ratio is the box's
    for i, a in enumerate(per_scene):
        for b in per_scene[i + 1 :]:
            compare_pair(a, b)
    return 0


def box_lengths(scene: str) -> tuple[float, float]:
    """The scene's box across in v_t^2/g and in d_p (first case). v_t here is Wen & Yu's
    terminal velocity, as in the scene warnings and the README's box sizes; Fr_p (the paper's)
    uses the Stokes v_t = tau_p g, so the box in v_t^2/g is not the box in d_p over Fr_p."""
    from coarsedrag import config, physics

    cfg = config.validate(config.load(scene))
    case = config.cases(cfg)[0]
    v_t = physics.wen_yu_terminal_velocity(case.d_p, 0.0, case.material)
    across = float(min(case.lengths[:2]))
    return across / (v_t**2 / case.material.gravity), across / case.d_p


def compare_pair(a: tuple, b: tuple) -> None:
    if b[0] < a[0]:
        a, b = b, a
    (fr_a, fit_a, dyn_a, box_a, name_a), (fr_b, fit_b, dyn_b, box_b, name_b) = a, b
    same_fr = fr_b < 1.01 * fr_a
    same_l = abs(box_b[0] - box_a[0]) < 0.05 * box_a[0]
    same_dp = abs(box_b[1] - box_a[1]) < 0.05 * box_a[1]
    what = (
        "same Fr_p, different box: the box's effect alone (a control)"
        if same_fr and not same_l
        else "same Fr_p and box: a repeat"
        if same_fr
        else "Fr_p changes in the same box in v_t^2/g"
        if same_l
        else "Fr_p changes in the same box in d_p, as in the paper (240 d_p at every Fr_p), so "
        "the box in v_t^2/g changes with it"
        if same_dp
        else "Fr_p AND the box change: the ratios mix the two"
    )
    print(
        f"\n== {name_a} (Fr_p {fr_a:.1f}, {box_a[0]:.2f} L = {box_a[1]:.0f} d_p across) -> "
        f"{name_b} (Fr_p {fr_b:.1f}, {box_b[0]:.2f} L = {box_b[1]:.0f} d_p across): {what}"
    )
    if fit_a and fit_b:
        print(f"fitted kappa ratio {float(fit_b['kappa']) / float(fit_a['kappa']):.3f}")
    else:
        print("fitted kappa ratio: n/a (a scene has no fitted kappa)")
    if not same_fr:
        p_a, p_b = paper_kappa(fr_a)[0], paper_kappa(fr_b)[0]
        print(f"paper kappa ratio {p_b / p_a:.3f}")
    if dyn_a.empty or dyn_b.empty:
        print("dynamic K: n/a (a scene has no dynamic-K rows)")
        return
    key = {"filter_dp": lambda f: f["filter_dp"].round(6)}  # 8.999999999999998 is 9
    both = dyn_a.assign(**key).merge(dyn_b.assign(**key), on="filter_dp", suffixes=("_a", "_b"))
    for _, r in both.iterrows():
        print(
            f"Delta_f = {r['filter_dp']:g} d_p: K_dynamic ratio "
            f"{r['K_dynamic_mean_b'] / r['K_dynamic_mean_a']:.3f}, K_true ratio "
            f"{r['K_true_mean_b'] / r['K_true_mean_a']:.3f}, K_dynamic / K_true "
            f"{r['K_dynamic_mean_a'] / r['K_true_mean_a']:.3f} -> "
            f"{r['K_dynamic_mean_b'] / r['K_true_mean_b']:.3f}"
            + (
                f"; K f(Delta) ratio: dynamic {r['Kf_dynamic_b'] / r['Kf_dynamic_a']:.3f}, "
                f"true {r['Kf_true_b'] / r['Kf_true_a']:.3f}"
                if "Kf_true_a" in r
                else ""
            )
        )


if __name__ == "__main__":
    sys.exit(main())
