"""OpenFOAM v1912 DPMFoam case of one (d_p, <phi>): a fully periodic fluidized box.

The box is all-cyclic. fvOptions are ignored by DPMFoam in v1912, so the mean
pressure gradient that carries the mixture weight is a ``fixedJump`` of the
kinematic pressure across the z pair (negative on zmin drives the gas up);
``p`` in the case is therefore the periodic part plus a jump, and the reader
removes the jump. Particles: Wen & Yu drag, gravity (with gas buoyancy), Hertz
contacts with Tsuji damping chosen for the configured restitution.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .. import drive, foamdict, physics
from ..config import Case
from .plan import Plan

CLOUD = "kinematicCloud"


def pressure_jump(case: Case) -> float:
    """Kinematic pressure jump [m^2/s^2] across the z-periodic pair carrying the mixture weight.

    W L_z / rho_g with W = rho_bar |g| (method.md section 2); negative on zmin.
    """
    m = case.material
    rho_bar = physics.mixture_density(case.phi, m.rho_p, m.rho_g)
    return -rho_bar * m.gravity * case.lengths[2] / m.rho_g


def cell_decomposition(shape: tuple[int, int, int], ranks: tuple[int, int, int]) -> np.ndarray:
    """The rank of every cell (blockMesh order: x fastest, then y, then z) for ``ranks``
    subdomains along x, y, z: whole planes of cells, as many per rank as the cell count
    allows (15 cells over 2 ranks: 7 and 8).

    Not ``method simple``: it gives every rank the same number of *cells*, so with a cell
    count the ranks do not divide it splits the middle plane by cell index, i.e. along z,
    and turns part of the z-cyclic pair into processorCyclic patches where the fixedJump
    drive is lost (seen: MPPICFoam on 15 x 15 x 60 cells, 2 ranks, grew a void band at the
    jump patch that one rank did not)."""
    nx, ny, nz = shape
    owner = [np.arange(n) * k // n for n, k in zip(shape, ranks, strict=True)]
    ix, iy, iz = np.meshgrid(*owner, indexing="ij")
    rank = ix + ranks[0] * (iy + ranks[1] * iz)
    return np.ascontiguousarray(rank.transpose(2, 1, 0)).ravel()  # x fastest


def decomposition(
    shape: tuple[int, int, int], tasks: int, *, split_z: bool = False
) -> tuple[int, int, int]:
    """Ranks along x, y, z for ``tasks`` subdomains (``method simple``: Debian's OpenFOAM has
    no scotch): the factorisation with the most nearly cubic (square, without ``split_z``)
    subdomains, preferring even splits.

    DPMFoam never splits along z: a split there turns the z-cyclic pair into processorCyclic
    patches, where the fixedJump drive is silently lost (seen with v1912: the gas stays at
    rest). The cfdem backend has no fixedJump and splits z too."""
    axes = 3 if split_z else 2
    best: tuple[float, tuple[int, int, int]] | None = None
    for a in range(1, tasks + 1):
        if tasks % a:
            continue
        for b in range(1, tasks // a + 1):
            if (tasks // a) % b or (not split_z and a * b != tasks):
                continue
            n = (a, b, tasks // (a * b))
            if any(k > s for k, s in zip(n, shape, strict=True)):
                continue
            sub = [s / k for s, k in zip(shape[:axes], n[:axes], strict=True)]
            uneven = sum(s % k != 0 for s, k in zip(shape, n, strict=True))
            score = max(sub) / min(sub) + 10.0 * uneven
            if best is None or score < best[0]:
                best = (score, n)
    if best is None:
        raise ValueError(f"cannot split a {shape} grid into {tasks} subdomains")
    return best[1]


def _block_mesh(case: Case) -> dict[str, Any]:
    lx, ly, lz = case.lengths
    nx, ny, nz = case.shape
    verts = [
        (0, 0, 0),
        (lx, 0, 0),
        (lx, ly, 0),
        (0, ly, 0),
        (0, 0, lz),
        (lx, 0, lz),
        (lx, ly, lz),
        (0, ly, lz),
    ]
    faces = {
        "xmin": "((0 4 7 3))",
        "xmax": "((1 2 6 5))",
        "ymin": "((0 1 5 4))",
        "ymax": "((3 7 6 2))",
        "zmin": "((0 3 2 1))",
        "zmax": "((4 5 6 7))",
    }
    boundary = {}
    for lo, hi in (("xmin", "xmax"), ("ymin", "ymax"), ("zmin", "zmax")):
        for a, b in ((lo, hi), (hi, lo)):
            boundary[a] = {"type": "cyclic", "neighbourPatch": b, "faces": faces[a]}
    return {
        "convertToMeters": 1.0,
        "vertices": [tuple(v) for v in verts],
        "blocks": f"(hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1))",
        "edges": "()",
        "boundary": boundary,
        "mergePatchPairs": "()",
    }


def _boundary_list(block: Mapping[str, Any]) -> str:
    parts = []
    for name, patch in block["boundary"].items():
        parts.append(
            f"    {name} {{ type {patch['type']}; neighbourPatch {patch['neighbourPatch']}; "
            f"faces {patch['faces']}; }}"
        )
    return "(\n" + "\n".join(parts) + "\n)"


def _control_dict(
    case: Case, plan: Plan, cfg: Mapping[str, Any], application: str
) -> dict[str, Any]:
    max_co = cfg["solver"].get("max_courant")
    adjustable = max_co is not None
    out = {
        "application": application,
        "startFrom": "latestTime",
        "startTime": 0,
        "stopAt": "endTime",
        "endTime": plan.end_time,
        "deltaT": plan.dt,
        "writeControl": "timeStep",
        "writeInterval": plan.steps_per_snapshot,
        "purgeWrite": 0,
        "writeFormat": cfg["solver"]["write_format"],
        "writePrecision": 12,
        "writeCompression": "off",
        "timeFormat": "general",
        "timePrecision": 12,
        "runTimeModifiable": False,
        "adjustTimeStep": False,
        "functions": {
            "gasMean": {
                "type": "volFieldValue",
                "libs": '("libfieldFunctionObjects.so")',
                "fields": ["U.air", "alpha.air"],
                "operation": "volAverage",
                "regionType": "all",
                "writeFields": False,
                "writeControl": "timeStep",
                "writeInterval": 1,
                "log": False,
            },
            # the gas momentum / rho_g every step: with the cloud's "Linear momentum" log line
            # the mixture momentum whose rate the drive correction cancels (drive.py)
            drive.GAS_MOMENTUM: {
                "type": "volFieldValue",
                "libs": '("libfieldFunctionObjects.so")',
                "fields": ["U.air"],
                "operation": "weightedVolIntegrate",
                "weightField": "alpha.air",
                "regionType": "all",
                "writeFields": False,
                "writeControl": "timeStep",
                "writeInterval": 1,
                "log": False,
            },
        },
    }
    if adjustable:
        # OpenFOAM's adjustable step: Courant-limited, never above the plan's step, and the
        # writes (snapshots, the runner's restarts) land on their exact times
        out.update(
            {
                "writeControl": "adjustableRunTime",
                "writeInterval": plan.steps_per_snapshot * plan.dt,
                "adjustTimeStep": True,
                "maxCo": float(max_co),
                "maxDeltaT": plan.dt,
            }
        )
    return out


DPM_DIV_SCHEMES = {
    "default": "none",
    "div(alphaPhi.air,U.air)": "Gauss linearUpwindV unlimited",
    "div(((alpha.air*nuEff.air)*dev2(T(grad(U.air)))))": "Gauss linear",
    "div(phiGByA,kinematicCloud:alpha)": "Gauss linear",
}


def fv_schemes(div: Mapping[str, str] = DPM_DIV_SCHEMES) -> dict[str, Any]:
    """Second order in space, Euler in time; ``div`` names the solver's convection terms."""
    return {
        "ddtSchemes": {"default": "Euler"},
        "gradSchemes": {"default": "Gauss linear"},
        "divSchemes": dict(div),
        "laplacianSchemes": {"default": "Gauss linear corrected"},
        "interpolationSchemes": {"default": "linear"},
        "snGradSchemes": {"default": "corrected"},
    }


def _fv_solution() -> dict[str, Any]:
    gamg = {"solver": "GAMG", "smoother": "GaussSeidel", "tolerance": 1e-8}
    smooth = {"solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-8}
    return {
        "solvers": {
            '"(p|kinematicCloud:alpha)"': {**gamg, "relTol": 0.01},
            '"(p|kinematicCloud:alpha)Final"': {**gamg, "relTol": 0},
            "U.air": {**smooth, "relTol": 0.1},
            "U.airFinal": {**smooth, "relTol": 0},
        },
        "PIMPLE": {
            "nOuterCorrectors": 1,
            "nCorrectors": 2,
            "momentumPredictor": True,
            "nNonOrthogonalCorrectors": 0,
            "pRefCell": 0,
            "pRefValue": 0,
        },
        "relaxationFactors": {},
    }


def _cloud_properties(case: Case, cfg: Mapping[str, Any], collisions: bool) -> dict[str, Any]:
    m = case.material
    solver = cfg["solver"]
    props: dict[str, Any] = {
        "solution": {
            "active": True,
            "coupled": True,
            "transient": True,
            "cellValueSourceCorrection": False,
            "maxCo": 0.3,
            "interpolationSchemes": {
                "rho.air": "cell",
                "U.air": solver["interpolation"],
                "mu.air": "cell",
                "alpha.air": "cell",
            },
            "averagingMethod": "dual",
            "integrationSchemes": {"U": "Euler"},
            "sourceTerms": {"schemes": {"U": "semiImplicit 1"}},
        },
        "constantProperties": {
            "parcelTypeId": 1,
            "rhoMin": 1e-15,
            "minParcelMass": 1e-15,
            "rho0": m.rho_p,
            "youngsModulus": m.young,
            "poissonsRatio": m.poisson,
            "constantVolume": False,
            "alphaMax": 0.99,
        },
        "subModels": {
            "particleForces": {"WenYuDrag": {"alphac": "alpha.air"}, "gravity": None},
            "injectionModels": {
                "packed": {
                    "type": "manualInjection",
                    "massTotal": 0,
                    "parcelBasisType": "fixed",
                    "nParticle": 1,
                    "SOI": 0,
                    "positionsFile": foamdict.Quoted(f"{CLOUD}Positions"),
                    "U0": (0, 0, 0),
                    "sizeDistribution": {
                        "type": "fixedValue",
                        "fixedValueDistribution": {"value": case.d_p},
                    },
                }
            },
            "dispersionModel": "none",
            "patchInteractionModel": "none",
            "heatTransferModel": "none",
            "surfaceFilmModel": "none",
            "stochasticCollisionModel": "none",
            "radiation": "off",
        },
        "cloudFunctions": {},
    }
    sub = props["subModels"]
    if collisions:
        alpha = physics.tsuji_alpha(m.restitution)
        spring = {
            "useEquivalentSize": False,
            "alpha": alpha,
            "b": 1.5,
            "mu": m.friction,
            "cohesionEnergyDensity": 0,
            "collisionResolutionSteps": solver["collision_resolution_steps"],
        }
        sub["collisionModel"] = "pairCollision"
        sub["pairCollisionCoeffs"] = {
            "maxInteractionDistance": case.d_p,
            "writeReferredParticleCloud": False,
            "pairModel": "pairSpringSliderDashpot",
            "pairSpringSliderDashpotCoeffs": spring,
            "wallModel": "wallSpringSliderDashpot",
            "wallSpringSliderDashpotCoeffs": {
                **spring,
                "youngsModulus": m.young,
                "poissonsRatio": m.poisson,
            },
            "U": "U.air",
        }
        sub["packingModel"] = "none"
        sub["dampingModel"] = "none"
        sub["isotropyModel"] = "none"
    else:
        mp = solver["mppic"]
        sub["collisionModel"] = "none"
        sub["packingModel"] = "implicit"
        sub["implicitCoeffs"] = {
            "alphaMin": 0.0001,
            "rhoMin": 1.0,
            "applyLimiting": bool(mp.get("limiting", True)),
            "applyGravity": False,
            "particleStressModel": {
                "type": "HarrisCrighton",
                "alphaPacked": mp["alpha_packed"],
                "pSolid": mp["p_solid"],
                "beta": mp["beta"],
                "eps": mp["eps"],
            },
        }

        # collision surrogates with time scales from the packing and the restitution (the
        # MPPIC tutorials' models); each model's dictionary only where it is switched on
        def time_scale(kind: str) -> dict[str, Any]:
            return {
                "timeScaleModel": {
                    "type": kind,
                    "alphaPacked": mp["alpha_packed"],
                    "e": m.restitution,
                }
            }

        sub["dampingModel"] = mp["damping"]
        if mp["damping"] == "relaxation":
            sub["relaxationCoeffs"] = time_scale("nonEquilibrium")
        sub["isotropyModel"] = mp["isotropy"]
        if mp["isotropy"] == "stochastic":
            sub["stochasticCoeffs"] = time_scale("isotropic")
    return props


def _fields(case: Case) -> tuple[dict[str, Any], dict[str, Any]]:
    cyc = {"type": "cyclic"}
    names = ("xmin", "xmax", "ymin", "ymax")
    u = {
        "dimensions": "[0 1 -1 0 0 0 0]",
        "internalField": "uniform (0 0 0)",
        "boundaryField": {n: cyc for n in (*names, "zmin", "zmax")},
    }
    p = {
        "dimensions": "[0 2 -2 0 0 0 0]",
        "internalField": "uniform 0",
        "boundaryField": {
            **{n: cyc for n in names},
            "zmin": {
                "type": "fixedJump",
                "patchType": "cyclic",
                "jump": f"uniform {pressure_jump(case):.12g}",
                "value": "uniform 0",
            },
            "zmax": {"type": "fixedJump", "patchType": "cyclic", "value": "uniform 0"},
        },
    }
    return u, p


def write_case(
    case: Case,
    cfg: Mapping[str, Any],
    plan: Plan,
    directory: Path,
    positions: np.ndarray,
    *,
    collisions: bool = True,
) -> Path:
    """Write a complete, runnable DPMFoam (or MPPICFoam when ``collisions`` is False) case."""
    application = "DPMFoam" if collisions else "MPPICFoam"
    m = case.material
    d = Path(directory)
    block = _block_mesh(case)
    body = foamdict.dumps({k: v for k, v in block.items() if k != "boundary"}, "blockMeshDict")
    (d / "system").mkdir(parents=True, exist_ok=True)
    (d / "system" / "blockMeshDict").write_text(body + f"boundary\n{_boundary_list(block)};\n")
    foamdict.write(d / "system" / "controlDict", _control_dict(case, plan, cfg, application))
    foamdict.write(d / "system" / "fvSchemes", fv_schemes())
    foamdict.write(d / "system" / "fvSolution", _fv_solution())
    tasks = int(cfg["solver"]["tasks"])
    foamdict.write(
        d / "system" / "decomposeParDict",
        {
            "numberOfSubdomains": tasks,
            "method": "manual",
            "manualCoeffs": {"dataFile": foamdict.Quoted("cellDecomposition")},
        },
    )
    foamdict.write_label_list(
        d / "constant" / "cellDecomposition",
        cell_decomposition(case.shape, decomposition(case.shape, tasks)),
    )
    foamdict.write(
        d / "constant" / "g",
        {"dimensions": "[0 1 -2 0 0 0 0]", "value": (0.0, 0.0, -m.gravity)},
        cls="uniformDimensionedVectorField",
    )
    foamdict.write(
        d / "constant" / "transportProperties",
        {
            "continuousPhase": "air",
            "rho.air": m.rho_g,
            "transportModel": "Newtonian",
            "nu": m.mu_g / m.rho_g,
        },
    )
    foamdict.write(d / "constant" / "turbulenceProperties.air", {"simulationType": "laminar"})
    foamdict.write(d / "constant" / f"{CLOUD}Properties", _cloud_properties(case, cfg, collisions))
    foamdict.write_vector_field(d / "constant" / f"{CLOUD}Positions", positions)
    u, p = _fields(case)
    foamdict.write(d / "0" / "U.air", u, cls="volVectorField")
    foamdict.write(d / "0" / "p", p, cls="volScalarField")
    meta = {
        "case": case.name,
        "application": application,
        "d_p": case.d_p,
        "phi": case.phi,
        "n_particles": int(len(positions)),
        "shape": case.shape,
        "lengths": case.lengths,
        "dt": plan.dt,
        "snapshot_times": plan.snapshot_times,
        "snapshot_steps": plan.snapshot_steps,
        "baseline_times": plan.baseline_times,
        "baseline_every": plan.baseline_every,
        "steps_per_snapshot": plan.steps_per_snapshot,
        "pressure_jump": pressure_jump(case),
        "tsuji_alpha": physics.tsuji_alpha(m.restitution) if collisions else None,
        "plan": list(plan.reasons)
        + (
            [
                f"adjustable step: maxCo {cfg['solver']['max_courant']}, never above dt; the "
                "step count (and the cost model's estimate) is then a lower bound"
            ]
            if cfg["solver"].get("max_courant") is not None
            else []
        ),
        "material": {k: getattr(m, k) for k in m.__dataclass_fields__},
        "interpolation": cfg["solver"]["interpolation"],
        "warmup_end": plan.warmup_intervals * plan.steps_per_snapshot * plan.dt,
        "drive_correction": bool(cfg["solver"]["drive_correction"]),
        # null: the fixed step dt; else OpenFOAM adjusts the step (at most dt) to this Courant
        "max_courant": cfg["solver"].get("max_courant"),
        # the runner restarts the solver from its last write after about this many steps
        # (0: only where it must); how it runs, not what it computes (runner.RUNNER_KEYS)
        "restart_every": int(cfg["solver"].get("restart_every", 0)),
        # each solver start from a written time reads its cloud put in cell order first
        "sort_parcels": bool(cfg["solver"].get("sort_parcels", False)),
    }
    (d / "coarsedrag.json").write_text(json.dumps(meta, indent=2))
    return d
