"""CFDEMcoupling (OpenFOAM + LIGGGHTS, ``cfdemSolverPimple``) case of one (d_p, <phi>).

The layout and the keys follow CFDEMcoupling-PFM's ``tutorials/cfdemSolverPimple/PeriodicBox``
(and CFDEMcoupling-PUBLIC's cfdemSolverPiso tutorials): a case directory with

* ``CFD/`` -- all-cyclic blockMesh box, fields ``U p voidfraction Us Ksl rho``,
  ``constant/couplingProperties`` (model type A, centre void fraction, engine locate,
  twoWayMPI exchange with ``../DEM/in.liggghts_run``; forces: ``GidaspowDrag`` with
  ``switchingVoidfraction 0`` so that its Wen & Yu branch holds at every void fraction,
  ``gradPForce``, ``viscForce`` and ``staticPressure`` -- the mean pressure gradient
  ``rho_mix g`` acting on the particle volume, from the domain solid fraction --; gravity
  minus buoyancy ``gravityEff``; implicit momentum coupling), ``constant/liggghtsCommands``
  (run LIGGGHTS, write its restart at every CFD write), ``system/`` with the PIMPLE
  ``periodicBoxSwitch``;
* ``DEM/`` -- ``in.liggghts_init`` (coarsedrag's insert/pack + shake + relax packing of
  exactly N particles, shrunk to d_p, written as a restart) and ``in.liggghts_run``
  (Hertz with the configured restitution and friction, ``couple/cfd`` every
  ``couple_every`` DEM steps, ``couple/cfd/force/implicit``, and a ``dump custom`` of
  id, x, v, f and the coupling force at every CFD write);
* ``Allrun`` -- mesh, pack, decompose, run; resumable (it restarts from the latest CFD
  time and the LIGGGHTS restart written with it).

CFD and DEM are decomposed with the same processor grid, from the job's task count. Unlike
DPMFoam's fixedJump drive, nothing here is tied to the z patches, so z may be split.
CFDEMcoupling is not installable on the development machines: the CFD directory is checked
with blockMesh/checkMesh and the DEM init with LIGGGHTS; the coupled run itself happens on
the cluster.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import foamdict, packing
from ..config import Case
from . import dpmfoam
from .plan import Plan

APPLICATION = "cfdemSolverPimple"
DUMP = "post/dump"  # DEM/post/dump.<step>, one file per CFD write
RESTART = "post/restart/liggghts.restart"
INIT_DUMP = "post/init.dump"
RESTART_CFDEM = "post/restart/liggghts.restartCFDEM"
PATCHES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
DUMP_COLUMNS = "id x y z vx vy vz fx fy fz f_dragforce[1] f_dragforce[2] f_dragforce[3] radius"


def dem_steps(plan: Plan) -> tuple[int, float]:
    """DEM steps per CFD step (``couple_every``) and the DEM step: the Hertz-resolving
    collision step, shrunk so that a whole number of them fills one fluid step."""
    every = plan.collision_substeps
    return every, plan.dt / every


def _fields() -> dict[str, tuple[str, str, str]]:
    """name -> (class, dimensions, internalField) of the CFD start fields."""
    return {
        "U": ("volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)"),
        "Us": ("volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)"),
        "p": ("volScalarField", "[0 2 -2 0 0 0 0]", "uniform 0"),
        "voidfraction": ("volScalarField", "[0 0 0 0 0 0 0]", "uniform 1"),
        "Ksl": ("volScalarField", "[1 -3 -1 0 0 0 0]", "uniform 0"),
        "rho": ("volScalarField", "[1 -3 0 0 0 0 0]", "uniform {rho_g}"),
    }


def coupling_properties(case: Case, cfg: Mapping[str, Any], couple_every: int) -> dict[str, Any]:
    m = case.material
    interpolate = cfg["solver"]["interpolation"] != "cell"
    exchange = {"liggghtsPath": foamdict.Quoted("../DEM/in.liggghts_run")}
    return {
        "syncMode": False,
        "modelType": foamdict.Quoted("A"),
        "couplingInterval": couple_every,
        "voidFractionModel": "centre",
        "locateModel": "engine",
        "meshMotionModel": "noMeshMotion",
        "regionModel": "allRegion",
        "IOModel": "off",
        "probeModel": "off",
        "dataExchangeModel": "twoWayMPI",
        "averagingModel": "dense",
        "clockModel": "off",
        "smoothingModel": "off",
        "forceModels": ["GidaspowDrag", "gradPForce", "viscForce", "staticPressure"],
        "otherForceModels": ["gravityEff"],
        "momCoupleModels": ["implicitCouple"],
        "turbulenceModelType": foamdict.Quoted("turbulenceProperties"),
        "implicitCoupleProps": {
            "velFieldName": foamdict.Quoted("U"),
            "granVelFieldName": foamdict.Quoted("Us"),
            "voidfractionFieldName": foamdict.Quoted("voidfraction"),
        },
        "GidaspowDragProps": {
            "velFieldName": foamdict.Quoted("U"),
            "granVelFieldName": foamdict.Quoted("Us"),
            "voidfractionFieldName": foamdict.Quoted("voidfraction"),
            "phi": 1.0,
            # the Wen & Yu branch (dilute side of Gidaspow) at every void fraction, as the paper
            "switchingVoidfraction": 0.0,
            "interpolation": interpolate,
            "implForceDEM": None,
        },
        "gradPForceProps": {
            "pFieldName": foamdict.Quoted("p"),
            "voidfractionFieldName": foamdict.Quoted("voidfraction"),
            "velocityFieldName": foamdict.Quoted("U"),
            "interpolation": interpolate,
            "treatForceExplicit": None,
        },
        "viscForceProps": {
            "velocityFieldName": foamdict.Quoted("U"),
            "interpolation": interpolate,
            "treatForceExplicit": None,
        },
        "staticPressureProps": {
            "rhoGas": m.rho_g,
            "voidfractionFieldName": foamdict.Quoted("voidfraction"),
            "rhoPart": m.rho_p,
            "DomainSolidVolumeFraction": case.phi,
            "g_DEM": (0.0, 0.0, -m.gravity),
            "treatForceExplicit": None,
        },
        "gravityEffProps": {
            "voidfractionFieldName": foamdict.Quoted("voidfraction"),
            "rhoPart": m.rho_p,
        },
        "engineProps": {"treeSearch": True},
        "centreProps": {"alphaMin": 0.1, "scaleUpVol": 1.0},
        "twoWayMPIProps": exchange,
    }


def liggghts_commands() -> dict[str, Any]:
    return {
        "liggghtsCommandModels": ["runLiggghts", "writeLiggghts"],
        "writeLiggghtsProps": {
            "writeLast": False,
            "writeName": foamdict.Quoted(RESTART_CFDEM),
            "overwrite": True,
        },
    }


def init_input(case: Case, cfg: Mapping[str, Any]) -> str:
    """``in.liggghts_init``: pack exactly N particles (shaken, relaxed, no overlap), shrink
    them to d_p at the particle density, and write the restart the coupled run starts from."""
    m = case.material
    text = packing.liggghts_input(
        case.n_particles,
        case.lengths,
        case.d_p,
        case.material,
        seed=int(cfg["solver"]["seed"]),
        dump="post/packing.dump",
    )
    return text + (
        "# the coupled run starts from these positions at rest, spheres of exactly d_p\n"
        "unfix visc\n"
        f"set group all diameter {case.d_p:.12g}\n"
        f"set group all density {m.rho_p:.12g}\n"
        "velocity all set 0 0 0\n"
        "reset_timestep 0\n"
        f"write_restart {RESTART}\n"
        f"write_dump all custom {INIT_DUMP} id x y z radius "
        'modify format "%d %.17g %.17g %.17g %.17g"\n'
    )


def _dump_format(columns: str) -> str:
    """Full precision for every column but the integer id."""
    return " ".join("%d" if c == "id" else "%.15g" for c in columns.split())


def run_input(case: Case, cfg: Mapping[str, Any], plan: Plan, grid: tuple[int, int, int]) -> str:
    """``in.liggghts_run``, read by CFDEMcoupling from ``CFD/`` at the start of the run."""
    m = case.material
    every, dt_dem = dem_steps(plan)
    dump_every = every * plan.steps_per_snapshot
    return f"""# coarsedrag: coupled run of {case.name}, {case.n_particles} particles (from CFD/)
log ../DEM/log.liggghts
{packing.PERIODIC_SI}
processors {grid[0]} {grid[1]} {grid[2]}
# the latest restart: written by in.liggghts_init, then replaced at every CFD write by Allrun
read_restart ../DEM/{RESTART}
neighbor {0.2 * case.d_p:.6g} bin
neigh_modify every 1 delay 0 check yes
{packing.contact_commands(m)}
# Hertz contact time at the expected impact speed {plan.contact_time:.4g} s; DEM step {dt_dem:.6g} s
timestep {dt_dem!r}
fix gravi all gravity {m.gravity:.6g} vector 0.0 0.0 -1.0
# coupling to the CFD every {every} DEM steps (= one CFD step of {plan.dt:.6g} s)
fix cfd all couple/cfd couple_every {every} mpi
fix cfd2 all couple/cfd/force/implicit
fix integr all nve/sphere
thermo_style custom step atoms ke
thermo {dump_every}
thermo_modify lost error norm no
compute_modify thermo_temp dynamic yes
# one dump per CFD write (every {plan.steps_per_snapshot} CFD steps): id, x, v, total force,
# coupling (drag + pressure) force, radius
dump dmp all custom {dump_every} ../DEM/{DUMP}.* {DUMP_COLUMNS}
dump_modify dmp sort id format "{_dump_format(DUMP_COLUMNS)}"
run 1
"""


def dem_only_input(run_text: str, steps: int) -> str:
    """``in.liggghts_run`` without the CFD coupling, running ``steps`` DEM steps: the same
    particles, contacts, gravity and dumps with no gas. For checking a case's DEM set-up
    (time step, contacts, dumps) with plain LIGGGHTS where CFDEMcoupling is not installed."""
    out = []
    for line in run_text.splitlines():
        words = line.split()
        if len(words) >= 4 and words[0] == "fix" and words[3].startswith("couple/cfd"):
            out.append("# (coupling removed: DEM only) " + line)
        elif words[:1] == ["run"]:
            out.append(f"run {int(steps)}")
        else:
            plain = DUMP_COLUMNS.replace("f_dragforce[1] f_dragforce[2] f_dragforce[3] ", "")
            line = line.replace(DUMP_COLUMNS, plain)
            out.append(line.replace(_dump_format(DUMP_COLUMNS), _dump_format(plain)))
    return "\n".join(out) + "\n"


ALLRUN = """#!/bin/bash
# coarsedrag: run (or resume) this CFDEMcoupling case. Needs cfdemSolverPimple, liggghts,
# blockMesh and decomposePar on PATH (module load / container, see profiles/slurm/README.md).
# The MPI launcher is $COARSEDRAG_MPI (default: mpirun -np {tasks}); under SLURM use srun.
set -euo pipefail
cd "$(dirname "$0")"
MPI=${{COARSEDRAG_MPI:-mpirun -np {tasks}}}
[ -f CFD/constant/polyMesh/points ] || (cd CFD && blockMesh)
if [ ! -f DEM/{restart} ]; then
    mkdir -p DEM/post/restart
    (cd DEM && $MPI liggghts -in in.liggghts_init -log log.liggghts_init)
fi
# resume: the LIGGGHTS restart written with the latest CFD time replaces the initial one
if [ -f DEM/{restart_cfdem} ]; then
    [ -f DEM/{restart}.init ] || cp DEM/{restart} DEM/{restart}.init
    cp DEM/{restart_cfdem} DEM/{restart}
fi
[ {tasks} -eq 1 ] || [ -d CFD/processor0 ] || (cd CFD && decomposePar -force)
if [ {tasks} -eq 1 ]; then
    (cd CFD && {app})
else
    (cd CFD && $MPI {app} -parallel)
    (cd CFD && reconstructPar -newTimes)
fi
"""


def write_case(case: Case, cfg: Mapping[str, Any], plan: Plan, directory: Path) -> Path:
    """Write the CFD/ + DEM/ + Allrun case of ``case`` into ``directory``."""
    m = case.material
    d = Path(directory)
    cfd, dem = d / "CFD", d / "DEM"
    tasks = int(cfg["solver"]["tasks"])
    grid = dpmfoam.decomposition(case.shape, tasks, split_z=True)
    every, dt_dem = dem_steps(plan)
    block = dpmfoam._block_mesh(case)
    body = foamdict.dumps({k: v for k, v in block.items() if k != "boundary"}, "blockMeshDict")
    (cfd / "system").mkdir(parents=True, exist_ok=True)
    (cfd / "system" / "blockMeshDict").write_text(
        body + f"boundary\n{dpmfoam._boundary_list(block)};\n"
    )
    control = dpmfoam._control_dict(case, plan, cfg, APPLICATION)
    control["functions"] = {}
    foamdict.write(cfd / "system" / "controlDict", control)
    schemes = dpmfoam.fv_schemes(
        {
            "default": "Gauss linear",
            "div(phi,U)": "Gauss limitedLinearV 1",
            "div((viscousTerm*dev2(grad(U).T())))": "Gauss linear",
            "div((nuEff*dev2(T(grad(U)))))": "Gauss linear",
        }
    )
    schemes["fluxRequired"] = {"default": "no", "p": None}
    foamdict.write(cfd / "system" / "fvSchemes", schemes)
    pcg = {"solver": "PCG", "preconditioner": "DIC", "tolerance": 1e-8}
    foamdict.write(
        cfd / "system" / "fvSolution",
        {
            "solvers": {
                '"(p|rho)"': {**pcg, "relTol": 0.01},
                '"(p|rho)Final"': {**pcg, "relTol": 0},
                '"(U|Us)"': {
                    "solver": "PBiCG",
                    "preconditioner": "DILU",
                    "tolerance": 1e-8,
                    "relTol": 0,
                },
                '"(U|Us)Final"': {
                    "solver": "PBiCG",
                    "preconditioner": "DILU",
                    "tolerance": 1e-8,
                    "relTol": 0,
                },
                '"(voidfraction|Ksl|UsNext|voidfractionNext)"': {**pcg, "relTol": 0},
            },
            "PIMPLE": {
                "momentumPredictor": True,
                "nOuterCorrectors": 1,
                "nCorrectors": 2,
                "nNonOrthogonalCorrectors": 0,
                "periodicBoxSwitch": True,
                "pRefCell": 0,
                "pRefValue": 0,
            },
        },
    )
    foamdict.write(
        cfd / "system" / "decomposeParDict",
        {
            "numberOfSubdomains": tasks,
            "method": "simple",
            "simpleCoeffs": {"n": grid, "delta": 0.001},
        },
    )
    foamdict.write(
        cfd / "constant" / "g",
        {"dimensions": "[0 1 -2 0 0 0 0]", "value": (0.0, 0.0, -m.gravity)},
        cls="uniformDimensionedVectorField",
    )
    foamdict.write(
        cfd / "constant" / "transportProperties",
        {"transportModel": "Newtonian", "nu": f"nu [0 2 -1 0 0 0 0] {m.mu_g / m.rho_g:.12g}"},
    )
    foamdict.write(cfd / "constant" / "turbulenceProperties", {"simulationType": "laminar"})
    foamdict.write(cfd / "constant" / "couplingProperties", coupling_properties(case, cfg, every))
    foamdict.write(cfd / "constant" / "liggghtsCommands", liggghts_commands())
    for name, (cls, dims, internal) in _fields().items():
        foamdict.write(
            cfd / "0" / name,
            {
                "dimensions": dims,
                "internalField": internal.format(rho_g=m.rho_g),
                "boundaryField": {p: {"type": "cyclic"} for p in PATCHES},
            },
            cls=cls,
        )
    (dem / "post" / "restart").mkdir(parents=True, exist_ok=True)
    (dem / "in.liggghts_init").write_text(init_input(case, cfg))
    (dem / "in.liggghts_run").write_text(run_input(case, cfg, plan, grid))
    allrun = d / "Allrun"
    allrun.write_text(
        ALLRUN.format(tasks=tasks, restart=RESTART, restart_cfdem=RESTART_CFDEM, app=APPLICATION)
    )
    allrun.chmod(0o755)
    meta = {
        "case": case.name,
        "application": APPLICATION,
        "backend": "cfdem",
        "d_p": case.d_p,
        "phi": case.phi,
        "n_particles": case.n_particles,
        "shape": case.shape,
        "lengths": case.lengths,
        "dt": plan.dt,
        "dem_dt": dt_dem,
        "couple_every": every,
        "dump": f"DEM/{DUMP}",
        "decomposition": grid,
        "snapshot_times": plan.snapshot_times,
        "snapshot_steps": plan.snapshot_steps,
        "plan": list(plan.reasons),
        "material": {k: getattr(m, k) for k in m.__dataclass_fields__},
        "interpolation": cfg["solver"]["interpolation"],
    }
    (d / "coarsedrag.json").write_text(json.dumps(meta, indent=2))
    return d
