"""Configuration: every scene validates; every documented error is caught, all at once."""

import copy
from pathlib import Path

import pytest

from coarsedrag import config

SCENES = sorted(p.stem for p in (config.ROOT / "config" / "scenes").glob("*.yaml"))


@pytest.fixture
def demo():
    return config.load()


@pytest.mark.parametrize("scene", SCENES)
def test_every_scene_validates(scene):
    cfg = config.validate(config.load(scene))
    assert cfg["scene"] == scene
    assert config.cases(cfg)


def test_scenes_exist():
    assert set(SCENES) >= {"smoke", "demo", "workstation", "paper"}


def test_paper_scene_is_the_paper_study():
    cfg = config.validate(config.load("paper"))
    pairs = {(c["d_p"], c["phi"]) for c in cfg["cases"]}
    assert pairs == {
        (75e-6, 0.02),
        (75e-6, 0.1),
        (75e-6, 0.3),
        (150e-6, 0.02),
        (150e-6, 0.1),
        (150e-6, 0.2),
        (300e-6, 0.02),
        (300e-6, 0.1),
        (300e-6, 0.2),
    }
    assert cfg["domain"] == {"size_dp": [240, 240, 960], "cell_dp": 3}
    assert cfg["schedule"] == {
        "warmup_tau": 10,
        "snapshot_every_tau": 1,
        "snapshots": 20,
        "baseline_snapshots": 3,
        "baseline_until_tau": 0.3,
    }
    case = config.cases(cfg)[0]
    assert case.shape == (80, 80, 320)
    assert cfg["material"] == {
        "rho_p": 1500.0,
        "rho_g": 1.3,
        "mu_g": 1.8e-5,
        "gravity": 9.81,
        "young": 1.0e6,
        "poisson": 0.42,
        "restitution": 0.9,
        "friction": 0.5,
    }
    # Delta_f / d_p = 9 ... 51, as in the paper
    assert [w * 3 for w in cfg["analysis"]["filter_cells"]] == [9, 15, 21, 27, 33, 39, 45, 51]


def _problems(cfg):
    with pytest.raises(config.ConfigError) as info:
        config.validate(cfg)
    return info.value.problems, str(info.value)


def test_phi_at_or_above_phi_max(demo):
    demo["cases"] = [{"d_p": 75e-6, "phi": 0.6}]
    problems, msg = _problems(demo)
    assert any("cases.0.phi" in p and "phi_max" in p for p in problems)


def test_even_filter_width(demo):
    demo["analysis"]["filter_cells"] = [3, 4]
    problems, _ = _problems(demo)
    assert any("filter_cells.1" in p and "odd" in p for p in problems)


def test_filter_wider_than_domain(demo):
    demo["analysis"]["filter_cells"] = [3, 11]  # demo box is 8 cells across
    problems, _ = _problems(demo)
    assert any("filter_cells.1" in p and "wider than the domain" in p for p in problems)


def test_nonpositive_diameter(demo):
    demo["cases"] = [{"d_p": 0.0, "phi": 0.1}]
    problems, _ = _problems(demo)
    assert any(p.startswith("cases.0.d_p") for p in problems)


def test_unknown_backend(demo):
    demo["backend"] = "fluent"
    problems, _ = _problems(demo)
    assert any(p.startswith("backend") and "fluent" in p for p in problems)


def test_all_problems_reported_together(demo):
    bad = copy.deepcopy(demo)
    bad["analysis"]["filter_cells"] = [4]
    bad["cases"] = [{"d_p": 75e-6, "phi": 0.7}]
    problems, msg = _problems(bad)
    assert len(problems) >= 2
    assert "2 problem(s)" in msg or f"{len(problems)} problem(s)" in msg
    bad["backend"] = "nope"
    bad["domain"]["cell_dp"] = -1
    problems, _ = _problems(bad)
    # both schema violations and the semantic ones that can still be checked
    assert any(p.startswith("backend") for p in problems)
    assert any(p.startswith("domain.cell_dp") for p in problems)
    assert any("odd" in p for p in problems) and any("phi_max" in p for p in problems)


def test_grid_must_divide_box(demo):
    demo["domain"]["size_dp"] = [24, 24, 50]
    problems, _ = _problems(demo)
    assert any("z edge" in p for p in problems)


def test_unknown_key_is_rejected(demo):
    demo["analysis"]["filter_widths"] = [3]
    problems, _ = _problems(demo)
    assert any("filter_widths" in p for p in problems)


def test_yaml_float_without_exponent_sign_is_caught(tmp_path: Path):
    # PyYAML reads 1.0e6 as a string: the schema must say so rather than crash later
    f = tmp_path / "s.yaml"
    f.write_text("material:\n  young: 1.0e6\n")
    cfg = config.merge(config.load(), config.load_yaml(f))
    problems, _ = _problems(cfg)
    assert any("material.young" in p and "number" in p for p in problems)


def test_case_id_and_derived_values():
    cfg = config.validate(config.load("paper"))
    names = [c.name for c in config.cases(cfg)]
    assert names[0] == "d75_phi0.020" and len(set(names)) == 9
    c = config.case_by_name(cfg, "d150_phi0.100")
    assert c.lengths[2] == pytest.approx(960 * 150e-6)
    assert c.n_particles == pytest.approx(10.56e6, rel=1e-3)


def test_non_finite_and_huge_numbers_are_refused(demo):
    demo["domain"]["size_dp"][0] = float("inf")
    demo["cases"][0]["phi"] = float("nan")
    problems, _ = _problems(demo)
    assert any(p.startswith("domain.size_dp.0") and "finite" in p for p in problems)
    assert any(p.startswith("cases.0.phi") and "finite" in p for p in problems)
    demo = config.load()
    demo["domain"]["size_dp"][0] = 1.5e305  # found by the fuzz test: used to overflow
    problems, _ = _problems(demo)
    assert any(p.startswith("domain.size_dp.0") for p in problems)


def test_binary_output_is_refused_for_cfdem_only():
    cfg = config.load("paper")
    cfg["backend"] = "cfdem"
    cfg["solver"]["write_format"] = "binary"
    with pytest.raises(config.ConfigError, match="binary is read for dpmfoam and mppic only"):
        config.validate(cfg)
    demo = config.load()
    demo["solver"]["write_format"] = "binary"
    assert config.validate(demo)["solver"]["write_format"] == "binary"


def test_the_adjustable_step_is_for_openfoam_backends_only():
    cfg = config.load("paper")
    cfg["backend"] = "cfdem"
    cfg["solver"]["max_courant"] = 0.3
    with pytest.raises(config.ConfigError, match="max_courant: the adjustable step is for"):
        config.validate(cfg)
    cfg["backend"] = "mppic"
    assert config.validate(cfg)["solver"]["max_courant"] == 0.3
    assert config.validate(config.load())["solver"]["max_courant"] is None  # the default
    cfg["solver"]["max_courant"] = 1.5  # above any explicit scheme's limit
    with pytest.raises(config.ConfigError, match="max_courant"):
        config.validate(cfg)


def test_a_closure_refuses_filters_wider_than_a_third_of_the_lateral_box():
    cfg = config.load("workstation")  # 48 d_p = 16 cells across: widths up to 5 cells
    cfg["analysis"]["filter_cells"] = [1, 3, 7]
    with pytest.raises(config.ConfigError, match=r"filter_cells.2: width 7 cells .* third"):
        config.validate(cfg)
    cfg["purpose"] = "demo"  # showing the machinery: allowed (and not a closure)
    config.validate(cfg)


def test_settings_added_later_are_left_out_only_at_their_schema_default():
    """rules/common.smk's ADDED_LATER keeps a solver key out of the case set-up (so existing
    results are not regenerated for it) only at the value that changes nothing: its schema
    default. A wrong value there would leave a real change of set-up unseen."""
    import ast

    import yaml

    text = (config.ROOT / "rules" / "common.smk").read_text()
    tree = ast.parse(text[text.index("ADDED_LATER = ") :].splitlines()[0])
    added = ast.literal_eval(tree.body[0].value)  # type: ignore[attr-defined]
    schema = yaml.safe_load((config.ROOT / "config" / "schema.yaml").read_text())
    solver = schema["properties"]["solver"]["properties"]
    assert added, "ADDED_LATER is empty: nothing to check"
    for key, value in added.items():
        assert key in solver, f"ADDED_LATER names {key!r}, not a solver setting"
        assert solver[key].get("default") == value, (key, value, solver[key].get("default"))


OVERLAYS = sorted(
    p.relative_to(config.ROOT).as_posix()
    for pattern in ("bench/*.yaml", "bench/realizations/*.yaml")
    for p in config.ROOT.glob(pattern)
)


def _overlaid(text: str, overlay: dict) -> dict:
    """The scene an overlay's own usage line names (``--configfile config/scenes/X.yaml``)
    with the overlay merged over it."""
    import re

    m = re.search(r"--configfile config/scenes/(\S+)\.yaml", text)
    assert m, "the overlay's comment names no scene to use it with"
    return config.merge(config.load(m.group(1)), overlay)


@pytest.mark.parametrize("overlay", OVERLAYS)
def test_every_bench_overlay_validates_over_the_scene_it_names(overlay):
    path = config.ROOT / overlay
    cfg = config.validate(_overlaid(path.read_text(), config.load_yaml(path)))
    assert cfg["scene"]


def test_a_misspelt_overlay_value_is_refused():
    path = config.ROOT / "bench" / "mppic-isotropy-only.yaml"
    bad = config.load_yaml(path)
    bad["solver"]["mppic"]["damping"] = "nne"
    with pytest.raises(config.ConfigError, match="damping"):
        config.validate(_overlaid(path.read_text(), bad))
