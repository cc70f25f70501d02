"""The optimum is the optimum: on the four lossless presets and two body masses, no
design near `optimize`'s answer jumps higher, and its gradient vanishes; a parameter
study's optimum at each value is `optimize`'s at that value."""

import itertools

import pytest

import actuopt
from actuopt.optimize import optimize
from actuopt.problem import JumpProblem

# name: (preset, overrides, hip bounds, knee bounds). The landing check and the MuJoCo
# replay add columns only (no height moves), so the cases leave them out.
APART = ['task.landing="none"', "simulator.replay=false"]
# The 2DoF bounds hold the optima of the paper's ranges well inside (`make run` optimizes
# over those), on a 2 x 2 lattice: a third of the solves.
CASES = {
    "mini-cheetah-1dof": ("mini-cheetah-1dof", [], (1.0, 40.0), None),
    "mini-cheetah-2dof": ("mini-cheetah-2dof", [], (2.0, 10.0), (2.0, 10.0)),
    "seed-1dof": ("seed-1dof", [], (1.0, 40.0), None),
    "seed-2dof": ("seed-2dof", [], (6.0, 14.0), (6.0, 14.0)),
    # The audit's cases: at 1.6 kg the old answer was a lattice point, 10.788.
    "body-mass-1.6": ("mini-cheetah-1dof", ["leg.body_mass=1.6"], (5.0, 15.0), None),
    "body-mass-2.4": ("mini-cheetah-1dof", ["leg.body_mass=2.4"], (5.0, 15.0), None),
}
OFFSETS = {1: (0.05, 0.1, 0.2), 2: (0.1, 0.2)}  # per joint count


def _config(name):
    preset, overrides, _, _ = CASES[name]
    return actuopt.load_config(preset, overrides=overrides + APART)


@pytest.fixture(scope="module")
def optima():
    found = {}

    def get(name):
        if name not in found:
            _, _, hip, knee = CASES[name]
            found[name] = optimize(_config(name), hip, knee,
                                   lattice_points=2 if knee is not None else None)
        return found[name]

    return get


def _around(ratios):
    points = []
    for axis, sign, offset in itertools.product(range(len(ratios)), (-1, 1),
                                                OFFSETS[len(ratios)]):
        point = list(ratios)
        point[axis] += sign * offset
        points.append(point)
    if len(ratios) == 2:
        points += [[ratios[0] + a * 0.2, ratios[1] + b * 0.2] for a in (-1, 1) for b in (-1, 1)]
    return points


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES)
def test_no_design_within_0_2_of_the_optimum_jumps_higher(optima, name):
    """Every design within +-0.2 of the answer, solved warm from the optimum, is at most
    1e-5 (relative) higher: the answer is the highest design, not the best of the height
    minus the stance-time price, nor a lattice point. At the ring's outer points (a 1DoF
    leg's +-0.2, a 2DoF leg's diagonal corners) every start is solved too, and on a 1DoF
    leg the design alone as well (every start and continuation), so that no other
    branch there is higher either."""
    optimum = optima(name)
    ratios = [r for r in optimum.ratios if r is not None]
    config = _config(name)
    problem = JumpProblem(config)
    warm = (optimum.result.solution.as_guess(),)
    heights = []
    for point in _around(ratios):
        args = (point + [None])[:2]
        offsets = [abs(a - b) for a, b in zip(point, ratios)]
        outer = min(offsets) > 0.19 if len(ratios) == 2 else offsets[0] > 0.19
        starts = None if outer else ()  # None: the configured starts
        result = problem.assess(*args, problem.attempts(*args, warm, starts))
        assert result.success, (name, point, result.status)
        heights.append(result.height_m)
        if len(ratios) == 1 and outer:
            heights.append(actuopt.solve(config, *args).height_m)
    assert max(heights) <= optimum.height_m * (1 + 1e-5), (name, max(heights), optimum.height_m)
    if name == "body-mass-1.6":
        assert abs(optimum.hip_ratio - 10.788) > 0.05  # no more the lattice point


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES)
def test_the_gradient_vanishes_at_the_interior_optimum(optima, name):
    """Inside the bounds the reported gradient is below 1e-4 m per unit ratio: the height
    falls to both sides (the one-sided slopes: rising to the answer, falling after it)."""
    optimum = optima(name)
    assert not any(optimum.at_bound.values())
    assert all(abs(g) < 1e-4 for g in optimum.gradient), optimum.gradient
    slopes = optimum.height_slopes
    assert all(left >= 0 >= right for left, right in zip(slopes["left"], slopes["right"]))


@pytest.mark.slow
def test_the_study_follows_the_optimum_it_would_find_alone(tmp_path):
    """The audit's study: body mass 2, 2.2, 2.4 kg over 5:15. Each value's optimum agrees
    with optimize at that value within 0.5% (the old study carried 2.2's to 2.4)."""
    overrides = APART
    study = actuopt.study("mini-cheetah-1dof", ["leg.body_mass=2:2.4:0.2"], overrides=overrides,
                          hip_bounds=(5.0, 15.0), out=tmp_path / "study", figures=False)
    ratios = study.table["hip_ratio"].tolist()
    assert len(set(ratios)) == 3
    for mass, ratio in zip((2.0, 2.2, 2.4), ratios):
        config = actuopt.load_config("mini-cheetah-1dof",
                                     overrides=overrides + [f"leg.body_mass={mass}"])
        alone = optimize(config, (5.0, 15.0))
        assert ratio == pytest.approx(alone.hip_ratio, rel=5e-3), mass


@pytest.mark.slow
@pytest.mark.parametrize("name, grid", [("mini-cheetah-1dof", "8:13:0.5"),
                                        ("seed-1dof", "8:13:0.5")])
def test_a_1dof_optimum_lies_in_its_grids_region(optima, name, grid):
    from actuopt.config import parse_range
    from helpers import grid_region

    optimum = optima(name)
    best, near = grid_region(_config(name), parse_range(grid))
    assert near["hip_ratio"].min() <= optimum.hip_ratio <= near["hip_ratio"].max()
    assert optimum.height_m >= best * (1 - 1e-3)  # at least the grid's best - 0.1%
    lo, hi = optimum.one_percent_region["hip"]
    assert lo <= optimum.hip_ratio <= hi


@pytest.mark.slow
def test_the_seed_2dof_optimum_is_by_height(optima):
    """The paper's program maximizes the CoM apex; the answer is the best by the reported
    height, at least the 0.5-step grid's best - 0.1% around it."""
    from actuopt.config import parse_range
    from helpers import grid_region

    optimum = optima("seed-2dof")
    grid = parse_range("8.5:10.5:0.5")
    best, near = grid_region(_config("seed-2dof"), grid, grid)
    assert near["hip_ratio"].min() <= optimum.hip_ratio <= near["hip_ratio"].max()
    assert near["knee_ratio"].min() <= optimum.knee_ratio <= near["knee_ratio"].max()
    assert optimum.height_m >= best * (1 - 1e-3)


@pytest.mark.slow
def test_the_mini_cheetah_2dof_optimum(optima):
    """At least (5, 4)'s height, the best of the 0.5-step grid (0.8105 m, the body 0.05 m
    clear of the ground), inside that grid's 1% region (hip 4 to 5.5, knee 4 to 4.5),
    checked, on a concave map."""
    import numpy as np

    optimum = optima("mini-cheetah-2dof")
    grid_best = JumpProblem(_config("mini-cheetah-2dof")).solve(5.0, 4.0)
    assert grid_best.height_m == pytest.approx(0.8105, abs=1e-4)
    assert optimum.height_m >= grid_best.height_m * (1 - 1e-6)
    assert optimum.checked
    assert 4.0 <= optimum.hip_ratio <= 5.5 and 4.0 <= optimum.knee_ratio <= 4.5
    region = optimum.one_percent_region
    assert region["hip"][0] < 5.5 and region["hip"][1] > 4.0
    assert region["knee"][0] < 4.5 and region["knee"][1] > 4.0
    assert np.all(np.linalg.eigvalsh(np.array(optimum.hessian)) < 0)
    assert optimum.region_contour  # a contour on the local map
