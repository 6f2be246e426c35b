"""Re-evaluate a committed scene's correction table under the current reliability rule and
redraw its figures and closure table from the committed analysis tables (no snapshot, no
solver). The rule added on 2026-12-21 (`fitting.determined`): a bin is reliable only when its
value is determined, an interval no wider than `analysis.max_interval_width` times the value
(a bin without an interval is left to its count), besides enough independent filter
volumes. Before it, one-cell bins whose model force summed to about zero (packed cells, parcel
filters) were drawn with intervals across the axis.

    .venv/bin/python bench/redraw_figures.py SCENE [SCENE ...] [--figures bench/figures]

Per scene: the bins whose flag changes are listed; the extrapolation (Delta_f -> infinity)
rows and kappa need every width of a bin reliable, and are checked to be unchanged (this
script refuses a scene where they would change: they need the replicates, which only the
analysis stage has). Then `<scene>_corrections.csv` gets the `determined` column and the new
flag, `<scene>_closure_correction.csv` and the figures `<scene>_d*_{eulerian,lagrangian,
parcel,limit,width}.png`, `<scene>_limits.png` are rewritten from it.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

import pandas as pd

from coarsedrag import closure, config, fitting, stages

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ("eulerian", "lagrangian", "parcel", "limit", "width")


def scene_config(scene: str) -> dict:
    """The scene's configuration, or a grid control's (`<scene>-c<cell>`, its bench overlay:
    grid_dependence.py); other control copies are not redrawn here."""
    if (config.ROOT / "config" / "scenes" / f"{scene}.yaml").is_file():
        return config.validate(config.load(scene))
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import grid_dependence

    return grid_dependence.scene_config(scene)


def rerate(corr: pd.DataFrame, cfg: dict) -> pd.DataFrame:
    ana = cfg["analysis"]
    out = corr.copy()
    out["determined"] = fitting.determined(
        out["ratio"], out["ratio_lo"], out["ratio_hi"], ana["max_interval_width"]
    )
    out["reliable"] = (out["n_effective"] >= ana["min_bin_count"]) & out["determined"]
    return out


def extrapolation_unchanged(ext: pd.DataFrame, corr: pd.DataFrame) -> list[str]:
    """The reliable extrapolation rows that a width now flagged would make unreliable (the
    rule only removes bins, so no other row can change)."""
    keys = ["group", "method", "form", "direction", "n_p", "phi_lo", "phi_hi"]
    bad = []
    for _, row in ext.iterrows():
        if str(row["reliable"]).lower() not in ("true", "1"):
            continue
        widths = [round(float(w), 6) for w in str(row["widths_dp"]).split(",") if w]
        sel = corr
        for k in keys:
            sel = sel[sel[k] == row[k]]
        sel = sel[sel["filter_dp"].round(6).isin(widths)]
        if not sel["reliable"].all():
            bad.append(
                f"{row['method']} {row['form']} n_p={row['n_p']} phi {row['phi_lo']:g}-"
                f"{row['phi_hi']:g}"
            )
    return bad


def redraw(scene: str, figures: Path) -> None:
    cfg = scene_config(scene)
    corr_path = figures / f"{scene}_corrections.csv"
    corr = pd.read_csv(corr_path)
    new = rerate(corr, cfg)
    changed = new[new["reliable"] != corr["reliable"].astype(bool)]
    flagged = new[(new["n_effective"] >= cfg["analysis"]["min_bin_count"]) & ~new["determined"]]
    by_width = flagged.groupby("filter_cells").size().to_dict()
    print(
        f"== {scene}: {len(changed)} bin(s) change their flag; {len(flagged)} with enough filter "
        f"volumes are undetermined, by filter cells {by_width}"
    )
    for r in changed.itertuples():
        print(
            f"   {r.method} {r.form} n_p={r.n_p} {r.filter_dp:g} d_p, phi_f {r.phi_lo:g}-"
            f"{r.phi_hi:g}: {r.ratio:.3g} [{r.ratio_lo:.3g}, {r.ratio_hi:.3g}], "
            f"{r.n_effective:.0f} filter volumes -> {'reliable' if r.reliable else 'unreliable'}"
        )
    ext = pd.read_csv(figures / f"{scene}_extrapolation.csv")
    bad = extrapolation_unchanged(ext, new)
    if bad:
        raise SystemExit(
            f"{scene}: the new flags change the extrapolation of {', '.join(bad[:4])}: rerun "
            "the analysis stage (it has the replicates) instead"
        )
    with tempfile.TemporaryDirectory() as tmp:
        analysis = Path(tmp) / "analysis"
        analysis.mkdir()
        new.to_csv(analysis / "corrections.csv", index=False)
        for name in ("extrapolation", "kappa", "baseline"):
            shutil.copy(figures / f"{scene}_{name}.csv", analysis / f"{name}.csv")
        out = Path(tmp) / "figures"
        stages.figures(analysis, cfg, out)
        drawn = sorted(out.glob("*.png"))
        for png in drawn:
            if png.stem.split("_")[-1] in FIGURES or png.stem == "limits":
                shutil.copy(png, figures / f"{scene}_{png.name}")
        closure_csv = figures / f"{scene}_closure_correction.csv"
        if closure_csv.is_file():
            cdir = Path(tmp) / "closure"
            closure.build(analysis, figures / f"{scene}_summary.json", cdir, cfg)
            shutil.copy(cdir / "correction.csv", closure_csv)
    new.to_csv(corr_path, index=False)
    also = " and the closure table" if closure_csv.is_file() else ""
    print(f"   rewrote {corr_path.name}, {len(drawn)} figure(s){also}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--figures", type=Path, default=ROOT / "bench" / "figures")
    args = ap.parse_args(argv)
    for scene in args.scenes:
        redraw(scene, args.figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
