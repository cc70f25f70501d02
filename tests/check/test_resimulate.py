"""The re-simulation check: open-loop replay, and the tracked replay for unstable plans."""

import copy

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

from actuopt.config import load_config
from actuopt.check.resimulate import resimulate
from actuopt.problem.jump import JumpProblem, solve
from actuopt.ocp.parameters import model_values


@pytest.fixture(scope="module")
def one_dof():
    """A solved 1DoF design (open-loop stable, accurate mesh) and what checks it."""
    problem = JumpProblem(load_config("mini-cheetah-1dof"))
    result = problem.solve(10.5)
    return problem, result.solution, problem.task.parameters(10.5)


def test_a_consistent_plan_needs_almost_no_feedback(one_dof):
    problem, raw, p = one_dof
    check = resimulate(problem.task, problem.transcription, raw, p)
    planned = problem.task.height(raw.states[:, -1], p)
    assert check["resim_error"] < 1e-4
    assert check["tracked_height"] == pytest.approx(planned, rel=1e-3)
    assert check["feedback_energy"] < 1e-3
    assert check["check_error"] < 1e-4  # either replay passes a consistent, stable plan


def test_both_replays_agree_with_scipy(one_dof):
    """The CVODES replays against SciPy's DOP853, with the plan interpolated by SciPy's
    own cubic Hermite spline and the feedback written out here: a second path through
    the integration, the interpolant and the feedback."""
    problem, raw, p = one_dof
    task, tr = problem.task, problem.transcription
    model, mp, bandwidth = task.model, model_values(p), 300.0
    stance = raw.stance_time
    edges = tr.node_fractions() * stance
    plan = CubicHermiteSpline(edges, raw.states[0], raw.states[1])
    planned_rate = plan.derivative()

    def replay(tracked):
        x, work = raw.states[:, 0].copy(), np.zeros(2)  # feedback's, planned torque's
        for k in range(len(edges) - 1):
            t0, t1 = edges[k], edges[k + 1]
            u0, u1 = tr.control_at([t0 + 1e-12, t1 - 1e-12], raw.controls, stance)[0]

            def rhs(t, y):
                torque = u0 + (t - t0) / (t1 - t0) * (u1 - u0)
                feedback = 0.0
                if tracked:
                    inertia = float(model.mass_matrix(y[:1], mp)[0])
                    feedback = inertia * (bandwidth**2 * (plan(t) - y[0])
                                          + 2 * bandwidth * (planned_rate(t) - y[1]))
                accel = float(model.acceleration(y[:2], torque + feedback, mp))
                return [y[1], accel, feedback * y[1], abs(torque * y[1])]

            sol = solve_ivp(rhs, (t0, t1), [*x, 0.0, 0.0], method="DOP853",
                            rtol=1e-11, atol=1e-11)
            x, work = sol.y[:2, -1], work + sol.y[2:, -1]
        return x, work

    check = resimulate(task, tr, raw, p, bandwidth)
    open_loop, _ = replay(tracked=False)
    assert check["resim_height"] == pytest.approx(task.height(open_loop, p), rel=1e-7)
    held, (feedback_work, planned_work) = replay(tracked=True)
    assert check["tracked_height"] == pytest.approx(task.height(held, p), rel=1e-7)
    # The feedback's work is tiny (a consistent plan), yet its size agrees to a few digits.
    assert 0 < abs(feedback_work) / planned_work < 1e-3
    assert abs(feedback_work) / planned_work == pytest.approx(check["feedback_energy"], rel=1e-3)


@pytest.mark.parametrize("scale", [0.95, 1.05])
def test_the_tracked_replay_sees_torque_the_plan_does_not_have(one_dof, scale):
    """Scale the torque profile by 5% but keep the planned states: the plan is then
    inconsistent with its torques. Held on the plan, the leg needs the feedback to
    supply (or absorb) about the missing share of the work, so the check fails."""
    problem, raw, p = one_dof
    altered = copy.copy(raw)
    altered.controls = raw.controls * scale
    check = resimulate(problem.task, problem.transcription, altered, p)
    assert check["tracked_error"] < 0.01  # the feedback keeps it on the plan ...
    assert 0.02 < check["feedback_energy"] < 0.1  # ... by doing a few % of the work
    assert check["resim_error"] > 0.02  # and open loop, the height is off
    assert check["check_error"] > 0.02


@pytest.mark.slow  # the physical 2DoF preset from every start: seconds
def test_an_open_loop_unstable_plan_passes_the_tracked_check():
    """Hip 13, knee 1 of the physical leg: open loop, the replay diverges (a deviation
    doubles about every 7 ms of the push), but the plan is consistent: held on it, the
    leg reaches the planned height with the feedback doing a tenth of a percent of
    the work."""
    result = solve(load_config("mini-cheetah-2dof"), 13.0, 1.0, continuation=False)
    assert result.success
    check = result.check
    assert not check.resim_error < 1.0  # open loop it diverges (inf) or lands far off
    assert check.tracked_error < 0.005
    assert check.feedback_energy < 0.005
    assert check.check_error == max(check.tracked_error, check.feedback_energy)


@pytest.mark.slow  # the physical 2DoF leg from every start: seconds
def test_a_plan_the_leg_cannot_follow_fails_both_checks():
    """Hip 5, knee 1 on 40 intervals (the preset has 60 for this reason): the mesh's plan
    is not a motion of the leg under its torques: held on it, the leg needs the feedback
    to do several percent of the work."""
    # Neither the finer mesh nor the landing is under test here.
    result = solve(load_config("mini-cheetah-2dof", overrides=[
        "task.intervals=40", 'solver.refine="none"', 'task.landing="none"']), 5.0, 1.0,
        continuation=False)
    assert result.success
    assert not result.check.resim_error < 1.0
    assert result.check.feedback_energy > 0.03
    assert not result.check.passed(0.01) and result.check.passed_by == ""
    assert "pulls on the ground" in result.check.check_note


def test_the_feedback_bandwidth_is_a_setting():
    config = load_config("mini-cheetah-1dof", overrides=["solver.tracking_bandwidth=300"])
    assert config.solver.tracking_bandwidth == 300
    with pytest.raises(ValueError, match="tracking_bandwidth"):
        load_config("mini-cheetah-1dof", overrides=["solver.tracking_bandwidth=0"])
