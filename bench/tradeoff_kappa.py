"""The tradeoff of a scene, per method: each setting's kappa (not divided by the baseline;
over Wen & Yu in the form of the setting's resolved drag, the table's ``form``: model B for
DPMFoam/MPPICFoam, A for the authors' recomputed drag) per method and parcel size with its
95 % interval and the number of reliable bins it was fitted to, beside the setting's row of
``tradeoff.csv`` (the worst kappa error, the curve errors). The tradeoff's own table gives
only the worst kappa over the methods; this says which method it was and whether the variant
fitted kappa to the same bins.

    .venv/bin/python bench/tradeoff_kappa.py results/<scene> --copy DIR [--config FILE ...]
    .venv/bin/python bench/tradeoff_kappa.py --from-copies DIR

``--copy`` keeps ``tradeoff.csv|png`` and ``<setting>_kappa.csv`` (the reference's and each
variant's ``analysis/kappa.csv``) in DIR and prints from them (for a variant that ran the
solver also the model-B corrections in the phi_f bin holding 0.1, its and the reference's,
``<setting>_corrections.csv``, printed side by side per method and width);
``--from-copies`` prints from such a copy (committed: ``bench/figures/clusters_tradeoff/``,
printout ``bench/figures/clusters_tradeoff.txt``). For each variant that ran the solver, ``--copy``
also keeps ``<setting>_solver.json``: the solver's wall and CPU seconds, fluid steps and
solver starts from the run's per-step record and, with ``--config`` (the scene and overlay
files the tradeoff ran with, merged in order as Snakemake does), the cost model's estimate for
the variant's configuration, which the printout sets beside them.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd

from coarsedrag import fitting

FORM = "B"
# the phi_f bin whose corrections the printout sets side by side, per width (a run variant
# changes the widths in d_p: a coarser grid, a smaller box), that of a closure scene's <phi>
PHI = 0.1
SLICE = ["method", "filter_cells", "filter_dp", "phi_lo", "phi_hi", "ratio", "ratio_lo",
         "ratio_hi", "reliable"]  # fmt: skip


def corrections_slice(path: Path, form: str = FORM) -> pd.DataFrame:
    """Model-``form``, z, n_p = 1 corrections in the phi_f bin holding ``PHI``: the rows the
    printout sets beside the reference's (a few hundred bytes instead of the whole table)."""
    c = pd.read_csv(path)
    c = c[(c["form"] == form) & (c["direction"] == "z") & (c["n_p"] == 1)]
    return c[(c["phi_lo"] <= PHI) & (PHI < c["phi_hi"])][SLICE]


def solver_record(variant: Path) -> dict | None:
    """Totals of a run variant's per-step records (``cost.read_steps``: the legs of every
    solver start joined, a leg rerun from a write counted once; None: no run)."""
    from coarsedrag import cost

    files = sorted(variant.glob("runs/*/postProcessing/coarsedrag.steps/*/steps.dat"))
    if not files:
        return None
    rec = cost.read_steps(files)
    return {"wall_s": rec.wall_s, "cpu_s_rank0": rec.cpu_s, "steps": int(rec.t.size),
            "starts": rec.legs}  # fmt: skip


def model_of(configs: list[Path], setting: str) -> dict:
    """The cost model's row (``coarsedrag cost``) for ``setting``'s configuration."""
    from coarsedrag import config, cost, tradeoff

    cfg = config.load(configs[0])
    for extra in configs[1:]:
        cfg = config.merge(cfg, config.load_yaml(extra))
    vcfg = config.validate(tradeoff.variant_config(config.validate(cfg), setting))
    rows = cost.table(vcfg)
    if len(rows) != 1:
        raise SystemExit(f"{setting}: {len(rows)} cases; the printout compares one")
    return {**rows[0], "safety": float(vcfg["cost"]["safety"])}


def copy(results: Path, out: Path, configs: list[Path] | None = None) -> None:
    """The tradeoff table, its figure and every setting's kappa table into ``out`` (and each
    run variant's solver totals, with the cost model's estimate given ``configs``)."""
    trade = results / "tradeoff"
    if not (trade / "tradeoff.csv").exists():
        raise SystemExit(f"{trade / 'tradeoff.csv'}: no tradeoff table (run `snakemake tradeoff`)")
    out.mkdir(parents=True, exist_ok=True)
    for name in ("tradeoff.csv", "tradeoff.png"):
        shutil.copy(trade / name, out / name)
    shutil.copy(results / "analysis" / "kappa.csv", out / "reference_kappa.csv")
    table = pd.read_csv(trade / "tradeoff.csv")
    sliced = False
    for setting in table["setting"]:
        if setting == "reference":
            continue
        form = setting_form(table, setting)
        src = trade / setting / "analysis" / "kappa.csv"
        if src.exists():
            shutil.copy(src, out / f"{setting}_kappa.csv")
        record = solver_record(trade / setting)
        if record is not None:
            corr = trade / setting / "analysis" / "corrections.csv"
            if corr.exists() and corr.stat().st_size > 1:
                corrections_slice(corr, form).to_csv(out / f"{setting}_corrections.csv",
                                                     index=False)  # fmt: skip
                sliced = True
            if configs:
                record["model"] = model_of(configs, setting)
            (out / f"{setting}_solver.json").write_text(json.dumps(record, indent=1) + "\n")
    if sliced:  # the reference's slice, once, beside the run variants' own
        ref = results / "analysis" / "corrections.csv"
        ref_form = setting_form(table, "reference")
        corrections_slice(ref, ref_form).to_csv(out / "reference_corrections.csv", index=False)


RECOMPUTED = "analysis.resolved_force = recomputed"  # the knob whose drag is model A


def setting_form(table: pd.DataFrame, setting: str) -> str:
    """The Wen & Yu form of ``setting``'s resolved drag, over which its kappa is read: the
    tradeoff table's column ``form``; in a table made before that column (every row compared
    over model B), model A for the recomputed drag's knob, B otherwise."""
    row = table.loc[table["setting"] == setting].iloc[0]
    if "form" not in table:
        return "A" if RECOMPUTED in str(row["knob"]) else FORM
    value = row["form"]
    return str(value) if isinstance(value, str) and value else FORM


def kappa_rows(path: Path, form: str = FORM) -> pd.DataFrame:
    """Model-``form``, not baseline-divided kappa per (method, n_p) of one setting."""
    try:
        k = pd.read_csv(path)
    except (FileNotFoundError, pd.errors.EmptyDataError):
        return pd.DataFrame(columns=["method", "n_p", "kappa", "kappa_lo", "kappa_hi", "n_bins"])
    k = k[(k["form"] == form) & ~k["baseline_divided"].astype(bool)]
    return k[["method", "n_p", "kappa", "kappa_lo", "kappa_hi", "n_bins"]]


def show(copies: Path) -> str:
    table = pd.read_csv(copies / "tradeoff.csv")
    ref_form = setting_form(table, "reference")
    ref = kappa_rows(copies / "reference_kappa.csv", ref_form).set_index(["method", "n_p"])
    lines = [f"# {copies}: kappa (model {ref_form}, not baseline-divided) per method and n_p"]
    for row in table.itertuples():
        form = setting_form(table, row.setting)
        lines.append(
            f"{row.setting} ({row.knob}): status {row.status}, CPU vs reference "
            f"{row.cost_ratio:.3g}; worst |dkappa| {row.kappa_abs_error:.3g} "
            f"({row.kappa_error_in_ref_halfwidths:.3g} ref. half-widths); Delta_f -> inf curve "
            f"rms {row.curve_rms_error:.3g} ({row.curve_error_in_ref_halfwidths:.3g}, "
            f"{row.curve_bins} bins); width curves rms {row.width_curve_rms_error:.3g} "
            f"({row.width_curve_error_in_ref_halfwidths:.3g}, {row.width_curve_points} points)"
        )
        solver = copies / f"{row.setting}_solver.json"
        if solver.exists():
            lines.append("  " + solver_line(json.loads(solver.read_text()), row.status == "ok"))
        if form != ref_form:
            lines.append(
                f"  kappa and corrections over Wen & Yu model {form}, the form of this "
                f"setting's resolved drag (the reference's: model {ref_form})"
            )
            if "form" not in table:
                lines.append(
                    f"  (this table predates the column form: the row's errors above are over "
                    f"model {ref_form} for this setting too, the kappa below over {form})"
                )
        lines += width_lines(copies, row.setting)
        k = kappa_rows(copies / f"{row.setting}_kappa.csv", form)
        if k.empty and row.setting != "reference":
            lines.append("  no kappa (fewer than the widths a Delta_f -> inf fit needs)")
        for r in k.itertuples():
            if np.isfinite(r.kappa_lo) and np.isfinite(r.kappa_hi):
                interval = f"[{r.kappa_lo:.3f}, {r.kappa_hi:.3f}]"
            else:  # fitting.Interval: too few effectively independent snapshots
                interval = "(no interval: too few independent snapshots)"
            text = f"  {r.method} n_p={r.n_p}: kappa {r.kappa:.3f} {interval} from {r.n_bins} bins"
            if row.setting != "reference" and (r.method, r.n_p) in ref.index:
                base = ref.loc[(r.method, r.n_p)]
                text += (
                    f"; against the reference {r.kappa - base['kappa']:+.3f} "
                    f"(reference from {int(base['n_bins'])} bins)"
                )
            lines.append(text)
    return "\n".join(lines) + "\n"


def width_lines(copies: Path, setting: str) -> list[str]:
    """A run variant's corrections per method and width beside the reference's, in the bin
    holding ``PHI`` (where ``--copy`` kept both slices)."""
    mine, ref = copies / f"{setting}_corrections.csv", copies / "reference_corrections.csv"
    if setting == "reference" or not (mine.exists() and ref.exists()):
        return []
    lines = []
    for name, path in ((setting, mine), ("reference", ref)):
        c = fitting.coarsening(pd.read_csv(path))  # the one-cell identity check left out
        if c.empty:
            continue
        lo, hi = float(c["phi_lo"].iloc[0]), float(c["phi_hi"].iloc[0])
        for method, g in c.groupby("method", sort=True):
            cells = ", ".join(
                f"{r.filter_dp:.3g} d_p {r.ratio:.3f} [{r.ratio_lo:.3f}, {r.ratio_hi:.3f}]"
                + ("" if r.reliable else " (not reliable)")
                for r in g.sort_values("filter_dp").itertuples()
            )
            lines.append(f"  {name} {method} at phi_f {lo:g}-{hi:g}: {cells}")
    return lines


def solver_line(r: dict, whole: bool = True) -> str:
    """A run variant's solver totals beside the cost model's; ``whole``: the run reached its
    end (a stalled or dead one is set beside the model's whole run without a ratio)."""
    text = (
        f"solver: {r['wall_s']:.0f} s wall, {r['cpu_s_rank0']:.0f} CPU-s on rank 0, "
        f"{r['steps']} fluid steps in {r['starts']} solver starts (per-step record)"
    )
    m = r.get("model")
    if not m:
        return text
    model_s = float(m["core_hours"]) * 3600.0 / int(m["tasks"])
    if not whole:
        return text + (
            f" until it stopped; the cost model's whole run without its {m['safety']:g} safety "
            f"factor: {model_s:.0f} s in {m['cfd_steps']} steps (no ratio: the run did not end)"
        )
    return text + (
        f"; cost model without its {m['safety']:g} safety factor {model_s:.0f} s in "
        f"{m['cfd_steps']} steps: measured/model {r['wall_s'] / model_s:.2f} "
        f"(steps {r['steps'] / float(m['cfd_steps']):.2f})"
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="?", type=Path, help="results/<scene> (with --copy)")
    ap.add_argument("--copy", type=Path, help="keep the tables here, then print from them")
    ap.add_argument("--from-copies", type=Path, help="print from a copy made by --copy")
    ap.add_argument("--config", type=Path, nargs="+", help="with --copy: the scene and overlays")
    args = ap.parse_args(argv)
    if args.from_copies:
        where = args.from_copies
    elif args.results and args.copy:
        copy(args.results, args.copy, args.config)
        where = args.copy
    else:
        ap.error("give results/<scene> --copy DIR, or --from-copies DIR")
    print(show(where), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
