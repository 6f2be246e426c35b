"""One function per workflow stage; the Snakemake scripts only call these.

Every stage writes its outputs atomically (temporary name, then rename).
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import atomic, binning, coarsening, config, packing, plotting, snapshot
from .cases import cfdem, dpmfoam, plan
from .readers import openfoam


def _atomic_dir(target: Path) -> Path:
    tmp = target.with_name(f".{target.name}.part-{os.getpid()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    return tmp


def generate_case(cfg: Mapping[str, Any], name: str, outdir: Path, log=sys.stderr) -> Path:
    """Write the solver case of ``name`` (a case id of the scene) to ``outdir``.

    dpmfoam/mppic: the particles are packed now (LIGGGHTS or numpy). cfdem: the case
    carries its own ``DEM/in.liggghts_init``, run on the cluster as the first step of the
    job (packing 31 million particles belongs there, not on the submitting machine)."""
    case = config.case_by_name(cfg, name)
    backend = cfg["backend"]
    p = plan.plan_case(case, cfg)
    log.write(p.describe() + "\n")
    from . import cost, scene

    for warning in scene.warnings(cfg):
        log.write(f"warning: {warning}\n")

    log.write(cost.estimate(case, cfg, p).describe() + "\n")
    tmp = _atomic_dir(Path(outdir))
    if backend == "cfdem":
        cfdem.write_case(case, cfg, p, tmp)
        every, dt_dem = cfdem.dem_steps(p)
        log.write(f"DEM step {dt_dem:.4g} s, coupled every {every} DEM steps\n")
    else:
        x = initial_positions(case, cfg, tmp / "packing")
        log.write(f"packed {len(x)} particles ({cfg['solver'].get('packing', 'liggghts')})\n")
        dpmfoam.write_case(case, cfg, p, tmp, x, collisions=backend == "dpmfoam")
    if Path(outdir).exists():
        shutil.rmtree(outdir)
    os.replace(tmp, outdir)
    return Path(outdir)


def initial_positions(case: config.Case, cfg: Mapping[str, Any], workdir: Path):
    """The configured packer's positions for ``case`` (LIGGGHTS writes its files in workdir)."""
    seed = int(cfg["solver"]["seed"])
    if cfg["solver"].get("packing", "liggghts") == "random":
        return packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=seed)
    return packing.liggghts_packing(
        case.n_particles, case.lengths, case.d_p, workdir, case.material, seed=seed
    )


def simulate(
    template: Path,
    rundir: Path,
    log: Path,
    done: Path,
    tasks: int,
    mpi: str,
    until: float | None = None,
) -> None:
    """Run (or resume) the case, to its end or to the end of one restart chunk."""
    from .runner import run_case

    summary = run_case(template, rundir, log, tasks=tasks, mpi=mpi, until=until)
    atomic.write_json(done, summary)


def finish_run(chunks: Sequence[Path], out: Path) -> None:
    """The run's summary from its chunks' summaries (the last one must be complete)."""
    parts = [json.loads(Path(c).read_text()) for c in chunks]
    last = parts[-1]
    if not last.get("complete", True):
        raise RuntimeError(f"{chunks[-1]}: the last chunk did not reach the end time")
    from . import runner

    summary = {**last, "chunks": len(parts)}
    seen = [float(p["courant_max"]) for p in parts if p.get("courant_max") is not None]
    summary["courant_max"] = max(seen) if seen else None
    if "rundir" in last:
        summary["mixture_momentum"] = runner.momentum_summary(Path(str(last["rundir"])))
    atomic.write_json(out, summary)


def snapshot_time(meta: Mapping[str, Any], key: str | int) -> float:
    """The time of snapshot ``key``: ``"003"`` (or 3) the third snapshot, ``"b01"`` the first
    baseline snapshot."""
    text = str(key)
    kind, number = (
        ("baseline_times", text[1:]) if text.startswith("b") else ("snapshot_times", text)
    )
    times = list(meta.get(kind, []))
    k = int(number)
    if not 1 <= k <= len(times):
        raise ValueError(
            f"no snapshot {text!r}: the run has {len(times)} {kind.split('_')[0]} times"
        )
    return float(times[k - 1])


def baseline_keys(cfg: Mapping[str, Any], case: config.Case) -> list[str]:
    """The baseline snapshots of ``case`` (none for cfdem, whose Allrun writes on its own)."""
    if cfg["backend"] == "cfdem":
        return []
    return [f"b{k:02d}" for k in range(1, plan.plan_case(case, cfg).baseline_count + 1)]


def convert(rundir: Path, key: str | int, out: Path, scene: str) -> Path:
    """Snapshot ``key`` (``"003"``: the third; ``"b01"``: the first baseline one) of a
    finished run to the contract's HDF5."""
    from . import checks

    meta = openfoam.case_metadata(rundir)
    when = snapshot_time(meta, key)
    if meta.get("backend") == "cfdem":
        from .readers import cfdem as cfdem_reader

        snap = cfdem_reader.read_snapshot(rundir, when)
        model = "A"
    else:
        snap = openfoam.read_snapshot(rundir, when)
        model = "B"
    # neither solver writes the drag alone per particle: recompute it as the solver does
    interpolation = str(meta.get("interpolation", "cell"))
    snap.f_drag = checks.solver_drag(snap, interpolation, model)
    snap.extra_attrs.update(
        {
            "scene": scene,
            "case": str(meta["case"]),
            "snapshot": str(key),
            "drag_form": model,
            "interpolation": interpolation,
        }
    )
    return snapshot.write(out, snap)


def convention(cfg: Mapping[str, Any], snap: snapshot.Snapshot) -> coarsening.Convention:
    """The analysis convention of ``cfg`` for ``snap`` (method.md "Which resolved quantities")."""
    ana = cfg["analysis"]
    return coarsening.convention_for(
        snap,
        ana.get("resolved_force", "solver"),
        mapping=ana.get("mapping", "kernel"),
        filtered_interpolation=ana.get("filtered_interpolation", "consistent"),
    )


def filter_snapshot(path: Path, cfg: Mapping[str, Any], out: Path) -> pd.DataFrame:
    """Every configured method and width of one snapshot -> the additive binned table."""
    ana = cfg["analysis"]
    snap = snapshot.read(path)
    cell_dp = float(snap.spacing[0] / snap.d_p)
    edges = binning.bin_edges(ana["phi_bin_width"], ana["phi_bin_max"])
    dirs = tuple(ana["directions"])
    try:
        state = coarsening.grid_state(snap, convention(cfg, snap))
    except coarsening.MissingDragError as err:
        raise coarsening.MissingDragError(f"{path}: {err}") from None
    tables = []
    for width in ana["filter_cells"]:
        samples = coarsening.eulerian(snap, width, dirs, state=state)
        tables.append(binning.bin_samples(samples, edges, cell_dp, ana["min_slip"]))
    tables.append(
        coarsening.lagrangian_tables(
            snap,
            list(ana["filter_cells"]),
            edges,
            directions=dirs,
            parcel_sizes=tuple(ana["parcel_sizes"]),
            state=state,
            min_slip=ana["min_slip"],
            seed_fraction=ana["parcel_seed_fraction"],
            seed=ana["parcel_seed"],
        )
    )
    table = pd.concat(tables, ignore_index=True)
    _write_table(table, out, {**state.convention.describe(), "estimator_sums": "all three"})
    return table


def aggregate(paths: Sequence[Path], out: Path) -> pd.DataFrame:
    table = binning.combine(pd.read_parquet(p) for p in paths)
    _write_table(table, out)
    return table


def group_name(d_p: float) -> str:
    """Cases of one particle size (one Froude number) are analysed together."""
    return f"d{d_p * 1e6:g}"


def primary_form(cfg: Mapping[str, Any]) -> str:
    """The Wen & Yu form the figures normalise by, unless configured: that of the resolved
    drag, so that a one-cell filter gives 1 — the fine solver's under ``analysis.
    resolved_force: solver`` (A for CFDEM, B for DPMFoam/MPPICFoam), model A under the
    authors' ``recomputed`` convention (its drag is Wen & Yu model A whatever the solver)."""
    choice = cfg["analysis"].get("drag_form", "solver")
    if choice != "solver":
        return str(choice)
    if cfg["analysis"].get("resolved_force", "solver") == "recomputed":
        return "A"
    return "A" if cfg["backend"] == "cfdem" else "B"


FORM_NAMES = {
    "A": "Wen & Yu model A (eps^-1.65: the paper's, CFDEM's)",
    "B": "Wen & Yu model B (eps^-2.65: OpenFOAM's WenYuDrag, DPMFoam/MPPICFoam)",
}


def formulation(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """What the coefficients measure, for the summary and the report."""
    ana = cfg["analysis"]
    solver = ana.get("resolved_force", "solver")
    model_a = cfg["backend"] == "cfdem"
    return {
        "resolved_force": solver,
        "resolved": (
            "the drag the solver applied: particles/f_drag per particle, sum f_drag / V_cell "
            "per cell; the solver's phi; u_s from the particles in each cell"
            if solver == "solver"
            else "the authors' convention: phi and u_s re-mapped with the "
            f"{ana.get('mapping', 'kernel')} kernel, Wen & Yu model A recomputed with "
            "kernel-weighted gas values at each particle"
        ),
        "solver_form": "A" if model_a else "B",
        "pressure_terms": (
            "explicit (model A: -V_p dp|i + V_p d<p>|i, -<phi dp> + phi_f d<p>)"
            if model_a
            else "none resolved (model B: the particles feel no pressure-gradient force)"
        ),
        "filtered_interpolation": ana.get("filtered_interpolation", "consistent"),
        "estimator": ana.get("estimator", "force_ratio"),
        "figures_form": primary_form(cfg),
        "forms": FORM_NAMES,
    }


def baseline_table(
    tables: Mapping[str, Sequence[pd.DataFrame]],
    estimator: str,
    *,
    n_boot: int = 400,
    seed: int = 1,
) -> tuple[pd.DataFrame, np.ndarray]:
    """The self-induced-velocity baseline B(Delta_f) per (method, form, direction, n_p,
    width) from early, still homogeneous snapshots: the estimator over every phi bin
    together, with the spread of its per-snapshot values; and its bootstrap replicates
    (rows x n_boot, the baseline snapshots resampled), so that dividing by B carries B's
    uncertainty into the divided corrections' intervals."""
    from . import fitting

    frames = [t for snaps in tables.values() for t in snaps]
    keys = ["method", "form", "direction", "n_p", "filter_cells", "filter_dp"]
    sums = ["sum_force", "sum_model_force", "sum_num", "sum_den", "sum_ratio", "n_used"]
    per = [
        t.groupby(keys, as_index=True)[list(fitting.RATIO_SUMS)].sum().sort_index() for t in frames
    ]
    index = per[0].index
    stacked = {c: np.stack([p[c].reindex(index, fill_value=0).to_numpy(float) for p in per], 1)
               for c in fitting.RATIO_SUMS}  # fmt: skip

    def value(weights: np.ndarray) -> np.ndarray:  # weights (snapshots, k) -> (rows, k)
        t = {c: stacked[c] @ weights for c in sums}
        with np.errstate(divide="ignore", invalid="ignore"):
            return {
                "force_ratio": t["sum_force"] / t["sum_model_force"],
                "coefficient_ratio": t["sum_num"] / t["sum_den"],
                "mean_ratio": t["sum_ratio"] / t["n_used"],
            }[estimator]

    n = len(per)
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, n, size=(n_boot, n))
    boot = np.zeros((n, n_boot))
    for r in range(n_boot):
        np.add.at(boot[:, r], picks[r], 1.0)
    out = index.to_frame(index=False)
    out["baseline"] = value(np.ones((n, 1)))[:, 0]
    each = value(np.eye(n))
    out["baseline_sd_snapshots"] = np.std(each, axis=1, ddof=1) if n > 1 else np.nan
    out["baseline_snapshots"] = n
    count = stacked["count"].sum(1)
    out["phi_mean"] = np.where(count > 0, stacked["sum_phi"].sum(1) / np.maximum(count, 1), np.nan)
    return out, value(boot)


def analyse(
    snapshot_tables: Mapping[str, Sequence[Path]],
    cfg: Mapping[str, Any],
    outdir: Path,
    summary_path: Path,
    *,
    n_boot: int = 400,
    baseline_tables: Mapping[str, Sequence[Path]] | None = None,
    beyond_path: Path | None = None,
) -> dict[str, Any]:
    """Corrections with intervals, Delta_f -> infinity limits and kappa per particle size,
    in both Wen & Yu forms; raw and divided by the self-induced-velocity baseline measured
    on the early snapshots (``baseline_tables``), where there are any.

    Writes ``corrections.csv``, ``extrapolation.csv``, ``kappa.csv`` (and ``baseline.csv``)
    to ``outdir`` and the machine-readable summary to ``summary_path``; with ``beyond_path``
    (the ``beyond`` stage's ``beyond.json``) the summary carries it under ``beyond``, with the
    kappa fitted here that its dynamic K is compared with.
    """
    from . import fitting

    ana = cfg["analysis"]
    estimator = ana.get("estimator", "force_ratio")
    groups: dict[str, dict[str, list[pd.DataFrame]]] = {}
    for name, paths in snapshot_tables.items():
        case = config.case_by_name(cfg, name)
        groups.setdefault(group_name(case.d_p), {})[name] = [pd.read_parquet(p) for p in paths]
    base_groups: dict[str, dict[str, list[pd.DataFrame]]] = {}
    for name, paths in (baseline_tables or {}).items():
        if paths:
            case = config.case_by_name(cfg, name)
            base_groups.setdefault(group_name(case.d_p), {})[name] = [
                pd.read_parquet(p) for p in paths
            ]
    corr_all, ext_all, kap_all, base_all = [], [], [], []
    keys = ["method", "form", "direction", "n_p", "filter_cells"]
    for group, tables in sorted(groups.items()):
        case = config.case_by_name(cfg, next(iter(tables)))
        st = fitting.stack(tables)
        corr, reps = fitting.correction_table(
            st,
            n_boot=n_boot,
            min_count=ana["min_bin_count"],
            estimator=estimator,
            max_width=ana["max_interval_width"],
        )
        variants = [(False, corr, reps)]
        if group in base_groups:
            base, base_reps = baseline_table(base_groups[group], estimator, n_boot=n_boot)
            at = (
                corr[keys]
                .merge(base[keys].assign(_b=np.arange(len(base))), on=keys, how="left")["_b"]
                .to_numpy()
            )
            found = ~np.isnan(at.astype(float))
            b = np.full(len(corr), np.nan)
            b[found] = base["baseline"].to_numpy()[at[found].astype(int)]
            b_reps = np.full((len(corr), reps.shape[1]), np.nan)
            b_reps[found] = base_reps[at[found].astype(int)]
            corr["baseline"] = b
            corr["ratio_over_baseline"] = corr["ratio"] / b
            # the divided corrections: their replicates divide by B's own (the baseline
            # snapshots resampled), so the interval carries B's uncertainty too
            divided = corr.copy()
            divided["ratio"] = corr["ratio"] / b
            div_reps = reps / b_reps
            interval = fitting.Interval(
                corr["tau_int"].to_numpy(float), int(corr["snapshots"].iloc[0])
            )
            divided["ratio_lo"], divided["ratio_hi"] = interval.bounds(
                divided["ratio"].to_numpy(float), div_reps
            )
            corr["ratio_over_baseline_lo"] = divided["ratio_lo"]
            corr["ratio_over_baseline_hi"] = divided["ratio_hi"]
            variants.append((True, divided, div_reps))
            base.insert(0, "group", group)
            base_all.append(base)
        for divided_flag, c, r in variants:
            ext = fitting.extrapolate(c, r)
            kap = fitting.fit_kappa(ext, r, fitting.interval_of(c, 0.95), phi_max=ana["phi_max"])
            for frame in (ext, kap):
                frame.insert(0, "baseline_divided", divided_flag)
                frame.insert(0, "Fr_p", case.froude)
                frame.insert(0, "d_p", case.d_p)
                frame.insert(0, "group", group)
            ext_all.append(ext.drop(columns=["_rows"], errors="ignore"))
            kap_all.append(kap)
        corr.insert(0, "Fr_p", case.froude)
        corr.insert(0, "d_p", case.d_p)
        corr.insert(0, "group", group)
        corr_all.append(corr)
    outdir = Path(outdir)
    corr_df = pd.concat(corr_all, ignore_index=True)
    ext_df = pd.concat(ext_all, ignore_index=True)
    kap_df = pd.concat(kap_all, ignore_index=True) if kap_all else pd.DataFrame()
    base_df = pd.concat(base_all, ignore_index=True) if base_all else pd.DataFrame()
    for frame, name in (
        (corr_df, "corrections"),
        (ext_df, "extrapolation"),
        (kap_df, "kappa"),
        (base_df, "baseline"),
    ):
        _write_csv(frame, outdir / f"{name}.csv")
    from . import scene

    measured = bool(corr_df["tau_measured"].all())
    n_snap = int(corr_df["snapshots"].min())
    interval_note = (
        "95 %: snapshot bootstrap, sd inflated by sqrt(2 tau_int) with tau_int measured per "
        "bin (never below the box-wide force ratio's), Student t; no interval below 2 "
        "degrees of freedom"
    )
    if not measured:
        interval_note += (
            f"; NOTE: {n_snap} snapshot(s) per case are too few to measure a correlation time "
            f"(at least {fitting.MIN_SNAPSHOTS_FOR_TAU} needed), so the intervals assume "
            "independent snapshots (tau_int = 0.5) and are optimistic"
        )
    has_baseline = not base_df.empty
    summary = {
        "scene": cfg["scene"],
        "purpose": cfg.get("purpose", "demo"),
        "physics": scene.physics_summary(cfg),
        "warnings": scene.warnings(cfg),
        "formulation": formulation(cfg),
        "estimator": {
            "force_ratio": "sum F / sum beta_WY(phi_f, w~) w~ (robust where w~ changes sign)",
            "coefficient_ratio": "sum (F / w~) / sum beta_WY(phi_f, w~) (the paper's)",
            "mean_ratio": "mean of per-sample F / (beta_WY w~) (the authors' code)",
            "primary": estimator,
        },
        "interval": interval_note,
        "tau_measured": measured,
        "reliability": (
            f"a bin is reliable with at least {ana['min_bin_count']} independent filter "
            "volumes (samples x (cell / Delta_f)^3; particle samples as the cells they fill)"
        ),
        "baseline": {
            "measured": has_baseline,
            "what": (
                "the correction of early, still homogeneous snapshots (t <= 0.3 tau_p): the "
                "self-induced velocity of point-particle CFD-DEM, not clusters"
            ),
            "compared_with_paper": (
                "kappa of the corrections divided by the baseline (baseline_divided = true)"
                if has_baseline
                else "kappa of the raw corrections (no baseline snapshots in this scene)"
            ),
            "values": _records(base_df),
        },
        "phi_max": ana["phi_max"],
        "kappa": _records(kap_df),
        "extrapolation": _records(ext_df),
        "corrections": _records(corr_df[corr_df["n_used"] > 0]),
    }
    if beyond_path is not None:
        from . import beyond

        extra = json.loads(Path(beyond_path).read_text())
        extra["dynamic_kappa"]["fitted_kappa"] = beyond.fitted_kappa(summary, extra["form"])
        summary["beyond"] = extra
    atomic.write_json(summary_path, summary)
    return summary


def _records(frame: pd.DataFrame) -> list[dict[str, Any]]:
    clean = frame.astype(object).where(pd.notna(frame), None)
    return [
        {k: (v.item() if hasattr(v, "item") else v) for k, v in row.items()}
        for row in clean.to_dict(orient="records")
    ]


def figures(analysis_dir: Path, cfg: Mapping[str, Any], outdir: Path) -> list[Path]:
    """The paper's Figs. 3-5 and 7-9 for every particle size, from the analysis tables."""
    ana = cfg["analysis"]
    corr = pd.read_csv(Path(analysis_dir) / "corrections.csv")
    ext = pd.read_csv(Path(analysis_dir) / "extrapolation.csv")
    kap_path = Path(analysis_dir) / "kappa.csv"
    kap = pd.read_csv(kap_path) if kap_path.stat().st_size > 1 else pd.DataFrame()
    for frame in (ext, kap):  # an empty CSV reads back as text columns
        for col in frame.columns:
            if col not in (
                "group", "method", "form", "direction", "widths_dp", "reliable",
                "baseline_divided", "weighting",
            ):  # fmt: skip
                frame[col] = pd.to_numeric(frame[col])
        for col in ("reliable", "baseline_divided"):
            if col in frame:
                frame[col] = frame[col].astype(str).str.lower().isin(["true", "1"])
    # the figures show one Wen & Yu form (both are in the CSVs and the summary); the limit
    # figures the kappa that is compared with the paper (baseline-divided where measured)
    form = primary_form(cfg)
    corr = corr[corr["form"] == form]
    ext, kap = ext[ext["form"] == form], kap[kap["form"] == form] if len(kap) else kap
    ext_raw = ext[~ext["baseline_divided"].astype(bool)]

    def chosen(frame: pd.DataFrame) -> pd.DataFrame:
        """Per group: the baseline-divided rows where the group has a baseline, else raw."""
        if frame.empty:
            return frame
        flag = frame["baseline_divided"].astype(bool)
        has = flag.groupby(frame["group"]).transform("any")
        return frame[flag == has]

    ext, kap = chosen(ext), chosen(kap) if len(kap) else kap
    divided = bool(ext["baseline_divided"].astype(bool).any())
    form_label = f"Wen & Yu model {form}" + (", / self-induced baseline" if divided else "")
    outdir = Path(outdir)
    made = []
    for group, g in corr.groupby("group"):
        case = next(c for c in config.cases(cfg) if group_name(c.d_p) == group)
        label = rf"$d_p$ = {case.d_p * 1e6:g} µm, Fr$_p$ = {case.froude:.1f}; model {form}"
        for method in ("eulerian", "lagrangian"):
            png = outdir / f"{group}_{method}.png"
            plotting.correction_vs_phi(
                g,
                method,
                png,
                v_t=case.v_t,
                d_p=case.d_p,
                gravity=case.material.gravity,
                title=f"{plotting.METHOD_TITLES[method]}\n{label}",
            )
            made.append(png)
        widths = sorted(g["filter_cells"].unique())
        pick = sorted({min(widths, key=lambda w: abs(w * case.cell_dp - t)) for t in (21, 39)})
        png = outdir / f"{group}_parcel.png"
        plotting.parcel_vs_phi(g, pick, png, title=f"Parcels and Eulerian\n{label}")
        made.append(png)
        png = outdir / f"{group}_width.png"
        plotting.correction_vs_width(g, ext_raw[ext_raw["group"] == group], png, title=label)
        made.append(png)
        png = outdir / f"{group}_limit.png"
        plotting.limit_vs_phi(
            ext[ext["group"] == group],
            kap[kap["group"] == group] if len(kap) else kap,
            png,
            phi_max=ana["phi_max"],
            title=rf"$\Delta_f \to \infty$: {label}" + ("; / baseline" if divided else ""),
        )
        made.append(png)
    png = outdir / "limits.png"
    plotting.limits_by_froude(ext, kap, png, phi_max=ana["phi_max"], subtitle=form_label)
    made.append(png)
    return made


def _write_csv(table: pd.DataFrame, out: Path) -> None:
    with atomic.output(out) as tmp:
        table.to_csv(tmp, index=False)


def _write_table(table: pd.DataFrame, out: Path, meta: Mapping[str, Any] | None = None) -> None:
    """The binned table as Parquet; ``meta`` (the formulation) goes into the file's schema
    metadata under ``coarsedrag`` (read it with :func:`table_metadata`)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrow = pa.Table.from_pandas(table, preserve_index=False)
    if meta is not None:
        extra = {b"coarsedrag": json.dumps(dict(meta)).encode()}
        arrow = arrow.replace_schema_metadata({**(arrow.schema.metadata or {}), **extra})
    with atomic.output(out) as tmp:
        pq.write_table(arrow, tmp)


def table_metadata(path: Path) -> dict[str, Any]:
    """The formulation a binned table was made with (empty for older tables)."""
    import pyarrow.parquet as pq

    raw = (pq.read_schema(path).metadata or {}).get(b"coarsedrag")
    return json.loads(raw) if raw else {}


def picture(path: Path, out: Path, cfg: Mapping[str, Any], name: str) -> Path:
    """The Fig. 2-style picture of one snapshot."""
    from . import pictures

    snap = snapshot.read(path)
    case = config.case_by_name(cfg, name)
    title = (
        rf"{name}: $d_p$ = {case.d_p * 1e6:g} µm, $\langle\phi\rangle$ = {case.phi:g}, "
        f"t = {snap.time:.4g} s ({snap.time / case.tau_p:.2f} $\\tau_p$)"
    )
    return pictures.phi_picture(snap, out, title)


def check_case(
    paths: Sequence[Path],
    cfg: Mapping[str, Any],
    name: str,
    out_json: Path,
    out_png: Path,
    run_summary: Path | None = None,
) -> dict[str, Any]:
    """Steady state and momentum budget of one case, from its snapshots and (``run_summary``,
    the run's simulate/<case>.json) the solver's mixture-momentum series."""
    from . import checks

    case = config.case_by_name(cfg, name)
    snaps = [snapshot.read(p) for p in paths]
    momentum, courant = None, None
    if run_summary is not None:
        run = json.loads(Path(run_summary).read_text())
        momentum, courant = run.get("mixture_momentum"), run.get("courant_max")
    result = checks.case_checks(snaps, cfg["solver"]["interpolation"], momentum=momentum)
    out = result.to_dict()
    out["case"] = name
    out["courant_max"] = courant
    from . import structure

    series = [structure.heterogeneity(s) for s in snaps]
    out["heterogeneity"] = series
    out["message"] += structure.summary_line(series)
    if courant is not None and courant > checks.COURANT_LIMIT:
        out["message"] = (
            f"WARNING: the largest Courant number the solver printed was {courant:.3g}, above "
            f"{checks.COURANT_LIMIT:g} (clusters raise the slip: shorten solver.cfl); "
            + out["message"]
        )
    atomic.write_json(out_json, out)
    plotting.checks_figure(
        out["times"],
        out["slip_z"],
        out["drag_over_weight"],
        case.tau_p,
        out_png,
        title=f"{name}: {out['message'].split(';')[0][:120]}",
        momentum=momentum,
        heterogeneity=series,
    )
    return out
