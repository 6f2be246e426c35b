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
    if "rundir" in last:
        summary["mixture_momentum"] = runner.momentum_summary(Path(str(last["rundir"])))
    atomic.write_json(out, summary)


def convert(rundir: Path, index: int, out: Path, scene: str) -> Path:
    """Snapshot ``index`` (1-based) of a finished run to the contract's HDF5."""
    from . import checks

    meta = openfoam.case_metadata(rundir)
    times = meta["snapshot_times"]
    assert isinstance(times, list)
    if meta.get("backend") == "cfdem":
        from .readers import cfdem as cfdem_reader

        snap = cfdem_reader.read_snapshot(rundir, float(times[index - 1]))
        model = "A"
    else:
        snap = openfoam.read_snapshot(rundir, float(times[index - 1]))
        model = "B"
    # neither solver writes the drag alone per particle: recompute it as the solver does
    snap.f_drag = checks.solver_drag(snap, str(meta.get("interpolation", "cell")), model)
    snap.extra_attrs.update({"scene": scene, "case": str(meta["case"]), "snapshot": index})
    return snapshot.write(out, snap)


def filter_snapshot(path: Path, cfg: Mapping[str, Any], out: Path) -> pd.DataFrame:
    """Every configured method and width of one snapshot -> the additive binned table."""
    ana = cfg["analysis"]
    snap = snapshot.read(path)
    cell_dp = float(snap.spacing[0] / snap.d_p)
    edges = binning.bin_edges(ana["phi_bin_width"], ana["phi_bin_max"])
    dirs = tuple(ana["directions"])
    state = coarsening.grid_state(snap, ana["mapping"])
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
            resolved=resolved_interpolation(cfg),
            min_slip=ana["min_slip"],
            seed_fraction=ana["parcel_seed_fraction"],
            seed=ana["parcel_seed"],
        )
    )
    table = pd.concat(tables, ignore_index=True)
    _write_table(table, out)
    return table


def resolved_interpolation(cfg: Mapping[str, Any]) -> str:
    """Interpolation of the resolved gas values at particles: the solver's unless overridden."""
    choice = cfg["analysis"].get("resolved_interpolation", "solver")
    if choice != "solver":
        return str(choice)
    solver = cfg.get("solver", {}).get("interpolation", "cell")
    return "cell" if solver == "cell" else "trilinear"


def aggregate(paths: Sequence[Path], out: Path) -> pd.DataFrame:
    table = binning.combine(pd.read_parquet(p) for p in paths)
    _write_table(table, out)
    return table


def group_name(d_p: float) -> str:
    """Cases of one particle size (one Froude number) are analysed together."""
    return f"d{d_p * 1e6:g}"


def analyse(
    snapshot_tables: Mapping[str, Sequence[Path]],
    cfg: Mapping[str, Any],
    outdir: Path,
    summary_path: Path,
    *,
    n_boot: int = 400,
) -> dict[str, Any]:
    """Corrections with intervals, Delta_f -> infinity limits and kappa per particle size.

    Writes ``corrections.csv``, ``extrapolation.csv`` and ``kappa.csv`` to ``outdir`` and the
    machine-readable summary to ``summary_path``.
    """
    from . import fitting

    ana = cfg["analysis"]
    groups: dict[str, dict[str, list[pd.DataFrame]]] = {}
    for name, paths in snapshot_tables.items():
        case = config.case_by_name(cfg, name)
        groups.setdefault(group_name(case.d_p), {})[name] = [pd.read_parquet(p) for p in paths]
    corr_all, ext_all, kap_all = [], [], []
    for group, tables in sorted(groups.items()):
        case = config.case_by_name(cfg, next(iter(tables)))
        st = fitting.stack(tables)
        corr, reps = fitting.correction_table(st, n_boot=n_boot, min_count=ana["min_bin_count"])
        ext = fitting.extrapolate(corr, reps)
        kap = fitting.fit_kappa(ext, reps, fitting.interval_of(corr, 0.95), phi_max=ana["phi_max"])
        for frame in (corr, ext, kap):
            frame.insert(0, "Fr_p", case.froude)
            frame.insert(0, "d_p", case.d_p)
            frame.insert(0, "group", group)
        corr_all.append(corr)
        ext_all.append(ext.drop(columns=["_rows"], errors="ignore"))
        kap_all.append(kap)
    outdir = Path(outdir)
    corr_df = pd.concat(corr_all, ignore_index=True)
    ext_df = pd.concat(ext_all, ignore_index=True)
    kap_df = pd.concat(kap_all, ignore_index=True) if kap_all else pd.DataFrame()
    for frame, name in ((corr_df, "corrections"), (ext_df, "extrapolation"), (kap_df, "kappa")):
        _write_csv(frame, outdir / f"{name}.csv")
    from . import scene

    summary = {
        "scene": cfg["scene"],
        "purpose": cfg.get("purpose", "demo"),
        "physics": scene.physics_summary(cfg),
        "warnings": scene.warnings(cfg),
        "estimator": "ratio of bin sums: sum(filtered coefficient) / sum(Wen-Yu, filtered values)",
        "interval": "95 %: snapshot bootstrap, sd inflated by sqrt(2 tau_int), Student t",
        "phi_max": ana["phi_max"],
        "kappa": _records(kap_df),
        "extrapolation": _records(ext_df),
        "corrections": _records(corr_df[corr_df["n_used"] > 0]),
    }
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
            if col not in ("group", "method", "direction", "widths_dp", "reliable"):
                frame[col] = pd.to_numeric(frame[col])
        if "reliable" in frame:
            frame["reliable"] = frame["reliable"].astype(bool)
    outdir = Path(outdir)
    made = []
    for group, g in corr.groupby("group"):
        case = next(c for c in config.cases(cfg) if group_name(c.d_p) == group)
        label = rf"$d_p$ = {case.d_p * 1e6:g} µm, Fr$_p$ = {case.froude:.1f}"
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
        plotting.correction_vs_width(g, ext[ext["group"] == group], png, title=label)
        made.append(png)
        png = outdir / f"{group}_limit.png"
        plotting.limit_vs_phi(
            ext[ext["group"] == group],
            kap[kap["group"] == group] if len(kap) else kap,
            png,
            phi_max=ana["phi_max"],
            title=rf"$\Delta_f \to \infty$: {label}",
        )
        made.append(png)
    png = outdir / "limits.png"
    plotting.limits_by_froude(ext, kap, png, phi_max=ana["phi_max"])
    made.append(png)
    return made


def _write_csv(table: pd.DataFrame, out: Path) -> None:
    with atomic.output(out) as tmp:
        table.to_csv(tmp, index=False)


def _write_table(table: pd.DataFrame, out: Path) -> None:
    with atomic.output(out) as tmp:
        table.to_parquet(tmp, index=False)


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
    momentum = None
    if run_summary is not None:
        momentum = json.loads(Path(run_summary).read_text()).get("mixture_momentum")
    result = checks.case_checks(snaps, cfg["solver"]["interpolation"], momentum=momentum)
    out = result.to_dict()
    out["case"] = name
    atomic.write_json(out_json, out)
    plotting.checks_figure(
        out["times"],
        out["slip_z"],
        out["drag_over_weight"],
        case.tau_p,
        out_png,
        title=f"{name}: {out['message'].split(';')[0][:120]}",
        momentum=momentum,
    )
    return out
