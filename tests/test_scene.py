"""The scene warnings: a closure box is judged against L = v_t^2/g (1 L across, 4 L along)."""

from __future__ import annotations

from coarsedrag import config, scene


def box_warnings(cfg):
    return [w for w in scene.warnings(config.validate(cfg)) if w.startswith("BOX-LIMITED")]


def test_the_clusters_scene_is_not_box_limited():
    assert box_warnings(config.load("clusters")) == []  # 2.9 L across, 11.7 L along


def test_a_closure_box_below_one_l_across_is_flagged_by_axis():
    cfg = config.load("clusters")  # 50 um: L = 22.6 d_p
    cfg["domain"]["size_dp"] = [21, 21, 264]
    cfg["analysis"]["filter_cells"] = [1]
    (w,) = box_warnings(cfg)
    assert "x = 21 d_p < 23" in w and "y = 21 d_p < 23" in w and "z =" not in w
    cfg["domain"]["size_dp"] = [24, 24, 84]  # 3.7 L along gravity: under 4
    (w,) = box_warnings(cfg)
    assert "z = 84 d_p < 90" in w and "x =" not in w


def test_only_closures_are_judged():
    cfg = config.load("clusters-small")  # purpose demo, 1 L across
    cfg["domain"]["size_dp"] = [12, 12, 48]
    cfg["analysis"]["filter_cells"] = [1, 3]
    assert box_warnings(cfg) == []


def test_the_papers_boxes_are_box_limited_above_75_um():
    flagged = {w.split(":")[1].strip() for w in box_warnings(config.load("paper"))}
    assert flagged == {f"d{d}_phi{p}" for d in (150, 300) for p in ("0.020", "0.100", "0.200")}


def test_the_physics_summary_names_the_forces_each_backend_applies():
    # DPMFoam and MPPICFoam: OpenFOAM's WenYuDrag and gravity, no pressure-gradient force on
    # the particles (model B); CFDEMcoupling as set up: model A with gradPForce
    for backend in ("dpmfoam", "mppic"):
        cfg = config.load("smoke")
        cfg["backend"] = backend
        drag = next(x for x in scene.physics_summary(config.validate(cfg)) if x.startswith("drag"))
        assert "model B" in drag and "no pressure-gradient force" in drag, drag
    cfg = config.load("paper")
    cfg["backend"] = "cfdem"
    drag = next(x for x in scene.physics_summary(config.validate(cfg)) if x.startswith("drag"))
    assert "model A" in drag and "gradPForce" in drag, drag
