"""Flags: each one raised on a case that has it, and not on one that does not."""

import numpy as np
import pytest

from actuopt.config import load_config
from actuopt.solve import design_flags
from actuopt.sweep import _cross_design_flags


def _result(force, foot_x=None, spread=0.0, dof=1):
    n = len(force)
    controls = np.zeros((dof, n))
    return {
        "ground_force": np.asarray(force, float),
        "foot_x": np.zeros(n) if foot_x is None else np.asarray(foot_x),
        "hip_ratio": 10.0, "knee_ratio": 10.0 if dof == 2 else float("nan"),
        "control_joint_speed": np.zeros((dof, n)), "controls": controls,
        "start_spread": spread,
    }


CONFIG = load_config("seed-1dof")


def test_double_jump_needs_force_to_come_back():
    bounce = design_flags(CONFIG, _result([20, 30, 0.0, 0.0, 40, 10]))
    assert "double_jump" in bounce["flags"]
    takeoff = design_flags(CONFIG, _result([20, 30, 40, 10, 0.0, 0.0]))
    assert "double_jump" not in takeoff["flags"]


def test_foot_slip_threshold():
    slip = design_flags(CONFIG, _result([10] * 4, foot_x=[0, 0.02, 0.06, 0.08]))
    assert "foot_slip" in slip["flags"] and slip["foot_travel_m"] == pytest.approx(0.08)
    still = design_flags(CONFIG, _result([10] * 4, foot_x=[0, 0.01, 0.02, 0.01]))
    assert "foot_slip" not in still["flags"]


def test_multimodal_when_starts_disagree():
    assert "multimodal" in design_flags(CONFIG, _result([10] * 3, spread=0.05))["flags"]
    assert "multimodal" not in design_flags(CONFIG, _result([10] * 3, spread=0.001))["flags"]


def test_bang_bang_fraction_on_the_boundary():
    motor = CONFIG.motor.motor()
    speeds = np.linspace(0.0, 18.0, 20)
    on_edge = np.minimum(10 * motor.saturation_torque,
                         10 * motor.line_intercept + 100 * motor.line_slope * speeds)
    result = _result([10] * 20)
    result["control_joint_speed"] = speeds[None]
    result["controls"] = on_edge[None]
    assert design_flags(CONFIG, result)["bang_bang_fraction"] == pytest.approx(1.0)
    result["controls"] = 0.5 * on_edge[None]
    flags = design_flags(CONFIG, result)
    assert flags["bang_bang_fraction"] < 0.1 and "bang_bang" not in flags["flags"]


def test_no_jump_is_far_below_neighbours():
    heights = [0.50, 0.52, 0.05, 0.53, 0.51]
    results = {(i, 0): {"success": True, "height_m": h, "flags": ""} for i, h in enumerate(heights)}
    _cross_design_flags(CONFIG, results, (5, 1))
    assert [("no_jump" in results[(i, 0)]["flags"]) for i in range(5)] == [False, False, True, False, False]
