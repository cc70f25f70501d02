"""The findings of gearbox maps (docs/findings.md, README), each re-solved at its design."""

import numpy as np
import pytest

from actuopt.config import load_config
from actuopt.problem.jump import JumpProblem

# The landing and the MuJoCo replay add columns, not heights: not under test here.
U8 = ['gearbox.map="compact-u8"', "leg.count_actuator_mass=true", 'task.landing="none"',
      "simulator.replay=false"]


@pytest.mark.slow
def test_mini_cheetah_1dof_optimum_with_the_u8_map():
    """'10.36, 0.4750 m, compound, 0.687 kg, efficiency 0.947'."""
    config = load_config("mini-cheetah-1dof", overrides=U8)
    result = JumpProblem(config).solve(10.364)
    assert result.height_m == pytest.approx(0.4750, abs=5e-4)
    assert result.check.check_error < 0.01
    gearbox_map = config.gearbox.gearbox_map()
    assert gearbox_map.kind(10.364) == "compound"
    assert float(gearbox_map.value("mass_kg", 10.364)) == pytest.approx(0.687, abs=5e-4)
    assert float(gearbox_map.value("efficiency", 10.364)) == pytest.approx(0.947, abs=5e-4)
    # The ideal gearbox with that actuator at every ratio jumps higher at the same ratio.
    ideal = load_config("mini-cheetah-1dof", overrides=[
        'task.landing="none"', "leg.count_actuator_mass=true", "motor.mass=0.687"])
    assert JumpProblem(ideal).solve(10.364).height_m > result.height_m * 1.04


@pytest.mark.slow
def test_mini_cheetah_2dof_optimum_with_the_u8_map():
    """'hip 4.75 / knee 4.27, 0.7473 m'."""
    config = load_config("mini-cheetah-2dof", overrides=U8)
    result = JumpProblem(config).solve(4.750, 4.268)
    assert result.height_m == pytest.approx(0.7473, abs=1e-3)
    assert result.check.check_error < 0.01


def _positive_work(trajectory) -> float:
    """The joints' positive work [J], each joint's power max(tau*w, 0) integrated on the
    node series read linearly between nodes (joint side: through an ideal gearbox the
    motor's work), by the trapezoid rule on 50 sub-steps per interval."""
    t = np.unique(np.concatenate([np.linspace(a, b, 51)
                                  for a, b in zip(trajectory.t[:-1], trajectory.t[1:])]))
    work = 0.0
    for torque, speed in zip(np.atleast_2d(trajectory.joint_torque),
                             np.atleast_2d(trajectory.joint_speed)):
        power = np.interp(t, trajectory.t, torque) * np.interp(t, trajectory.t, speed)
        work += float(np.sum(0.5 * (np.maximum(power[1:], 0) + np.maximum(power[:-1], 0))
                             * np.diff(t)))
    return work


@pytest.mark.slow
def test_mini_cheetah_2dof_front_points():
    """'0.7774 m for 23.37 J at (5.06, 4.45) ... 0.5685 m for 15.37 J at (6.06, 4.37)':
    two points of the front re-solved at their ratios by the least-energy program from
    its cold starts, checked, their positive work integrated apart from the package. The
    front's point is feasible at its ratios, so the re-solve needs no more energy; the
    front's points are local optima, within 1% of the re-solve (docs/findings.md). (The
    top point, 2e-4 below the height optimum, has too small a feasible set for a cold
    solve at rounded ratios.)"""
    from actuopt.ocp.task import JumpTask
    from actuopt.optimize.pareto import stance_energy
    from actuopt.problem.jump import settle

    for level, ratios, energy in ((0.777356, (5.055684, 4.453570), 23.37),
                                  (0.568514, (6.059611, 4.371231), 15.37)):
        config = load_config("mini-cheetah-2dof", overrides=[
            'task.landing="none"', 'task.goal="energy"', f"task.min_height={level}",
            'task.energy="mechanical"', "simulator.replay=false"])
        result = settle(config, JumpProblem(config).solve(*ratios))
        assert result.passed and result.height_m >= level * (1 - 1e-6)
        work = _positive_work(result.trajectory)
        assert work == pytest.approx(stance_energy(JumpTask(config), result, "mechanical"),
                                     rel=1e-4)
        assert energy * 0.99 < work < energy * (1 + 2e-3)


@pytest.mark.slow
def test_mini_cheetah_module_as_sold_on_the_1dof_leg():
    """'mini-cheetah as sold: 0.524 m at 6:1' (the selection's as-sold column), re-solved
    alone: the module's 0.48 kg on the body, the U8 map's efficiency at 6:1."""
    from actuopt.problem.jump import settle
    from actuopt.studies.as_sold import as_sold_config
    from actuopt.studies.selection import motor_config

    base = motor_config(load_config("mini-cheetah-1dof", overrides=U8), "mini-cheetah")
    config = as_sold_config(base, "mini-cheetah")
    result = settle(config, JumpProblem(config).solve(6.0))
    assert result.passed
    assert result.height_m == pytest.approx(0.5241, abs=5e-4)
