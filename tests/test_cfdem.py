"""The CFDEMcoupling backend: generated cases checked with the real OpenFOAM tools and the
real LIGGGHTS (CFDEMcoupling itself is not installable here), and LIGGGHTS output read
into snapshots that go through the analysis."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from coarsedrag import config, cost, filtering, foamdict, packing, runner, snapshot, stages
from coarsedrag.cases import cfdem, plan
from coarsedrag.readers import cfdem as cfdem_reader
from coarsedrag.readers import liggghts

from .conftest import needs_openfoam

pytestmark = [
    needs_openfoam,
    pytest.mark.solver,
    pytest.mark.skipif(shutil.which("liggghts") is None, reason="LIGGGHTS not installed"),
]
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe"]


def paper_scaled(phi: float = 0.3, tasks: int = 2) -> dict:
    """The paper scene shrunk to a 12 x 12 x 24 d_p box and a few steps."""
    cfg = config.load("paper")
    cfg["backend"] = "cfdem"  # the paper scene runs DPMFoam by default
    cfg["purpose"] = "validation"  # a shrunk box: not a closure (filters up to a third of it)
    cfg["domain"]["size_dp"] = [12, 12, 24]
    cfg["schedule"] = {"warmup_tau": 0.004, "snapshot_every_tau": 0.004, "snapshots": 2}
    cfg["analysis"]["filter_cells"] = [1, 3]
    cfg["analysis"]["parcel_sizes"] = [1, 8]
    cfg["solver"]["tasks"] = tasks
    cfg["cases"] = [{"d_p": 75.0e-6, "phi": phi}]
    return config.validate(cfg)


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    cfg = paper_scaled()
    case = config.cases(cfg)[0]
    out = tmp_path_factory.mktemp("cfdem") / case.name
    with open(out.parent / "generate.log", "w") as log:
        stages.generate_case(cfg, case.name, out, log=log)
    return cfg, case, out


def _foam(args, cwd=None):
    return subprocess.run(args, capture_output=True, text=True, env=runner.foam_env(), cwd=cwd)


def _entry(path: Path, key: str) -> str:
    r = _foam(["foamDictionary", "-entry", key, "-value", str(path)])
    assert r.returncode == 0, (path, key, r.stderr[-400:])
    return r.stdout.strip()


def test_cfd_directory_passes_blockmesh_and_checkmesh(generated):
    _, case, out = generated
    cfd = out / "CFD"
    for f in [
        "system/controlDict",
        "system/fvSchemes",
        "system/fvSolution",
        "system/decomposeParDict",
        "constant/couplingProperties",
        "constant/liggghtsCommands",
        "constant/transportProperties",
        *(f"0/{n}" for n in ("U", "Us", "p", "voidfraction", "Ksl", "rho")),
    ]:
        r = _foam(["foamDictionary", str(cfd / f)])
        assert r.returncode == 0, (f, r.stderr[-400:])
    assert _foam(["blockMesh"], cwd=cfd).returncode == 0
    r = _foam(["checkMesh"], cwd=cfd)
    assert r.returncode == 0 and "Mesh OK." in r.stdout, r.stdout[-1500:]
    assert f"cells:            {int(np.prod(case.shape))}" in r.stdout
    for patch in cfdem.PATCHES:  # fully periodic
        assert patch in r.stdout
    r = _foam(["decomposePar", "-force"], cwd=cfd)
    assert r.returncode == 0, r.stdout[-800:]
    assert len(list(cfd.glob("processor*"))) == 2


def test_coupling_lines_match_the_tutorial_keys(generated):
    cfg, case, out = generated
    cfd, dem = out / "CFD", out / "DEM"
    props = cfd / "constant" / "couplingProperties"
    # the keys of CFDEMcoupling-PFM tutorials/cfdemSolverPimple/PeriodicBox couplingProperties
    for key in (
        "modelType",
        "couplingInterval",
        "voidFractionModel",
        "locateModel",
        "meshMotionModel",
        "regionModel",
        "IOModel",
        "probeModel",
        "dataExchangeModel",
        "averagingModel",
        "clockModel",
        "smoothingModel",
        "forceModels",
        "otherForceModels",
        "momCoupleModels",
        "turbulenceModelType",
    ):
        assert _entry(props, key), key
    forces = _entry(props, "forceModels").strip("()").split()
    assert set(forces) >= {"gradPForce", "viscForce", "staticPressure"}
    for model in [*forces, "gravityEff", "implicitCouple"]:
        assert _entry(props, f"{model}Props")  # every sub-model has its Props dict
    assert _entry(props, "GidaspowDragProps/switchingVoidfraction") == "0"  # Wen & Yu only
    assert float(_entry(props, "staticPressureProps/DomainSolidVolumeFraction")) == case.phi
    assert float(_entry(props, "staticPressureProps/rhoPart")) == case.material.rho_p
    assert _entry(props, "dataExchangeModel") == "twoWayMPI"
    path = _entry(props, "twoWayMPIProps/liggghtsPath").strip('"')
    assert (cfd / path).resolve() == (dem / "in.liggghts_run").resolve()
    assert _entry(cfd / "system" / "fvSolution", "PIMPLE/periodicBoxSwitch") in ("yes", "true")
    assert "runLiggghts" in _entry(cfd / "constant" / "liggghtsCommands", "liggghtsCommandModels")

    run = (dem / "in.liggghts_run").read_text()
    lines = [ln.split() for ln in run.splitlines() if ln.strip() and not ln.startswith("#")]
    couple = [ln for ln in lines if ln[:1] == ["fix"] and ln[3] == "couple/cfd"]
    assert len(couple) == 1 and couple[0][4] == "couple_every" and couple[0][6] == "mpi"
    every = int(couple[0][5])
    assert every == int(_entry(props, "couplingInterval"))
    assert any(ln[:1] == ["fix"] and ln[3] == "couple/cfd/force/implicit" for ln in lines)
    p = plan.plan_case(case, cfg)
    (dt_dem,) = (float(ln[1]) for ln in lines if ln[0] == "timestep")
    assert abs(dt_dem * every - p.dt) < 1e-10 * p.dt  # DEM steps fill a CFD step exactly
    assert dt_dem <= p.collision_step * (1 + 1e-12)  # and resolve the Hertz contact
    (procs,) = ([int(v) for v in ln[1:4]] for ln in lines if ln[0] == "processors")
    n_cfd = [
        int(v)
        for v in _entry(cfd / "system" / "decomposeParDict", "simpleCoeffs/n").strip("()").split()
    ]
    assert procs == n_cfd and np.prod(procs) == cfg["solver"]["tasks"]
    (dump,) = (ln for ln in lines if ln[:2] == ["dump", "dmp"])
    assert dump[3] == "custom" and int(dump[4]) == every * p.steps_per_snapshot
    for col in ("id", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "f_dragforce[1]"):
        assert col in dump[6:]
    (restart,) = (ln[1] for ln in lines if ln[0] == "read_restart")
    init = (dem / "in.liggghts_init").read_text()
    assert f"write_restart {cfdem.RESTART}" in init
    assert Path(restart) == Path("../DEM") / cfdem.RESTART
    assert lines[-1] == ["run", "1"]  # CFDEMcoupling drives the run from the CFD side
    meta = json.loads((out / "coarsedrag.json").read_text())
    assert meta["couple_every"] == every and meta["decomposition"] == procs


def test_liggghts_init_packs_the_exact_count_at_phi_0_3(generated):
    _, case, out = generated
    dem = out / "DEM"
    r = subprocess.run(
        ["liggghts", "-in", "in.liggghts_init", "-log", "log.init"],
        cwd=dem,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout[-1500:]
    assert (dem / cfdem.RESTART).is_file()
    frame = liggghts.read_frame(dem / cfdem.INIT_DUMP)
    assert frame.n == case.n_particles == int(round(0.3 * 12 * 12 * 24 / (np.pi / 6)))
    assert np.allclose(2 * frame.columns["radius"], case.d_p, rtol=1e-12)
    x = frame.vector("x", "y", "z")
    assert packing.min_periodic_distance(x, case.lengths) >= case.d_p * (1 - 1e-9)
    assert np.array_equal(frame.columns["id"], np.arange(1, case.n_particles + 1))


def _fake_cfd_times(out: Path, meta: dict, case) -> dict[float, tuple[np.ndarray, np.ndarray]]:
    """CFD time directories at the snapshot times, a STAND-IN for cfdemSolverPimple (which
    cannot run here): voidfraction from the particles of the matching dump (as CFDEM's centre
    model does) and a made-up gas velocity. Returns {time: (phi, u_g)} as written, so the
    test checks that the reader returns them unchanged -- nothing about CFDEM's physics."""
    shape, spacing = case.shape, np.asarray(case.lengths) / np.asarray(case.shape)
    written = {}
    for t in meta["snapshot_times"]:
        frame = liggghts.read_frame(cfdem_reader.dump_for_time(out, meta, t))
        x = np.mod(frame.vector("x", "y", "z"), case.lengths)
        phi = filtering.map_to_grid(
            x, np.full(len(x), np.pi / 6 * case.d_p**3), shape, spacing, "cell"
        ) / np.prod(spacing)
        rng = np.random.default_rng(1)
        u = np.zeros((*shape, 3))
        u[..., 2] = 0.3 + 0.05 * rng.standard_normal(shape)
        written[t] = (phi, u)
        tdir = out / "CFD" / f"{t:.12g}"
        flat = lambda a: np.swapaxes(a, 0, 2).reshape(-1, *a.shape[3:])  # noqa: E731
        n = int(np.prod(shape))
        for name, cls, values in (
            ("voidfraction", "volScalarField", flat(1 - phi)),
            ("U", "volVectorField", flat(u)),
            ("p", "volScalarField", flat(rng.standard_normal(shape))),
        ):
            body = "\n".join(
                " ".join(f"{v:.15g}" for v in np.atleast_1d(row))
                if values.ndim == 1
                else "(" + " ".join(f"{v:.15g}" for v in row) + ")"
                for row in values
            )
            kind = "scalar" if values.ndim == 1 else "vector"
            foamdict.write(
                tdir / name,
                {
                    "dimensions": "[0 0 0 0 0 0 0]",
                    "internalField": f"nonuniform List<{kind}>\n{n}\n(\n{body}\n)",
                    "boundaryField": {p: {"type": "cyclic"} for p in cfdem.PATCHES},
                },
                cls=cls,
            )
    return written


def test_real_liggghts_output_flows_through_the_analysis(generated, tmp_path):
    """Real LIGGGHTS particles (the generated run input without its coupling) and stand-in
    gas fields in CFDEM's layout: the particles must come from the dumps unchanged, the gas
    fields must be read back exactly as written, and the snapshot must go through filtering
    and aggregation. What the coupled solver's gas would be is not tested (it cannot run)."""
    cfg, case, out = generated
    if not (out / "DEM" / cfdem.RESTART).is_file():
        test_liggghts_init_packs_the_exact_count_at_phi_0_3(generated)
    if not (out / "CFD" / "constant" / "polyMesh" / "points").is_file():
        assert _foam(["blockMesh"], cwd=out / "CFD").returncode == 0
    meta = json.loads((out / "coarsedrag.json").read_text())
    p = plan.plan_case(case, cfg)
    steps = meta["couple_every"] * p.total_steps
    (out / "DEM" / "in.dem_only").write_text(
        cfdem.dem_only_input((out / "DEM" / "in.liggghts_run").read_text(), steps)
    )
    r = subprocess.run(
        [*MPI, "-np", "2", "liggghts", "-in", "../DEM/in.dem_only"],
        cwd=out / "CFD",
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stdout[-1500:]
    assert len(liggghts.frames(out / meta["dump"])) == p.total_steps // p.steps_per_snapshot + 1
    written = _fake_cfd_times(out, meta, case)
    paths = []
    for k in (1, 2):
        path = stages.convert(out, k, tmp_path / f"{k:03d}.h5", scene="paper-scaled")
        snap = snapshot.read(path)  # validates against the contract
        assert snap.n_particles == case.n_particles and snap.backend == cfdem.APPLICATION
        assert abs(snap.time - meta["snapshot_times"][k - 1]) < 1e-12
        frame = liggghts.read_frame(cfdem_reader.dump_for_time(out, meta, snap.time))
        assert np.allclose(snap.x, np.mod(frame.vector("x", "y", "z"), case.lengths), atol=1e-15)
        assert np.array_equal(snap.v, frame.vector("vx", "vy", "vz"))
        # the stand-in gas fields come back as written (cell order, orientation, precision)
        phi_w, u_w = written[meta["snapshot_times"][k - 1]]
        np.testing.assert_allclose(snap.phi, phi_w, rtol=0, atol=1e-14)
        np.testing.assert_allclose(snap.u_g, u_w, rtol=1e-14, atol=0)
        assert np.isfinite(snap.f_drag).all()
        table = stages.filter_snapshot(path, cfg, tmp_path / f"{k:03d}.parquet")
        assert set(table["method"]) >= {"eulerian", "lagrangian", "parcel"}
        assert (table["count"] > 0).any()
        paths.append(tmp_path / f"{k:03d}.parquet")
    stages.aggregate(paths, tmp_path / "case.parquet")


def test_reader_refuses_lost_particles_and_truncated_dumps(generated, tmp_path):
    _, case, out = generated
    bad = tmp_path / "dump.5"
    bad.write_text(
        "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n"
        "0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n1 0.1 0.1 0.1\n2 0.2 0.2 0.2\n"
    )
    with pytest.raises(liggghts.DumpError, match=r"dump.5: header says 3 atoms, found 2"):
        liggghts.read_frame(bad)
    bad.write_text(bad.read_text() + "3 nan 0.3 0.3\n")
    with pytest.raises(liggghts.DumpError, match="non-finite"):
        liggghts.read_frame(bad)
    with pytest.raises(liggghts.DumpError, match=r"columns \['vx'\] missing"):
        liggghts.read_frame(bad, require=("id", "vx"))


def test_cost_model_and_chunks():
    cfg = config.load("paper")
    cfg["backend"] = "cfdem"  # the coupled code's figure, calibrated on the paper's run
    cfg = config.validate(cfg)
    c = config.cases(cfg)[2]  # 75 um, phi 0.3: the 31.5 million particle case
    p = plan.plan_case(c, cfg)
    est = cost.estimate(c, cfg, p)
    assert 31.0e6 < est.n_particles < 32.0e6
    par = cfg["cost"]
    assert est.dem_steps == p.total_steps * p.collision_substeps
    core_s = (
        par["dem_particle_step_s"] * est.n_particles * est.dem_steps
        + par["cfd_cell_step_s"] * est.cells * est.cfd_steps
    )
    assert est.core_hours == pytest.approx(core_s / 3600, rel=1e-12)
    assert est.wall_hours == pytest.approx(par["safety"] * est.core_hours / 256, rel=1e-12)
    assert est.chunks == math.ceil(est.wall_hours / par["max_runtime_h"]) > 1
    # the default figure is calibrated on the paper's > 150 h on 256 cores for this case
    assert est.core_hours == pytest.approx(150 * 256, rel=0.1)
    ends = cost.chunk_end_times(p, 4)
    assert len(ends) == 4 and abs(ends[-1] - p.end_time) < 1e-12 * p.end_time
    assert all(b > a for a, b in zip(ends, ends[1:], strict=False))
    for t in ends:  # every chunk ends on a written time
        k = t / (p.steps_per_snapshot * p.dt)
        assert abs(k - round(k)) < 1e-9
