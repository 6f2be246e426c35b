"""The scene warnings: a closure box is judged against L = v_t^2/g (1 L across, 4 L along)."""

from __future__ import annotations

import pytest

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


def warmup_warnings(cfg):
    return [w for w in scene.warnings(config.validate(cfg)) if w.startswith("schedule.warmup")]


def test_a_closure_warm_up_shorter_than_its_boxs_start_up_is_flagged():
    # 50 um: L = 22.6 d_p, the clusters box 66 d_p = 2.9 L across: 10 + 29 tau_p
    (case,) = config.cases(config.validate(config.load("clusters")))
    assert scene.startup_tau(case) == pytest.approx(10 + 10 * 66 / 22.6, rel=0.01)
    assert warmup_warnings(config.load("clusters")) == []  # 42 tau_p
    # its first try, 28 tau_p: still rising at 38 tau_p (README); flagged
    (w,) = warmup_warnings(config.load("clusters-38tau"))
    assert "warmup_tau = 28" in w and "about 39 tau_p" in w and "extrapolated" not in w
    assert "coarsedrag startup" in w
    # 1 L across at 75 um (clusters-fr88, 25 tau_p): within what 1 L boxes needed
    assert warmup_warnings(config.load("clusters-fr88")) == []
    # the paper's 75 um box, 3.7 L, beyond the boxes measured: said so
    (w,) = warmup_warnings(config.load("paper"))
    assert "d75_phi" in w and "extrapolated to 3.7 L" in w
    # a demo is not judged
    cfg = config.load("clusters-38tau")
    cfg["purpose"] = "demo"
    assert warmup_warnings(cfg) == []


def test_the_warm_up_follows_the_narrower_lateral_edge_and_one_warning_is_given():
    cfg = config.load("clusters-fr88")  # 75 um: L = 64.7 d_p
    cfg["domain"]["size_dp"] = [48, 96, 264]  # 0.74 L and 1.5 L across
    cfg["analysis"]["filter_cells"] = [1, 3, 5]
    cfg["schedule"]["warmup_tau"] = 12
    (case,) = config.cases(config.validate(cfg))
    assert scene.startup_tau(case) == pytest.approx(10 + 10 * 48 / 64.7, rel=0.01)
    (w,) = warmup_warnings(cfg)
    assert "about 17 tau_p" in w and "extrapolated to 0.74 L" in w  # below the boxes measured
    cfg["schedule"]["warmup_tau"] = 4  # under 5 tau_p: that warning alone
    (w,) = warmup_warnings(cfg)
    assert "shorter than 5 tau_p" in w
