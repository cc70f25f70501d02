"""A sweep on the planar monoped: each design as `JumpProblem` solves it alone, with
the planar columns in the table."""

import pytest

from actuopt import JumpProblem, load_config
from actuopt.sweep import run_sweep


@pytest.mark.slow
def test_a_planar_sweep_solves_each_design_as_the_problem_does():
    config = load_config("mini-cheetah-planar", overrides=[
        'solver.starts=["countermovement"]'])
    sweep = run_sweep(config, [5.0], [5.0], workers=1)
    alone = JumpProblem(config).solve(5.0, 5.0)
    row = sweep.result_at(5.0, 5.0)
    assert row.check.passed_by and alone.check.passed_by
    assert row.height_m == pytest.approx(alone.height_m, rel=1e-6)
    assert row.planar.friction_ratio == pytest.approx(config.ground.friction, rel=1e-6)
    assert abs(row.planar.touchdown_pitch_deg) <= config.task.landing_pitch_deg + 1e-6
    assert {"friction_ratio", "touchdown_pitch_deg"} <= set(sweep.table.columns)
