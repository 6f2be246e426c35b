"""Why the Eulerian and Lagrangian corrections part: the two estimators taken apart, bin by
bin, on a run's snapshots (the solver's drag and phi, Wen & Yu B, z, n_p = 1, `cell`
gathering: the definitions of `coarsening.eulerian` and `coarsening.lagrangian`).

With `cell` gathering a particle takes the filtered phi and gas velocity of its own cell, so
both methods bin the same cells by the same phi_f and use the same filtered gas. They differ
in the solid side only. Per phi_f bin b, summed over its cells c:

    Eulerian    E = sum <F>_c / sum beta(phi_f, |w~|) w~_z,          w~ = u~_g - u~_s
    Lagrangian  L = sum F_c   / sum_i beta(phi_f, |u~_g - v_i|) (u~_g - v_i)_z / V_cell

<F>_c is the box-filtered drag density around c, F_c the drag density of c's own particles;
the Eulerian model force uses the Favre-filtered solid velocity u~_s, the Lagrangian each
particle's own. With Wen & Yu's Re-dependence frozen at the filtered slip the Lagrangian
denominator is ``D_own = sum beta(phi_f, |w~|) (phi_c / phi_f) (u~_g - u_s,c)_z`` (u_s,c: the
cell's mean particle velocity), and per particle (each sum over the bin's sum of phi_c, or of
phi_f for the box's) L ~ E x drag / model: *drag*, the drag per particle of the bin's cells'
own particles over that of their boxes, and *model*, their model force per particle (their
own slip against the filtered gas) over the box's (the Favre slip). The box filter conserves
sums, so over all bins both numerators total the same drag: the Lagrangian redistributes it
between bins by the cells' own particles, and a cell sparser or denser than its box
(phi_c / phi_f) holds particles whose drag and slip differ from the box's.

    .venv/bin/python bench/method_split.py --from results/clusters --name clusters_rerun
    .venv/bin/python bench/method_split.py            # print from the committed sums

``--from RESULTS_SCENE`` reads ``<dir>/snapshots/<case>/NNN.h5`` (the workflow's snapshots of
the scene or of a tradeoff variant) and writes the per-bin sums to
``bench/figures/method_split/<name>.csv``; the printout always reads the committed sums, and
sets beside E and L the scene's own binned table (``<dir>/analysis/corrections.csv``, copied
as ``<name>_stored.csv``): E must equal it to round-off, L differs from it by the exact
Lagrangian denominator (computed here too) only through the sum order.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "bench" / "figures" / "method_split"
WIDTHS = (3, 5)  # filter widths in cells
SUMS = ["n_box", "n_own", "d_box", "d_own", "d_lag", "phi_own", "phi_box", "cells"]


def snapshot_sums(path: Path, bin_width: float, widths: tuple[int, ...] = WIDTHS) -> pd.DataFrame:
    """Per (width, phi_f bin of ``bin_width``) the sums of one snapshot (z, Wen & Yu B)."""
    from coarsedrag import coarsening, filtering, snapshot

    snap = snapshot.read(path)
    st = coarsening.grid_state(snap)
    shape = np.array(snap.shape)
    ijk = np.floor(snap.x / snap.spacing).astype(np.int64) % shape
    cell_of = np.ravel_multi_index((ijk[:, 0], ijk[:, 1], ijk[:, 2]), snap.shape)
    v_cell = float(np.prod(snap.spacing))
    rows = []
    for w in widths:
        _, ug_f = filtering.favre_filter(1.0 - st.phi, st.u_g, w)
        phi_f, us_f = filtering.favre_filter(st.phi, st.u_s, w)
        slip = ug_f - us_f
        beta = coarsening.model_betas(
            phi_f, np.linalg.norm(slip, axis=-1), snap.d_p, snap.rho_g, snap.mu_g, volume=True
        )["B"]
        n_box = filtering.box_filter(st.force[..., 2], w)
        n_own = st.force[..., 2]
        d_box = beta * slip[..., 2]
        own = np.where(phi_f > 0, st.phi / np.where(phi_f > 0, phi_f, 1.0), 0.0)
        d_own = beta * own * (ug_f[..., 2] - st.u_s[..., 2])
        # the Lagrangian denominator exactly: each particle's own slip and Re
        pf, ug = phi_f.ravel()[cell_of], ug_f.reshape(-1, 3)[cell_of]
        rel = ug - snap.v
        b_p = coarsening.model_betas(
            pf, np.linalg.norm(rel, axis=1), snap.d_p, snap.rho_g, snap.mu_g, volume=False
        )["B"]
        d_lag = np.bincount(cell_of, b_p * rel[:, 2], minlength=phi_f.size) / v_cell
        k = np.floor(phi_f.ravel() / bin_width + 1e-9).astype(np.int64)
        fields = {"n_box": n_box, "n_own": n_own, "d_box": d_box, "d_own": d_own,
                  "phi_own": st.phi, "phi_box": phi_f}  # fmt: skip
        out = {name: np.bincount(k, f.ravel()) for name, f in fields.items()}
        out["d_lag"] = np.bincount(k, d_lag)
        out["cells"] = np.bincount(k).astype(float)
        for b in range(len(out["cells"])):
            if out["cells"][b] > 0:
                rows.append({"width": w, "phi_lo": round(b * bin_width, 6),
                             **{name: out[name][b] for name in SUMS}})  # fmt: skip
    return pd.DataFrame(rows)


def compute(results: Path, name: str, out: Path = OUT) -> Path:
    files = sorted((results / "snapshots").glob("*/[0-9]*.h5"))  # not the baseline ones
    if not files:
        raise SystemExit(f"{results / 'snapshots'}: no snapshots (*/*.h5)")
    stored = pd.read_csv(results / "analysis" / "corrections.csv")
    # the scene's own phi_f bins (analysis.phi_bin_width), so the sums meet its table bin by bin
    bin_width = round(float(np.median(stored.phi_hi - stored.phi_lo)), 9)
    parts = []
    for f in files:
        print(f"# {f}", file=sys.stderr)
        parts.append(snapshot_sums(f, bin_width))
    total = pd.concat(parts).groupby(["width", "phi_lo"], as_index=False)[SUMS].sum()
    total.insert(0, "snapshots", len(files))
    out.mkdir(parents=True, exist_ok=True)
    total.to_csv(out / f"{name}.csv", index=False)
    stored = stored[(stored.form == "B") & (stored.direction == "z") & (stored.n_p == 1)
                    & stored.method.isin(["eulerian", "lagrangian"])]  # fmt: skip
    cols = ["method", "filter_cells", "filter_dp", "phi_lo", "ratio"]
    stored[cols].to_csv(out / f"{name}_stored.csv", index=False)
    return out / f"{name}.csv"


def show(out: Path = OUT, phis: tuple[float, ...] = (0.04, 0.1, 0.2, 0.3)) -> str:
    lines = [
        "# Eulerian (E) and Lagrangian (L) corrections taken apart (Wen & Yu B, z, n_p = 1);",
        "# stored: the scene's binned table; L frozen: Wen & Yu's Re at the filtered slip;",
        "# drag, model: per particle, the bin's cells' own over their boxes' (the docstring);",
        "# phi_c/phi_f: the cells' own phi over their filtered phi. L frozen = E x drag / model.",
    ]
    for f in sorted(out.glob("*.csv")):
        if f.name.endswith("_stored.csv"):
            continue
        t = pd.read_csv(f)
        st = pd.read_csv(f.with_name(f.stem + "_stored.csv"))
        st["phi_lo"] = st.phi_lo.round(6)
        lines.append(f"== {f.stem} ({int(t.snapshots.iloc[0])} snapshots)")
        for w, g in t.groupby("width"):  # the box filter conserves the drag: 1 to round-off
            lines.append(
                f"   all bins, {w} cells: sum F_c / sum <F>_c {g.n_own.sum() / g.n_box.sum():.9f}"
            )
        for r in t[t.phi_lo.isin(phis)].itertuples():
            e, lag = r.n_box / r.d_box, r.n_own / r.d_lag
            frozen = r.n_own / r.d_own
            drag = (r.n_own / r.phi_own) / (r.n_box / r.phi_box)
            model = (r.d_own / r.phi_own) / (r.d_box / r.phi_box)
            sel = st[(st.filter_cells == r.width) & (st.phi_lo == r.phi_lo)]
            se = sel[sel.method == "eulerian"].ratio
            sl = sel[sel.method == "lagrangian"].ratio
            lines.append(
                f"   {r.width} cells, phi_f {r.phi_lo:.2f}: E {e:.4f} (stored "
                f"{se.iloc[0] if len(se) else float('nan'):.4f}), L {lag:.4f} (stored "
                f"{sl.iloc[0] if len(sl) else float('nan'):.4f}), L frozen {frozen:.4f}; "
                f"drag {drag:.3f}, model {model:.3f}, L/E {lag / e:.3f}; "
                f"phi_c/phi_f {r.phi_own / r.phi_box:.3f} over {int(r.cells)} cells"
            )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--from", dest="source", type=Path, help="results/<scene> (or a variant)")
    ap.add_argument("--name", help="with --from: the committed sums' name")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    if args.source is not None:
        if not args.name:
            raise SystemExit("--from needs --name")
        compute(args.source, args.name, args.out)
    sys.stdout.write(show(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
