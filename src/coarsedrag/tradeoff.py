"""Speed against accuracy: one knob at a time against the scene itself (the reference).

Each variant of ``tradeoff.variants`` is a set of config overrides merged onto the scene and
validated like any configuration. Its *kind* follows from what it touches:

* ``run``: anything that changes the simulation (backend, material, domain, solver...): the
  variant's cases are generated, run and converted anew;
* ``filter``: only ``analysis`` settings (mapping, parcel seeds, ...): the reference's snapshots
  are filtered again with the variant's settings;
* ``subset``: only ``schedule.snapshots`` (fewer): the first snapshots of the reference; its
  solver cost is the reference's scaled by the simulated intervals it needs.

Costs are CPU-seconds from Snakemake ``benchmark:`` files (``cpu_time``: the job's process tree)
split into solver (generation + run + conversion) and post-processing (filtering). Errors are
measured against the reference on kappa (per method and parcel size) and on the Delta_f -> inf
correction curve (reliable bins of both), in absolute terms and in units of the reference's own
95 % half-width, so "within the reference's uncertainty" reads as an error below 1.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import atomic, config

KINDS = ("run", "filter", "subset")
DEGENERATE = 1e-9
"""A reference half-width below this (relative) is no interval: errors are not scaled by it."""


class TradeoffError(ValueError):
    pass


def _touched(overrides: Mapping[str, Any], prefix: str = "") -> list[str]:
    out = []
    for key, value in overrides.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            out += _touched(value, path + ".")
        else:
            out.append(path)
    return out


def kind_of(overrides: Mapping[str, Any]) -> str:
    keys = _touched(overrides)
    if not keys:
        raise TradeoffError("a variant must change at least one setting")
    if all(k.startswith("analysis.") for k in keys):
        return "filter"
    if keys == ["schedule.snapshots"]:
        return "subset"
    return "run"


def _odd(w: float) -> int:
    n = max(1, round(w))
    return n if n % 2 else (n + 1 if n + 1 - w < w - (n - 1) else n - 1) or 1


def _widths(widths: Sequence[int], scale: float, cells: int) -> list[int]:
    """Filter widths [cells] rescaled to keep their physical size, odd, distinct, in the box."""
    out = sorted({_odd(w * scale) for w in widths})
    return [w for w in out if w <= cells] or [1]


def _widest(cfg: Mapping[str, Any], size_dp: Sequence[float], cell_dp: float) -> int:
    """The widest filter [cells] a box allows: the box, or a third of its lateral edge for a
    closure (config.semantic_problems refuses wider ones)."""
    cells = [round(e / cell_dp) for e in size_dp]
    return max(1, min(cells[:2]) // 3) if cfg.get("purpose") == "closure" else min(cells)


def derived_variants(cfg: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """The knob variants of ``tradeoff.knobs``, derived from ``cfg`` so each fits the scene.

    A knob set to ``null`` (None) is off: an overlay can drop a costly variant, e.g. the
    coarse grid of a DEM scene whose cost is in its collisions, not its cells."""
    knobs = {k: v for k, v in cfg.get("tradeoff", {}).get("knobs", {}).items() if v is not None}
    dom, ana, sched = cfg["domain"], cfg["analysis"], cfg["schedule"]
    cell, size = float(dom["cell_dp"]), [float(e) for e in dom["size_dp"]]
    out: dict[str, dict[str, Any]] = {}
    if knobs.get("backend"):
        if cfg["backend"] == "mppic":
            out["dem"] = {"backend": "dpmfoam"}
        elif cfg["backend"] == "dpmfoam":
            out["mppic"] = {"backend": "mppic"}
    if "young_factor" in knobs and knobs["young_factor"] != 1:
        out["soft" if knobs["young_factor"] < 1 else "stiff"] = {
            "material": {"young": float(cfg["material"]["young"]) * knobs["young_factor"]}
        }
    if "box_factor" in knobs:
        new = [max(1, round(e * knobs["box_factor"] / cell)) * cell for e in size]
        if new != size:
            out["small_box"] = {
                "domain": {"size_dp": new},
                "analysis": {
                    "filter_cells": _widths(ana["filter_cells"], 1.0, _widest(cfg, new, cell))
                },
            }
    if "cell_factor" in knobs:
        want = cell * knobs["cell_factor"]
        best = None
        for n in range(1, round(min(size) / cell) + 1):
            c = min(size) / n
            if c <= cell * (1 + 1e-9):
                break
            if all(abs(e / c - round(e / c)) < 1e-9 for e in size):
                if best is None or abs(c - want) < abs(best - want):
                    best = c
        if best is not None:
            out["coarse_grid"] = {
                "domain": {"cell_dp": best},
                "analysis": {
                    "filter_cells": _widths(
                        ana["filter_cells"], cell / best, _widest(cfg, size, best)
                    )
                },
            }
    if "snapshots_factor" in knobs:
        k = max(2, round(sched["snapshots"] * knobs["snapshots_factor"]))
        if k < sched["snapshots"]:
            out["few_snapshots"] = {"schedule": {"snapshots": k}}
    frac = knobs.get("parcel_seed_fraction")
    if frac is not None and frac != ana["parcel_seed_fraction"]:
        out["seeds"] = {"analysis": {"parcel_seed_fraction": frac}}
    if knobs.get("mppic_surrogates") and cfg["backend"] == "mppic":
        mp = cfg["solver"].get("mppic", {})
        on = mp.get("damping", "relaxation") != "none" or mp.get("isotropy", "stochastic") != "none"
        out["no_surrogates" if on else "surrogates"] = {
            "solver": {
                "mppic": {
                    "damping": "none" if on else "relaxation",
                    "isotropy": "none" if on else "stochastic",
                }
            }
        }
    if knobs.get("resolved_force"):
        other = "recomputed" if ana.get("resolved_force", "solver") == "solver" else "solver"
        out[other] = {"analysis": {"resolved_force": other}}
    return out


def all_variants(cfg: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    return {**derived_variants(cfg), **cfg.get("tradeoff", {}).get("variants", {})}


def variant_config(cfg: Mapping[str, Any], name: str) -> dict[str, Any]:
    """The scene with variant ``name``'s overrides, validated (errors name the variant)."""
    variants = all_variants(cfg)
    if name not in variants:
        raise TradeoffError(f"tradeoff: no variant {name!r} (have {sorted(variants)})")
    merged = config.merge({k: v for k, v in cfg.items() if k != "tradeoff"}, variants[name])
    merged["scene"] = f"{cfg['scene']}-{name}"
    out = config.validate(merged, source=f"tradeoff variant {name!r} of scene {cfg['scene']}")
    if kind_of(variants[name]) == "subset" and (
        out["schedule"]["snapshots"] > cfg["schedule"]["snapshots"]
    ):
        raise TradeoffError(
            f"tradeoff variant {name!r}: {out['schedule']['snapshots']} snapshots is more than "
            f"the reference's {cfg['schedule']['snapshots']}"
        )
    return out


def variants(cfg: Mapping[str, Any]) -> dict[str, str]:
    """name -> kind of every variant (each validated now, so a bad one stops the workflow
    before anything runs)."""
    out = {}
    for name, overrides in all_variants(cfg).items():
        variant_config(cfg, name)
        out[name] = kind_of(overrides)
    return out


def run_variant(
    vcfg: Mapping[str, Any], workdir: Path, log, tasks: int, mpi: str
) -> dict[str, Any]:
    """Generate, run and convert every case of a ``run`` variant.

    Returns ``{"snapshots": [paths], "failed": None}``, or with ``failed`` ``"stalled: ..."``
    or ``"died: ..."`` and the solver's message when a case's solver stalled or died of itself
    (:class:`runner.SolverFailed`): a setting that makes the solver fail is a result of the
    tradeoff (its row says so), not a reason to lose the table of every other setting. Set-up
    errors and kills from outside (Ctrl-C, a time limit) still fail the job. The run directory
    is kept (and resumed under a longer schedule); delete the variant's directory to try
    again."""
    from . import stages
    from .runner import SolverFailed

    workdir = Path(workdir)
    paths = []
    for case in config.cases(vcfg):
        template = workdir / "cases" / case.name
        # always from the variant's current configuration: a longer schedule resumes the
        # variant's run directory (runner.prepare), an other change is refused there
        stages.generate_case(vcfg, case.name, template, log=log)
        rundir = workdir / "runs" / case.name
        try:
            stages.simulate(
                template,
                rundir,
                workdir / "logs" / f"{case.name}.log",
                workdir / "simulate" / f"{case.name}.json",
                tasks=tasks,
                mpi=mpi,
            )
        except SolverFailed as error:
            message = f"{error.kind}: {case.name}: {error}"
            log.write(f"coarsedrag: the variant's solver failed, recorded in its row: {message}\n")
            log.flush()
            return {"snapshots": [], "failed": message}
        for k in range(1, int(vcfg["schedule"]["snapshots"]) + 1):
            out = workdir / "snapshots" / case.name / f"{k:03d}.h5"
            stages.convert(rundir, k, out, scene=str(vcfg["scene"]))
            paths.append(str(out))
    return {"snapshots": paths, "failed": None}


def read_run(path: Path) -> dict[str, Any]:
    """A ``run`` variant's ``snapshots.json`` (a plain list of paths: written before failures
    were recorded)."""
    data = json.loads(Path(path).read_text())
    if isinstance(data, list):
        return {"snapshots": data, "failed": None}
    return {"snapshots": list(data.get("snapshots", [])), "failed": data.get("failed")}


def failed_of(tables: Mapping[str, Any]) -> str | None:
    """The failure a variant's ``tables.json`` carries (None: it has tables)."""
    failed = tables.get("failed")
    return str(failed) if isinstance(failed, str) else None


def write_failed_analysis(outputs: Sequence[Path], summary: Path, message: str) -> None:
    """The analysis outputs of a variant whose solver failed: empty tables and a summary that
    says why (the compare reports the row as failed)."""
    for out in outputs:
        with atomic.output(Path(out)) as tmp:
            tmp.write_text("")
    atomic.write_json(Path(summary), {"failed": message})


def cpu_seconds(paths: Sequence[Path | str]) -> float:
    """Total ``cpu_time`` of Snakemake benchmark files."""
    total = 0.0
    for p in paths:
        frame = pd.read_csv(p, sep="\t")
        if "cpu_time" not in frame or frame.empty:
            raise TradeoffError(f"{p}: not a Snakemake benchmark file (no cpu_time)")
        total += float(frame["cpu_time"].iloc[-1])
    return total


def recorded_cpu_seconds(rundirs: Sequence[Path | str]) -> float:
    """CPU-seconds of the solver in the runs' own per-step records (every leg since t = 0:
    the master rank's ExecutionTime x the ranks, ``processor*`` directories counted; 0 for a
    run without a record). A run resumed by a later workflow invocation keeps, per restart
    chunk, only its last job's benchmark file (a no-op of seconds for a chunk that was already
    complete); its record still holds every leg."""
    from . import cost
    from .runner import STEPS

    total = 0.0
    for rundir in map(Path, rundirs):
        files = sorted((rundir / "postProcessing" / STEPS).glob("*/steps.dat"))
        if not files:
            continue
        try:
            rec = cost.read_steps(files)
        except ValueError:  # only headers: no step recorded
            continue
        total += rec.cpu_s * max(1, len(list(rundir.glob("processor[0-9]*"))))
    return total


def solver_cpu_seconds(benchmarks: Sequence[Path | str], rundirs: Sequence[Path | str]) -> float:
    """The solver's CPU-seconds of a run: its benchmark files', or its per-step records'
    where they hold more (a run resumed over several invocations: see
    :func:`recorded_cpu_seconds`). The benchmarks also count the case's decomposition,
    reconstruction and MPI start-up, which the record leaves out."""
    return max(cpu_seconds(benchmarks), recorded_cpu_seconds(rundirs))


def _kappa_errors(ref: pd.DataFrame, var: pd.DataFrame) -> tuple[float, float]:
    """(max |dkappa|, max |dkappa| / reference half-width) over shared (method, n_p)."""
    keys = ["method", "direction", "n_p"]
    if ref.empty or var.empty or "kappa" not in ref or "kappa" not in var:
        return float("nan"), float("nan")
    m = ref.merge(var, on=keys, suffixes=("_ref", "_var"))
    for c in ("kappa_ref", "kappa_var", "kappa_lo_ref", "kappa_hi_ref"):
        m[c] = pd.to_numeric(m[c], errors="coerce")
    m = m[np.isfinite(m["kappa_ref"]) & np.isfinite(m["kappa_var"])]
    if m.empty:
        return float("nan"), float("nan")
    diff = (m["kappa_var"] - m["kappa_ref"]).abs()
    half = 0.5 * (m["kappa_hi_ref"] - m["kappa_lo_ref"])
    return float(diff.max()), float((diff / half.where(half > 0)).max())


def _curve_errors(ref: pd.DataFrame, var: pd.DataFrame) -> tuple[float, float, int]:
    """(rms, rms in reference half-widths, bins) of the Delta_f -> inf curve, over the bins
    reliable in both."""
    keys = ["method", "direction", "n_p", "phi_lo", "phi_hi"]
    if ref.empty or var.empty:
        return float("nan"), float("nan"), 0
    r = ref[ref["reliable"].astype(bool)]
    v = var[var["reliable"].astype(bool)]
    m = r.merge(v, on=keys, suffixes=("_ref", "_var"))
    if m.empty:
        return float("nan"), float("nan"), 0
    diff = m["intercept_var"] - m["intercept_ref"]
    half = 0.5 * (m["intercept_hi_ref"] - m["intercept_lo_ref"])
    scaled = diff / half.where(half > DEGENERATE * np.maximum(1.0, m["intercept_ref"].abs()))
    return (
        float(np.sqrt((diff**2).mean())),
        float(np.sqrt(np.nanmean(scaled**2))),
        len(m),
    )


def _width_curve_errors(ref: pd.DataFrame, var: pd.DataFrame) -> tuple[float, float, int]:
    """(rms, rms in reference half-widths, points) of the correction curves at the variant's
    filter widths: the reference interpolated linearly in Delta_f/d_p between its widths
    (no extrapolation), bins reliable in both, filters wider than one cell (the one-cell
    filter is 1 by identity in the solver's convention: a check, not a coarse-grid value)."""
    keys = ["method", "direction", "n_p", "phi_lo", "phi_hi"]
    if ref.empty or var.empty:
        return float("nan"), float("nan"), 0

    def usable(frame: pd.DataFrame) -> pd.DataFrame:
        ok = frame["reliable"].astype(bool) & np.isfinite(
            pd.to_numeric(frame["ratio"], errors="coerce")
        )
        if "filter_cells" in frame:  # the one-cell filter is the identity check, not a
            ok &= frame["filter_cells"] > 1  # coarse-grid correction: not compared
        return frame[ok]

    r, v = usable(ref), usable(var)
    diffs, scaled = [], []
    ref_groups = dict(tuple(r.groupby(keys)))
    for key, g in v.groupby(keys):
        rg = ref_groups.get(key)
        if rg is None or len(rg) == 0:
            continue
        rg = rg.sort_values("filter_dp")
        wr = rg["filter_dp"].to_numpy(float)
        for w, ratio in zip(
            g["filter_dp"].to_numpy(float), g["ratio"].to_numpy(float), strict=True
        ):
            if w < wr[0] - 1e-9 or w > wr[-1] + 1e-9:
                continue
            at = float(np.interp(w, wr, rg["ratio"].to_numpy(float)))
            half = float(np.interp(w, wr, 0.5 * (rg["ratio_hi"] - rg["ratio_lo"]).to_numpy(float)))
            diffs.append(ratio - at)
            # a degenerate interval (the one-cell filter, 1 by identity in the reference's
            # convention): an absolute error there, but no unit to measure it in
            scaled.append((ratio - at) / half if half > DEGENERATE * max(1.0, abs(at)) else np.nan)
    if not diffs:
        return float("nan"), float("nan"), 0
    d = np.asarray(diffs)
    return float(np.sqrt((d**2).mean())), float(np.sqrt(np.nanmean(np.square(scaled)))), len(d)


def compare(
    reference: Path,
    variant_dirs: Mapping[str, Path],
    costs: Mapping[str, tuple[float, float]],
    kinds: Mapping[str, str],
    knobs: Mapping[str, str],
    form: str = "B",
    failed: Mapping[str, str] | None = None,
    forms: Mapping[str, str] | None = None,
) -> pd.DataFrame:
    """One row per setting (the reference first): cost and error against the reference.

    ``failed`` maps a variant whose solver stalled or died to ``"stalled: <message>"`` (or
    ``"died: ..."``): that is its row's ``status`` (``ok`` otherwise); the row keeps the CPU
    spent until then and its errors are NaN.

    ``reference`` and each variant dir hold ``kappa.csv`` and ``extrapolation.csv``; ``costs``
    maps a name (and ``"reference"``) to (solver, post-processing) CPU-seconds. Compared:
    the raw corrections (not divided by a baseline), each setting's normalised by Wen & Yu
    in its own form (``forms``: name -> "A" or "B", ``form`` for a name not in it; that of
    its resolved drag, ``stages.primary_form``: the authors' recomputed drag is model A
    whatever the solver's form), the row's ``form``."""
    forms = dict(forms or {})

    def read(d: Path, form: str) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
        def csv(name: str) -> pd.DataFrame:
            try:
                frame = pd.read_csv(Path(d) / name)
            except (pd.errors.EmptyDataError, FileNotFoundError):  # nothing fittable
                return pd.DataFrame()
            if "form" in frame:
                frame = frame[frame["form"] == form]
            if "baseline_divided" in frame:
                frame = frame[~frame["baseline_divided"].astype(bool)]
            return frame

        return csv("kappa.csv"), csv("extrapolation.csv"), csv("corrections.csv")

    ref_k, ref_e, ref_c = read(reference, forms.get("reference", form))
    ref_cost = sum(costs["reference"])
    rows = []
    for name, d in [("reference", reference), *variant_dirs.items()]:
        k, e, c = read(d, forms.get(name, form))
        dk, dk_s = _kappa_errors(ref_k, k)
        rms, rms_s, bins = _curve_errors(ref_e, e)
        wrms, wrms_s, points = _width_curve_errors(ref_c, c)
        solver, post = costs[name]
        message = (failed or {}).get(name)
        rows.append(
            {
                "setting": name,
                "knob": knobs.get(name, "reference scene"),
                "kind": kinds.get(name, "reference"),
                "status": str(message) if message else "ok",
                "form": forms.get(name, form),
                "solver_cpu_s": solver,
                "post_cpu_s": post,
                "cost_ratio": (solver + post) / ref_cost if ref_cost > 0 else float("nan"),
                "kappa_abs_error": dk,
                "kappa_error_in_ref_halfwidths": dk_s,
                "curve_rms_error": rms,
                "curve_error_in_ref_halfwidths": rms_s,
                "curve_bins": bins,
                "width_curve_rms_error": wrms,
                "width_curve_error_in_ref_halfwidths": wrms_s,
                "width_curve_points": points,
            }
        )
    return pd.DataFrame(rows)


def worst_error(row: Any) -> float:
    """The largest of the measurable errors of a row, in reference half-widths (NaN: none)."""
    values = [
        row.kappa_error_in_ref_halfwidths,
        row.curve_error_in_ref_halfwidths,
        row.width_curve_error_in_ref_halfwidths,
    ]
    finite = [float(v) for v in values if np.isfinite(v)]
    return max(finite) if finite else float("nan")


def verdicts(table: pd.DataFrame) -> list[str]:
    """Plain sentences: which knobs are cheap in accuracy and which are expensive."""
    out = []
    ref_kappa = bool(np.isfinite(table.iloc[0].kappa_error_in_ref_halfwidths))
    for row in table.iloc[1:].itertuples():
        err = worst_error(row)
        status = str(getattr(row, "status", "ok"))
        if status != "ok":
            first = status.split(". ")[0]  # the message's first sentence: what, where, when
            out.append(
                f"{row.setting} ({row.knob}): the solver {_failure_word(status)} after "
                f"{100 * row.cost_ratio:.0f} % of the reference's CPU: no result to compare "
                f"({first})"
            )
            continue
        if not np.isfinite(err):
            verdict = "no comparable kappa or reliable curve bin: error not measurable here"
        elif err <= 1.0:
            verdict = "within the reference's own 95 % uncertainty"
        else:
            verdict = f"{err:.1f}x the reference's 95 % half-width away"
        saving = 1.0 - row.cost_ratio
        if saving > 0:
            cost_word = f"saves {100 * saving:.0f} %"
        else:
            cost_word = f"costs {-100 * saving:.0f} % more"
        if ref_kappa and np.isfinite(err) and not np.isfinite(row.kappa_error_in_ref_halfwidths):
            verdict += " (on the curves alone: no kappa to compare)"
        ref_form, own = str(getattr(table.iloc[0], "form", "")), str(getattr(row, "form", ""))
        if own and own != ref_form:  # e.g. the recomputed drag is model A on a model-B solver
            verdict += (
                f" (its corrections over Wen & Yu model {own}, its drag's; the reference's "
                f"over {ref_form})"
            )
        out.append(f"{row.setting} ({row.knob}): {cost_word} CPU; {verdict}")
    return out


def _failure_word(status: str) -> str:
    """``stalled`` or ``died``: the kind a failed row's status starts with."""
    return status.split(":", 1)[0]


def plot(table: pd.DataFrame, out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import matplotlib.transforms

    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    ref_kappa = bool(np.isfinite(table.iloc[0].kappa_error_in_ref_halfwidths))
    for row in table.itertuples():
        err = worst_error(row)
        y = 0.0 if row.setting == "reference" else err
        marker = "*" if row.setting == "reference" else "o"
        status = str(getattr(row, "status", "ok"))
        if not np.isfinite(y):
            word = _failure_word(status) if status != "ok" else "n/a"
            ax.scatter([row.cost_ratio], [0.0], marker="x", color="grey")
            ax.annotate(
                f"{row.setting} ({word})",
                (row.cost_ratio, 0.0),
                fontsize=8,
                xytext=(4, 4),
                textcoords="offset points",
                color="grey",
            )
            continue
        ax.scatter([row.cost_ratio], [y], marker=marker, s=80 if marker == "*" else 30)
        if row.setting == "reference":
            ax.annotate(
                row.setting,
                (row.cost_ratio, y),
                fontsize=8,
                xytext=(4, -12),
                textcoords="offset points",
            )
            continue
        # a variant without the reference's kappa is placed by its curves alone: say so
        no_kappa = ref_kappa and not np.isfinite(row.kappa_error_in_ref_halfwidths)
        label = f"{row.setting} (no kappa)" if no_kappa else row.setting
        ax.annotate(
            label, (row.cost_ratio, y), fontsize=8, xytext=(4, 4), textcoords="offset points"
        )
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_xscale("log")
    lo, hi = ax.get_xlim()
    # room for the labels of the costliest points: a fifth of the span in decades, from a
    # factor 1.15 (settings that all cost about the reference's) to 2 (a span of decades)
    hi *= min(2.0, max(1.15, (hi / lo) ** 0.2))
    ax.set_xlim(lo, hi)
    candidates = (0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20)
    if hi / lo < 3:  # a narrow span: finer ticks
        candidates = (0.5, 0.6, 0.7, 0.8, 0.9, 1, 1.1, 1.2, 1.5, 2)
    ticks = [t for t in candidates if lo <= t <= hi]
    if len(ticks) < 3:  # e.g. 0.2-1.2: 0.5 and 1 alone leave the cheap end unlabelled
        finer = (0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 10)
        ticks = [t for t in finer if lo <= t <= hi]
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    # outside the axes, at the line's height: clear of every point
    ax.text(1.01, 1.0, "reference\n95 %\nhalf-width", va="center", ha="left", fontsize=7,
            transform=matplotlib.transforms.blended_transform_factory(ax.transAxes,
                                                                      ax.transData))  # fmt: skip
    ax.set_xlabel("CPU cost relative to the reference")
    ax.set_ylabel("error / reference 95 % half-width\n(worst of kappa and the curves)")
    ax.set_ylim(bottom=-0.08 * max(1.0, ax.get_ylim()[1]))
    ax.set_title("speed against accuracy, one knob at a time")
    with atomic.output(out) as tmp:
        fig.savefig(tmp, dpi=130, format="png")
    plt.close(fig)
    return out


def write_report(table: pd.DataFrame, figure: Path, out: Path, scene: str) -> Path:
    import base64
    import html

    png = base64.b64encode(Path(figure).read_bytes()).decode()
    fmt = {c: "{:.3g}".format for c in table.columns if table[c].dtype.kind == "f"}
    body = table.to_html(index=False, formatters=fmt, na_rep="n/a", border=0)
    items = "".join(f"<li>{html.escape(v)}</li>" for v in verdicts(table))
    text = f"""<!doctype html><html><head><meta charset="utf-8">
<title>coarsedrag tradeoff: {html.escape(scene)}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto}}
table{{border-collapse:collapse;font-size:0.9em}}
td,th{{padding:3px 8px;border-bottom:1px solid #ccc}}
</style></head><body>
<h1>Speed against accuracy: scene {html.escape(scene)}</h1>
<p>One knob at a time against the scene itself. Cost: CPU-seconds from Snakemake benchmark
files (solver = generation + run + conversion; post = filtering). Error: against the reference,
on kappa, on the Δf→∞ correction curve and on the curves at the variant's filter widths (the
reference interpolated in Δf), in units of the reference's 95 % half-width.</p>
<ul>{items}</ul>
<img src="data:image/png;base64,{png}" alt="cost against error">
{body}
</body></html>
"""
    with atomic.output(out) as tmp:
        tmp.write_text(text)
    return Path(out)


def knob_text(overrides: Mapping[str, Any]) -> str:
    def flat(d: Mapping[str, Any], prefix: str = "") -> list[str]:
        out = []
        for k, v in d.items():
            if isinstance(v, Mapping):
                out += flat(v, f"{prefix}{k}.")
            else:
                out.append(f"{prefix}{k} = {v}")
        return out

    return ", ".join(flat(overrides))


def _first(paths: Sequence[str], k: int) -> list[str]:
    """Benchmark files of snapshots 001..k (names <k>.tsv) of every case."""
    return [p for p in paths if Path(p).stem.isdigit() and int(Path(p).stem) <= k]


def compare_stage(inputs: Any, cfg: Mapping[str, Any], outputs: Any) -> pd.DataFrame:
    """The ``tradeoff_compare`` rule: costs from the benchmark files, errors from the analyses."""
    from . import stages

    kinds = variants(cfg)
    overrides = all_variants(cfg)
    results = Path("results") / str(cfg["scene"])
    cases = [case.name for case in config.cases(cfg)]
    gen = cpu_seconds(inputs.ref_generate)
    run = solver_cpu_seconds(inputs.ref_run, [results / "runs" / c for c in cases])
    convert, filt = list(inputs.ref_convert), list(inputs.ref_filter)
    costs = {"reference": (gen + run + cpu_seconds(convert), cpu_seconds(filt))}
    from .cases.plan import plan_case

    ref_plan = plan_case(config.cases(cfg)[0], cfg)  # the schedule is the scene's, not a case's
    warm, n = ref_plan.warmup_intervals, ref_plan.snapshots
    for name, kind in kinds.items():
        post = cpu_seconds([inputs[f"filter_{name}"]])
        if kind == "run":
            vcases = config.cases(variant_config(cfg, name))
            runs = [results / "tradeoff" / name / "runs" / c.name for c in vcases]
            costs[name] = (solver_cpu_seconds([inputs[f"run_{name}"]], runs), post)
        elif kind == "filter":
            costs[name] = (costs["reference"][0], post)
        else:
            k = int(variant_config(cfg, name)["schedule"]["snapshots"])
            solver = (gen + run) * (warm + k) / (warm + n) + cpu_seconds(_first(convert, k))
            costs[name] = (solver, cpu_seconds(_first(filt, k)))
    dirs = {name: Path(inputs[f"analysis_{name}"]).parent for name in kinds}
    failed = {}
    for name in kinds:
        message = json.loads(Path(inputs[f"summary_{name}"]).read_text()).get("failed")
        if message:
            failed[name] = str(message)
    table = compare(
        Path(inputs.reference[0]).parent,
        dirs,
        costs,
        kinds,
        {name: knob_text(overrides[name]) for name in kinds},
        form=stages.primary_form(cfg),
        failed=failed,
        forms={name: stages.primary_form(variant_config(cfg, name)) for name in kinds},
    )
    with atomic.output(outputs.table) as tmp:
        table.to_csv(tmp, index=False)
    plot(table, Path(outputs.figure))
    write_report(table, Path(outputs.figure), Path(outputs.html), str(cfg["scene"]))
    return table
