"""Transcriptions: each converges to the same continuous optimum and is checked."""

import pytest

import actuopt
from actuopt.config import load_config
from actuopt.simulate import bang_bang_jump
from actuopt.task import JumpTask

BASE = ["task.countermovement=false"]


@pytest.mark.parametrize("method, intervals, tolerance", [
    ("hermite_simpson", 40, 0.005),
    ("trapezoidal", 80, 0.01),
    ("backward_euler", 200, 0.03),
])
def test_transcriptions_agree_with_the_oracle(method, intervals, tolerance):
    config = load_config("mini-cheetah-1dof", overrides=BASE + [
        f'task.transcription="{method}"', f"task.intervals={intervals}"])
    result = actuopt.solve(config, 12.0)
    oracle = bang_bang_jump(JumpTask(config), 12.0)
    assert result.success
    assert result.height_m == pytest.approx(oracle["height"], rel=tolerance)
    assert result.resim_height_m == pytest.approx(oracle["height"], rel=tolerance)


def test_failure_is_reported_as_failure():
    config = load_config("mini-cheetah-1dof", overrides=["solver.max_iter=2"])
    result = actuopt.solve(config, 10.0)
    assert not result.success
    assert result.status.startswith("failed")
    assert result.height_m != result.height_m  # NaN, never a height
    assert result.flags == "failed"


def test_result_is_an_optimize_result_with_samples():
    from scipy.optimize import OptimizeResult
    result = actuopt.solve(load_config("mini-cheetah-1dof"), 10.0)
    assert isinstance(result, OptimizeResult)
    mid = result.t[-1] / 2
    assert result.sample("angles", [mid]).shape == (1, 1)
