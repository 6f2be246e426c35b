"""The workflow configuration: loading, validation, and the per-case derived quantities.

A configuration is ``config/config.yaml`` (the demo scene) with one scene file of
``config/scenes/`` merged over it. :func:`validate` checks it against
``config/schema.yaml`` and then against the physics, and reports *every* problem in
one :class:`ConfigError`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from . import physics

ROOT = Path(__file__).resolve().parents[2]
SCHEMA_PATH = ROOT / "config" / "schema.yaml"
#: Densest initial packing the packers reach reliably (LIGGGHTS insert/pack with shaking
#: places 0.3 in a few passes and fails near 0.35).
PACKING_LIMIT = 0.3


class ConfigError(ValueError):
    """A configuration with one or more problems; ``problems`` lists each."""

    def __init__(self, problems: list[str], source: str = "config") -> None:
        self.problems = problems
        lines = "\n".join(f"  - {p}" for p in problems)
        super().__init__(f"{source}: {len(problems)} problem(s):\n{lines}")


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping; a clear error if it is not one."""
    with open(path) as fh:
        data = yaml.safe_load(fh)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError([f"top level must be a mapping, got {type(data).__name__}"], str(path))
    return data


def merge(base: Mapping[str, Any], overlay: Mapping[str, Any]) -> dict[str, Any]:
    """Deep merge of ``overlay`` into ``base`` (mappings merge, everything else replaces)."""
    out = copy.deepcopy(dict(base))
    for key, value in overlay.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def load(scene: str | Path | None = None, root: Path = ROOT) -> dict[str, Any]:
    """config.yaml with a scene (a name in config/scenes or a path) merged over it."""
    cfg = load_yaml(root / "config" / "config.yaml")
    if scene is not None:
        path = Path(scene)
        if not path.suffix:
            path = root / "config" / "scenes" / f"{scene}.yaml"
        cfg = merge(cfg, load_yaml(path))
    return cfg


def schema() -> dict[str, Any]:
    return load_yaml(SCHEMA_PATH)


def _fill_defaults(cfg: dict[str, Any], sch: Mapping[str, Any]) -> None:
    for key, sub in sch.get("properties", {}).items():
        if "default" in sub and key not in cfg:
            cfg[key] = copy.deepcopy(sub["default"])
        if sub.get("type") == "object":
            cfg.setdefault(key, {})
            if isinstance(cfg[key], dict):
                _fill_defaults(cfg[key], sub)


def _non_finite(tree: Any, where: str = "") -> list[tuple[str, float]]:
    """(key path, value) of every NaN or infinite number in a nested config."""
    if isinstance(tree, float) and not math.isfinite(tree):
        return [(where or "(top level)", tree)]
    items = (
        tree.items()
        if isinstance(tree, dict)
        else enumerate(tree)
        if isinstance(tree, list)
        else ()
    )
    out: list[tuple[str, float]] = []
    for key, value in items:
        out += _non_finite(value, f"{where}.{key}" if where else str(key))
    return out


def _where(error: jsonschema.ValidationError) -> str:
    return ".".join(str(p) for p in error.absolute_path) or "(top level)"


def case_id(d_p: float, phi: float) -> str:
    """Wildcard-safe name of a case, e.g. ``d75_phi0.100`` for 75 um at <phi> = 0.1."""
    return f"d{d_p * 1e6:g}_phi{phi:.3f}"


def validate(cfg: Mapping[str, Any], source: str = "config") -> dict[str, Any]:
    """Check a configuration; return it with defaults filled, or raise ConfigError.

    Checks the JSON schema first (all violations), then the semantics: <phi> below
    phi_max and the packing limit, odd filter widths no wider than the box, a grid
    that divides the box, distinct cases, parcels smaller than the particle count.
    """
    out = copy.deepcopy(dict(cfg))
    sch = schema()
    problems = [f"{where}: {value!r} is not a finite number" for where, value in _non_finite(out)]
    problems += [
        f"{_where(e)}: {e.message}"
        for e in sorted(jsonschema.Draft202012Validator(sch).iter_errors(out), key=str)
    ]
    _fill_defaults(out, sch)
    try:
        problems += semantic_problems(out)
    except (KeyError, TypeError, ValueError, AttributeError, ZeroDivisionError, OverflowError):
        if not problems:  # a schema-valid config must never break the semantic checks
            raise
    if problems:
        raise ConfigError(problems, source)
    return out


def semantic_problems(cfg: Mapping[str, Any]) -> list[str]:
    """Every physical or logical inconsistency of a schema-valid configuration."""
    problems: list[str] = []
    ana = cfg["analysis"]
    dom = cfg["domain"]
    phi_max = ana["phi_max"]
    cells = []
    for axis, edge in zip("xyz", dom["size_dp"], strict=True):
        n = edge / dom["cell_dp"]
        if abs(n - round(n)) > 1e-9:
            problems.append(
                f"domain.size_dp: the {axis} edge {edge} d_p is not a whole number of "
                f"cells of {dom['cell_dp']} d_p"
            )
        cells.append(max(1, round(n)))
    seen: set[str] = set()
    for i, case in enumerate(cfg["cases"]):
        phi, d_p = case["phi"], case["d_p"]
        if phi >= phi_max:
            problems.append(f"cases.{i}.phi: <phi> = {phi} must be below phi_max = {phi_max}")
        elif phi > PACKING_LIMIT:
            problems.append(
                f"cases.{i}.phi: <phi> = {phi} is above {PACKING_LIMIT}, the densest "
                "initial packing the packer reaches"
            )
        if d_p > 0.01:
            problems.append(f"cases.{i}.d_p: {d_p} m is not a particle diameter (give metres)")
        name = case_id(d_p, phi)
        if name in seen:
            problems.append(f"cases.{i}: duplicate case {name}")
        seen.add(name)
    for i, width in enumerate(ana["filter_cells"]):
        if width % 2 == 0:
            problems.append(
                f"analysis.filter_cells.{i}: width {width} is even; box filters are centred "
                "on a cell, so widths must be odd (1, 3, 5, ...)"
            )
        if width > min(cells):
            problems.append(
                f"analysis.filter_cells.{i}: width {width} cells is wider than the domain "
                f"({min(cells)} cells along its shortest edge)"
            )
        elif cfg.get("purpose") == "closure" and width > min(cells[:2]) / 3:
            problems.append(
                f"analysis.filter_cells.{i}: width {width} cells is wider than a third of the "
                f"lateral box ({min(cells[:2])} cells): its filtered fields are dominated by the "
                "periodic images, so a closure (purpose: closure) may not use it; widths up "
                f"to {(int(min(cells[:2]) // 3) - 1) | 1} cells are allowed"
            )
    if len(set(ana["filter_cells"])) != len(ana["filter_cells"]):
        problems.append("analysis.filter_cells: widths repeat")
    if ana["phi_bin_width"] >= ana["phi_bin_max"]:
        problems.append("analysis.phi_bin_width: must be smaller than phi_bin_max")
    box_dp3 = math.prod(dom["size_dp"])
    for case in cfg["cases"]:
        n = round(case["phi"] * box_dp3 / (math.pi / 6.0))
        for n_p in ana["parcel_sizes"]:
            if n_p > n:
                problems.append(
                    f"analysis.parcel_sizes: n_p = {n_p} exceeds the {n} particles of case "
                    f"{case_id(case['d_p'], case['phi'])}"
                )
    if cfg["backend"] == "cfdem" and cfg["solver"].get("max_courant") is not None:
        problems.append(
            "solver.max_courant: the adjustable step is for dpmfoam and mppic; cfdem couples "
            "at a fixed CFD step (leave it null)"
        )
    if cfg["backend"] == "cfdem" and cfg["solver"]["tasks"] < 1:
        problems.append("solver.tasks: cfdem needs at least one task")
    if cfg["backend"] == "cfdem" and cfg["solver"]["write_format"] != "ascii":
        problems.append(
            "solver.write_format: binary is read for dpmfoam and mppic only; the cfdem reader "
            "needs ascii CFD fields"
        )
    return problems


@dataclass(frozen=True)
class Case:
    """One (d_p, <phi>) simulation of a scene, with its derived scales."""

    d_p: float
    phi: float
    size_dp: tuple[float, float, float]
    cell_dp: float
    material: physics.Material

    @property
    def name(self) -> str:
        return case_id(self.d_p, self.phi)

    @property
    def lengths(self) -> tuple[float, float, float]:
        """Box edges [m]."""
        return (self.size_dp[0] * self.d_p, self.size_dp[1] * self.d_p, self.size_dp[2] * self.d_p)

    @property
    def shape(self) -> tuple[int, int, int]:
        """Cells along x, y, z."""
        return (
            round(self.size_dp[0] / self.cell_dp),
            round(self.size_dp[1] / self.cell_dp),
            round(self.size_dp[2] / self.cell_dp),
        )

    @property
    def cell_size(self) -> float:
        return self.cell_dp * self.d_p

    @property
    def box_volume(self) -> float:
        return math.prod(self.lengths)

    @property
    def n_particles(self) -> int:
        return physics.particle_count(self.phi, self.box_volume, self.d_p)

    @property
    def tau_p(self) -> float:
        return physics.stokes_relaxation_time(self.d_p, self.material.rho_p, self.material.mu_g)

    @property
    def v_t(self) -> float:
        m = self.material
        return physics.stokes_terminal_velocity(self.d_p, m.rho_p, m.rho_g, m.mu_g, m.gravity)

    @property
    def froude(self) -> float:
        return physics.froude_number(self.v_t, self.material.gravity, self.d_p)


def material(cfg: Mapping[str, Any]) -> physics.Material:
    return physics.Material(**{k: float(v) for k, v in cfg["material"].items()})


def cases(cfg: Mapping[str, Any]) -> list[Case]:
    """The cases of a validated configuration, in config order."""
    mat = material(cfg)
    dom = cfg["domain"]
    size = (float(dom["size_dp"][0]), float(dom["size_dp"][1]), float(dom["size_dp"][2]))
    return [
        Case(float(c["d_p"]), float(c["phi"]), size, float(dom["cell_dp"]), mat)
        for c in cfg["cases"]
    ]


def case_by_name(cfg: Mapping[str, Any], name: str) -> Case:
    for case in cases(cfg):
        if case.name == name:
            return case
    known = ", ".join(c.name for c in cases(cfg))
    raise ConfigError([f"no case named {name!r}; the scene has {known}"])
