"""Transcriptions: each converges to the same continuous optimum and is checked."""

import pytest

from actuopt.config import load_config
from actuopt.problem.jump import solve
from actuopt.result import Flag, JumpResult
from actuopt.check.oracle import bang_bang_jump
from actuopt.ocp.task import JumpTask

BASE = ["task.countermovement=false"]


@pytest.mark.parametrize("method, intervals, tolerance", [
    # Hermite-Simpson on 40 intervals is the fast tier's oracle test (check/test_oracle.py).
    pytest.param("hermite_simpson", 40, 0.005, marks=pytest.mark.slow),
    pytest.param("trapezoidal", 80, 0.01, marks=pytest.mark.slow),
    pytest.param("backward_euler", 200, 0.03, marks=pytest.mark.slow),  # the seed's: test_seed
])
def test_transcriptions_agree_with_the_oracle(method, intervals, tolerance):
    config = load_config("mini-cheetah-1dof", overrides=BASE + [
        f'task.transcription="{method}"', f"task.intervals={intervals}"])
    result = solve(config, 12.0, continuation=False)
    oracle = bang_bang_jump(JumpTask(config), 12.0)
    assert result.success
    assert result.height_m == pytest.approx(oracle["height"], rel=tolerance)
    assert result.check.resim_height_m == pytest.approx(oracle["height"], rel=tolerance)


def test_failure_is_reported_as_failure():
    config = load_config("mini-cheetah-1dof", overrides=["solver.max_iter=2"])
    result = solve(config, 10.0, continuation=False)
    assert not result.success
    assert result.status.startswith("failed")
    assert result.height_m != result.height_m  # NaN, never a height
    assert result.flags == {Flag.FAILED}
    assert result.row()["flags"] == "failed"


def test_result_is_a_jump_result_with_samples():
    result = solve(load_config("mini-cheetah-1dof"), 10.0, continuation=False)
    assert isinstance(result, JumpResult)
    mid = result.trajectory.t[-1] / 2
    assert result.sample("angles", [mid]).shape == (1, 1)
    assert result.trajectory.sample("angles", [mid]).shape == (1, 1)


def test_torque_rate_integral_is_the_squared_relative_torque_rate_over_time():
    import casadi as ca
    import numpy as np

    from actuopt.problem.jump import transcription_for

    config = load_config("mini-cheetah-2dof", overrides=["task.intervals=4"])
    tr = transcription_for(config)
    task = JumpTask(config)
    p = task.parameters(6.0, 8.0)
    integral = ca.Function("rate", [tr.controls, tr.stance_time, tr.p],
                           [tr.torque_rate_integral()])
    controls = np.array([[0.0, 3.0, 3.0, -1.0, 2.0], [1.0, 1.0, 0.0, 0.0, 5.0]])
    stance = 0.4
    steps = np.diff(tr.node_fractions()) * stance
    peak = np.array([[6.0], [8.0]]) * config.motor.motor().saturation_torque
    expected = np.sum((np.diff(controls, axis=1) / peak) ** 2 / steps)
    assert float(integral(controls, stance, p)) == pytest.approx(expected, rel=1e-12)


@pytest.mark.slow
def test_torque_smoothing_makes_the_folded_crouch_checkable():
    """Hip 9, knee 4.5: the leg folds flat onto the thigh's 0 deg stop. Unpriced, the
    optimizer holds it there by switching the hip torque between its limits at every
    node, which no mesh of this size resolves: replayed open loop, the jump is half as
    high. A small price on the torque rate removes the chatter at a cost of under 1% of
    height, and the solution passes even the open-loop replay."""
    mesh = "task.intervals=40"  # the mesh of the measurement (README)
    apart = "simulator.replay=false"  # actuopt's own replays are under test
    plain = load_config("mini-cheetah-2dof", overrides=[mesh, apart, "task.torque_smoothing=0"])
    smooth = load_config("mini-cheetah-2dof",
                         overrides=[mesh, apart, "task.torque_smoothing=1e-5"])
    chattering = solve(plain, 9.0, 4.5, continuation=False)
    smoothed = solve(smooth, 9.0, 4.5, continuation=False)
    assert chattering.check.resim_error > 0.1
    assert smoothed.check.resim_error < 0.01
    assert smoothed.height_m == pytest.approx(chattering.height_m, rel=0.01)
    assert smoothed.height_m < chattering.height_m  # the price costs a little height


@pytest.mark.slow
def test_hip_clearance_keeps_the_body_off_the_ground():
    overrides = ["task.intervals=20", 'solver.starts=["countermovement"]']
    free = solve(load_config("mini-cheetah-2dof", overrides=overrides), 6.0, 6.0, continuation=False)
    kept = solve(load_config("mini-cheetah-2dof", overrides=overrides + [
        "leg.hip_clearance=0.15"]), 6.0, 6.0, continuation=False)
    assert free.success and kept.success
    assert free.trajectory.hip_height.min() < 0.14  # the unconstrained crouch goes lower
    assert kept.trajectory.hip_height.min() >= 0.15 - 1e-6
