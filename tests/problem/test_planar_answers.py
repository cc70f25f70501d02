"""The README's answers on the free planar body: the 2DoF preset's leg at its optimum and
as built, and the monoped's distance towards its knees at (5, 5) and at its optimum
against the height's (a module of their own, so that pytest-xdist runs them beside the
planar base's other tests).

Each design is solved from the one start that reaches its answer (`optimize` solved it
from every start, and both agree to 5e-5 m or better: docs/findings.md), which halves the
module's time; the numbers asserted are the README's."""

import pytest

from actuopt import JumpProblem, load_config

from helpers import planar


@pytest.mark.slow
def test_the_readme_answer_off_the_rail():
    """README: the 2DoF preset's leg on the free body, at `optimize`'s answer (4.54,
    4.95), 0.6552 m with the friction cone and the pitch at touchdown binding; as built
    (6, 9.33) 0.4554 m."""
    config = load_config("mini-cheetah-2dof", overrides=[
        'leg.base="planar"', 'task.landing="none"', 'solver.starts=["extension"]'])
    problem = JumpProblem(config)
    best = problem.solve(4.538589, 4.954993)
    assert best.check.passed_by, best.check.check_note
    assert best.height_m == pytest.approx(0.6552, abs=5e-4)
    assert best.planar.friction_ratio == pytest.approx(config.ground.friction, rel=1e-3)
    assert abs(best.planar.touchdown_pitch_deg) == pytest.approx(
        config.task.landing_pitch_deg, rel=1e-3)
    built = problem.solve(6.0, 9.33)
    assert built.check.passed_by and built.height_m == pytest.approx(0.4554, abs=5e-4)
    assert built.height_m < best.height_m


@pytest.mark.slow
def test_the_monoped_jumps_furthest_towards_its_knees():
    """`task.travel = "backward"`: the distance towards the side the knees point to. With
    the presets' joint limits the monoped at (5, 5) goes 1.112 m that way, checked, its
    foot's force on the cone's edge and the pitch at touchdown on its bound; the goal's
    value is the travel with its sign turned."""
    config = planar('task.goal="distance"', 'task.travel="backward"',
                    'solver.starts=["extension"]')
    result = JumpProblem(config).solve(5, 5)
    assert result.check.passed_by, result.check.check_note
    part = result.planar
    assert result.height_m == -part.distance_m
    assert result.height_m == pytest.approx(1.1123, abs=5e-4)
    assert part.friction_ratio == pytest.approx(config.ground.friction, rel=1e-3)
    assert abs(part.touchdown_pitch_deg) == pytest.approx(config.task.landing_pitch_deg, rel=1e-3)


@pytest.mark.slow
def test_the_readme_distance_answer():
    """README: the monoped's distance towards its knees is best at `optimize`'s (6.33,
    5.08), 1.1127 m; the height's optimum (4.15, 4.83) goes 1.1111 m, 0.1% short; the
    distance's optimum jumps 0.5548 m high, 5% below the height's best 0.5849 m."""
    backward = JumpProblem(planar('task.goal="distance"', 'task.travel="backward"',
                                  'solver.starts=["extension"]'))
    best = backward.solve(6.327462, 5.080112)
    assert best.check.passed_by, best.check.check_note
    assert best.height_m == pytest.approx(1.1127, abs=5e-4)
    at_height_optimum = backward.solve(4.145, 4.828)
    assert at_height_optimum.check.passed_by
    assert 0.99 * best.height_m < at_height_optimum.height_m < best.height_m
    height = JumpProblem(planar('solver.starts=["countermovement"]')).solve(6.327462, 5.080112)
    assert height.check.passed_by
    assert height.height_m == pytest.approx(0.5548, abs=5e-4)
