"""The dynamic kappa a priori on a scene's snapshots, beside the kappa fitted to the full
fine-grid corrections (issue: "does the dynamic kappa follow the Froude dependence?").

For each case and each filter width Delta of the scene (> 1 cell), every snapshot gives:
K_dyn, the Germano-type estimate from the Delta-level fields alone with a test filter of
Delta + 2 cells (``coarsedrag.dynamic``), and K_true, the K that the fine data's own drift
flux implies at Delta with the same model (H = K h(phi) f(Delta), Igci & Sundaresan's f).
Prints mean and snapshot spread of both per (Fr_p, Delta), and the fitted kappa of the
scene's analysis (Eulerian, baseline-divided where measured, the figures' form) for
reference; writes the table to ``--csv``.

    .venv/bin/python bench/dynamic_kappa.py results/clusters [--csv bench/figures/x.csv]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd

from coarsedrag import coarsening, config, dynamic, snapshot, stages


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path)
    ap.add_argument("--csv", type=Path, default=None)
    ap.add_argument("--test-extra", type=int, default=2, help="test filter = Delta + this")
    args = ap.parse_args()
    res = args.results
    summary = json.loads((res / "summary.json").read_text())
    cfg = config.validate(config.load(summary["scene"]))
    form = stages.primary_form(cfg)
    rows = []
    for case in config.cases(cfg):
        snaps = sorted(p for p in (res / "snapshots" / case.name).glob("[0-9]*.h5"))
        widths = [w for w in cfg["analysis"]["filter_cells"] if w > 1]
        for path in snaps:
            snap = snapshot.read(path)
            state = coarsening.grid_state(snap)
            h = float(snap.spacing[0])
            for w in widths:
                t = w + args.test_extra
                if t > min(snap.shape):
                    continue
                f_d, f_t, _ = dynamic.igci_levels(w * h, t * h, case.v_t, case.material.gravity)
                phi_bar, ug, us = dynamic.level_fields(state.phi, state.u_g, state.u_s, w)
                dyn = dynamic.germano(phi_bar, ug, us, t, f_d, f_t)
                k_true = dynamic.true_k(state.phi, state.u_g, state.u_s, w, f_d)
                rows.append(
                    {
                        "case": case.name,
                        "Fr_p": case.froude,
                        "time": snap.time,
                        "filter_cells": w,
                        "filter_dp": w * h / case.d_p,
                        "test_cells": t,
                        "f_delta": f_d,
                        "f_test": f_t,
                        "K_dynamic": dyn.K,
                        "K_true": k_true,
                    }
                )
    table = pd.DataFrame(rows)
    if table.empty:
        print("no filter width whose test filter fits inside the box: nothing to estimate")
        return 1
    if args.csv:
        table.to_csv(args.csv, index=False)
    kap = pd.DataFrame(summary["kappa"])
    if len(kap):
        divided = bool(kap["baseline_divided"].any())
        kap = kap[
            (kap["method"] == "eulerian")
            & (kap["form"] == form)
            & (kap["n_p"] == 1)
            & (kap["baseline_divided"] == divided)
        ]
    print(f"scene {summary['scene']}: {len(table)} (snapshot, width) pairs, form {form}")
    print("| Fr_p | Delta_f/d_p | test | f(Delta) | K_dynamic | K_true (fine drift) |")
    print("|---|---|---|---|---|---|")
    for (fr, wdp), g in table.groupby(["Fr_p", "filter_dp"]):
        print(
            f"| {fr:.1f} | {wdp:.0f} | {int(g['test_cells'].iloc[0])} cells | "
            f"{g['f_delta'].iloc[0]:.3f} | {g['K_dynamic'].mean():.2f} ± "
            f"{g['K_dynamic'].std(ddof=1):.2f} | {g['K_true'].mean():.2f} ± "
            f"{g['K_true'].std(ddof=1):.2f} |"
        )
    for _, r in kap.iterrows():
        print(
            f"fitted kappa (Eulerian, {form}, "
            f"{'baseline-divided' if r['baseline_divided'] else 'raw'}): {r['kappa']:.2f} "
            f"[{r['kappa_lo']:.2f}, {r['kappa_hi']:.2f}] at Fr_p {r['Fr_p']:.1f}"
        )
    print("(± : standard deviation over the snapshots)")
    return 0 if np.isfinite(table["K_dynamic"]).all() else 1


if __name__ == "__main__":
    raise SystemExit(main())
