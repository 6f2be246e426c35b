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

from . import binning, coarsening, config, packing, plotting, snapshot
from .cases import dpmfoam, plan
from .readers import openfoam


def _atomic_dir(target: Path) -> Path:
    tmp = target.with_name(f".{target.name}.part-{os.getpid()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    return tmp


def generate_case(cfg: Mapping[str, Any], name: str, outdir: Path, log=sys.stderr) -> Path:
    """Write the solver case of ``name`` (a case id of the scene) to ``outdir``."""
    case = config.case_by_name(cfg, name)
    backend = cfg["backend"]
    if backend not in ("dpmfoam", "mppic"):
        raise config.ConfigError(
            [
                f"backend {backend!r}: case generation for it is not available yet "
                "(use dpmfoam or mppic)"
            ]
        )
    p = plan.plan_case(case, cfg)
    log.write(p.describe() + "\n")
    x = packing.random_packing(case.n_particles, case.lengths, case.d_p, seed=cfg["solver"]["seed"])
    tmp = _atomic_dir(Path(outdir))
    dpmfoam.write_case(case, cfg, p, tmp, x, collisions=backend == "dpmfoam")
    if Path(outdir).exists():
        shutil.rmtree(outdir)
    os.replace(tmp, outdir)
    return Path(outdir)


def simulate(template: Path, rundir: Path, log: Path, done: Path, tasks: int, mpi: str) -> None:
    from .runner import run_case

    summary = run_case(template, rundir, log, tasks=tasks, mpi=mpi)
    _write_json(done, summary)


def convert(rundir: Path, index: int, out: Path, scene: str) -> Path:
    """Snapshot ``index`` (1-based) of a finished run to the contract's HDF5."""
    meta = openfoam.case_metadata(rundir)
    times = meta["snapshot_times"]
    assert isinstance(times, list)
    snap = openfoam.read_snapshot(rundir, float(times[index - 1]))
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


def figures(tables: Mapping[str, Path], cfg: Mapping[str, Any], outdir: Path) -> list[Path]:
    """Correction against phi_f per case and method."""
    ana = cfg["analysis"]
    made = []
    for name, path in tables.items():
        case = config.case_by_name(cfg, name)
        corr = binning.corrections(pd.read_parquet(path), ana["min_bin_count"])
        for method in ("eulerian", "lagrangian"):
            png = Path(outdir) / f"{name}_{method}.png"
            plotting.correction_vs_phi(
                corr,
                method,
                png,
                v_t=case.v_t,
                d_p=case.d_p,
                gravity=case.material.gravity,
                title=f"{plotting.METHOD_TITLES[method]}\n"
                rf"$d_p$ = {case.d_p * 1e6:g} µm, $\langle\phi\rangle$ = {case.phi:g}, "
                rf"Fr$_p$ = {case.froude:.1f}",
            )
            made.append(png)
        widest = max(ana["filter_cells"])
        png = Path(outdir) / f"{name}_parcel.png"
        plotting.parcel_vs_phi(
            corr,
            widest,
            png,
            title=rf"Parcels, $\Delta_f/d_p$ = {widest * case.cell_dp:g}: "
            rf"$d_p$ = {case.d_p * 1e6:g} µm, $\langle\phi\rangle$ = {case.phi:g}",
        )
        made.append(png)
    return made


def _write_table(table: pd.DataFrame, out: Path) -> None:
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.part-{os.getpid()}")
    table.to_parquet(tmp, index=False)
    os.replace(tmp, out)


def _write_json(out: Path, data: Mapping[str, Any]) -> None:
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.part-{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=2))
    os.replace(tmp, out)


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
