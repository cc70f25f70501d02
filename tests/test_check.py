"""The re-simulation check: open-loop replay, and the tracked replay for unstable plans."""

import copy

import numpy as np
import pytest

import actuopt
from actuopt.config import load_config
from actuopt.simulate import resimulate
from actuopt.solve import DesignSolver


@pytest.fixture(scope="module")
def one_dof():
    """A solved 1DoF design (open-loop stable, accurate mesh) and what checks it."""
    solver = DesignSolver(load_config("mini-cheetah-1dof"))
    result, raw = solver.solve(10.5)
    return solver, raw, solver.task.parameters(10.5)


def test_a_consistent_plan_needs_almost_no_feedback(one_dof):
    solver, raw, p = one_dof
    check = resimulate(solver.task, solver.transcription, raw, p)
    planned = solver.task.height(raw.states[:, -1], p)
    assert check["resim_error"] < 1e-4
    assert check["tracked_height"] == pytest.approx(planned, rel=1e-3)
    assert check["feedback_energy"] < 1e-3
    assert check["check_error"] < 1e-4  # either replay passes a consistent, stable plan


@pytest.mark.parametrize("scale", [0.95, 1.05])
def test_the_tracked_replay_sees_torque_the_plan_does_not_have(one_dof, scale):
    """Scale the torque profile by 5% but keep the planned states: the plan is then
    inconsistent with its torques. Held on the plan, the leg needs the feedback to
    supply (or absorb) about the missing share of the work, so the check fails."""
    solver, raw, p = one_dof
    altered = copy.copy(raw)
    altered.controls = raw.controls * scale
    check = resimulate(solver.task, solver.transcription, altered, p)
    assert check["tracked_error"] < 0.01  # the feedback keeps it on the plan ...
    assert 0.02 < check["feedback_energy"] < 0.1  # ... by doing a few % of the work
    assert check["resim_error"] > 0.02  # and open loop, the height is off
    assert check["check_error"] > 0.02


def test_an_open_loop_unstable_plan_passes_the_tracked_check():
    """Hip 13, knee 1 of the physical leg: open loop, the replay diverges (a deviation
    doubles about every 7 ms of the push), but the plan is consistent: held on it, the
    leg reaches the planned height with the feedback doing a tenth of a percent of
    the work."""
    result = actuopt.solve(load_config("mini-cheetah-2dof"), 13.0, 1.0)
    assert result.success
    assert not result.resim_error < 1.0  # open loop it diverges (inf) or lands far off
    assert result.tracked_error < 0.005
    assert result.feedback_energy < 0.005
    assert result.check_error == max(result.tracked_error, result.feedback_energy)


def test_a_plan_the_leg_cannot_follow_fails_both_checks():
    """Hip 5, knee 1: the mesh's plan is not a motion of the leg under its torques:
    held on it, the leg needs the feedback to do several percent of the work."""
    result = actuopt.solve(load_config("mini-cheetah-2dof"), 5.0, 1.0)
    assert result.success
    assert not result.resim_error < 1.0
    assert result.feedback_energy > 0.03
    assert result.check_error > 0.03


def test_the_feedback_bandwidth_is_a_setting():
    config = load_config("mini-cheetah-1dof", overrides=["solver.tracking_bandwidth=300"])
    assert config.solver.tracking_bandwidth == 300
    with pytest.raises(ValueError, match="tracking_bandwidth"):
        load_config("mini-cheetah-1dof", overrides=["solver.tracking_bandwidth=0"])
