"""actuopt optimize: the optimal ratios from one program with free ratios, against an
exact answer, against the presets' grids, its sensitivity, and its bad input."""

import html
import json
import math

import numpy as np
import pytest

from actuopt.errors import ActuoptError

from actuopt.config import load_config
from actuopt.optimize import OPTIMUM_KEYS, optimize
from actuopt.optimize.program import free_program
from actuopt.optimize.sensitivity import objective_gradient
from actuopt.problem.jump import JumpProblem

from helpers import (TINY_INTERVALS, TINY_SEED_1DOF, actuopt_in_process, assert_one_line_exit_2,
                     grid_region)

# Physical 1DoF without countermovement, with masses of no preset: its exact optimum is
# the bang-bang push (actuopt.check.oracle), maximized over the ratio below.
EXACT = load_config("mini-cheetah-1dof", overrides=[
    "task.countermovement=false", "leg.body_mass=1.8", "leg.thigh_mass=0.5"])


def _exact_optimum(config, lo, hi):
    """The oracle's best ratio and height by a scalar search, and its 1% interval."""
    from scipy.optimize import brentq, minimize_scalar

    from actuopt.check.oracle import bang_bang_jump
    from actuopt.ocp.task import JumpTask

    task = JumpTask(config)

    def height(g):  # 500 samples: the same height as 4000 to 1e-10 m (refined near takeoff)
        return bang_bang_jump(task, float(g), samples=500)["height"]

    best = minimize_scalar(lambda g: -height(g), bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-3})
    g_best, h_best = float(best.x), -float(best.fun)
    target = 0.99 * h_best
    ends = [brentq(lambda g: height(g) - target, a, b, xtol=1e-3)
            for a, b in ((lo, g_best), (g_best, hi))]
    return g_best, h_best, ends


@pytest.mark.slow
def test_optimum_matches_the_exact_optimum():
    optimum = optimize(EXACT, (2.0, 30.0))
    g_best, h_best, (lo, hi) = _exact_optimum(EXACT, 2.0, 30.0)
    assert optimum.checked
    assert optimum.height_m == pytest.approx(h_best, rel=5e-3)  # the issue: 0.5%
    region = optimum.one_percent_region["hip"]
    assert abs(region[0] - lo) <= 0.3 and abs(region[1] - hi) <= 0.3  # the issue: 0.3
    assert region[0] < optimum.hip_ratio < region[1]
    assert abs(optimum.hip_ratio - g_best) < (hi - lo) / 2
    # Never below a design it evaluated (the lattice), minus the solver's tolerance.
    lattice = optimum.lattice[optimum.lattice["success"]]
    assert optimum.height_m >= lattice["height_m"].max() * (1 - 1e-6)
    # The re-solved neighbours: none higher (the answer is the highest design).
    assert max(optimum.curve["height_m"]) <= optimum.height_m * (1 + 1e-6)
    # Interior: the gradient of the optimal objective nearly vanishes (its change across
    # the 1% interval is a small share of the height); the curvature is negative.
    assert abs(optimum.gradient[0]) * (hi - lo) < 0.01 * optimum.height_m
    assert optimum.hessian[0][0] < 0
    assert optimum.starts == len(optimum.lattice) and optimum.solves > optimum.starts


@pytest.mark.slow
def test_an_optimum_on_a_bound_has_a_gradient():
    """Below the best ratio, the optimum sits on the upper bound and the gradient of the
    optimal objective (from the multipliers) is the slope of the re-solved heights."""
    optimum = optimize(EXACT, (2.0, 5.0))
    assert optimum.hip_ratio == pytest.approx(5.0, abs=1e-6)
    assert optimum.gradient[0] > 0
    assert optimum.gradient[0] == pytest.approx(optimum.objective_gradient[0], rel=0.05)
    assert optimum.one_percent_region["hip"][1] == pytest.approx(5.0)


def test_gradient_from_multipliers_matches_re_solved_neighbours():
    """The envelope theorem on the fixed program: d(objective)/d(ratio) from the
    multipliers against central differences of warm re-solves (seed 1DoF: fixed stance
    time and no torque-rate price, so the objective is the height)."""
    problem = JumpProblem(TINY_SEED_1DOF)
    result = problem.solve(4.0)  # torque-bound: the height grows with the ratio
    step = 0.01
    up, down = (problem.warm_solve(4.0 + s, None, result.solution) for s in (step, -step))
    slope = (up.objective - down.objective) / (2 * step)
    gradient = objective_gradient(problem, result.solution, [4.0])[0]
    assert abs(slope) > 1e-4  # not a trivially flat point
    assert gradient == pytest.approx(slope, rel=1e-3)


def test_free_ratio_program_finds_its_best_ratio_and_leaves_the_fixed_one_alone():
    """One solve with the ratio free (bounds 3..6, below the best ratio: the height
    grows with it) ends on the upper bound, where the fixed program re-solved agrees;
    the bound's multiplier is the gradient from the fixed program's multipliers; and
    building it does not change the fixed program's answers (to the last digit)."""
    problem = JumpProblem(TINY_SEED_1DOF)
    before = problem.solve(4.0)
    program = free_program(problem.transcription, (("hip_ratio",),))
    free = program.solve(problem.parameters(4.0), np.array([3.0]), np.array([6.0]),
                         np.array([4.0]), before.solution.as_guess())
    assert free.raw.success
    assert float(free.values[0]) == pytest.approx(6.0, abs=1e-6)
    fixed = problem.warm_solve(6.0, None, free.raw)
    assert fixed.objective == pytest.approx(free.raw.objective, rel=1e-7)
    for other in (5.0, 5.5):
        assert problem.warm_solve(other, None, free.raw).objective < free.raw.objective
    gradient = objective_gradient(problem, fixed, [6.0])[0]
    assert gradient > 1e-3
    assert float(free.bound_multipliers[0]) == pytest.approx(gradient, rel=1e-4)
    again = problem.solve(4.0)
    assert again.height_m == before.height_m
    assert np.array_equal(again.solution.states, before.solution.states)


def test_optimize_folder_and_answer_first(tmp_path, capsys):
    out = tmp_path / "opt"
    status, stdout, _ = actuopt_in_process(
        capsys, "optimize", "--preset", "seed-1dof", "--set", TINY_INTERVALS, "--hip", "6:16",
        "--out", out, "--no-figures", "--quiet", "--workers", "1")
    assert status == 0
    first = stdout.splitlines()[0]
    assert first.startswith("optimum: hip ") and " m, " in first
    record = json.loads((out / "optimum.json").read_text())
    # The first line states the verdict the record holds (the paper's backward Euler
    # step fails its check on this coarse mesh).
    assert record["checked"] is False
    assert "FAILED the check" in first and "passed the" not in first
    assert tuple(record) == OPTIMUM_KEYS
    assert record["knee_ratio"] is None
    region = json.loads((out / "region.json").read_text())
    assert region["one_percent_region"] == record["one_percent_region"]
    assert len(region["curve"]["ratio"]) > 4
    lo, hi = record["one_percent_region"]["hip"]
    assert 6 <= lo <= record["hip_ratio"] <= hi <= 16
    assert f"{record['hip_ratio']:.3f}" in first
    solution = json.loads((out / "solution.json").read_text())
    assert solution["hip_ratio"] == pytest.approx(record["hip_ratio"])
    assert solution["height_m"] == pytest.approx(record["height_m"])
    assert (out / "report.html").read_text().count(f"{record['hip_ratio']:.3f}") >= 2


@pytest.mark.slow  # with its figures (about 4 s)
def test_an_optimum_that_lands_says_so_first_and_in_its_report(tmp_path, capsys):
    """task.landing = "check" (the physical presets): the optimum's own landing, in the
    answer's second line and the report, as solution.json's landing block has it."""
    out = tmp_path / "opt"
    status, stdout, _ = actuopt_in_process(
        capsys, "optimize", "--preset", "mini-cheetah-1dof", "--set", TINY_INTERVALS,
        "--hip", "6:16", "--out", out, "--quiet", "--workers", "1")
    assert status == 0
    landing = json.loads((out / "solution.json").read_text())["landing"]
    line = stdout.splitlines()[1]
    verdict = "it lands its own jump" if landing["landable"] else "it cannot land its own jump"
    assert line.startswith(f"landing: {verdict}")
    assert f"peak input-gear torque {landing['peak_input_torque_nm'][0]:.3g} N·m of the 11 N·m limit" in line
    report = (out / "report.html").read_text()
    assert html.escape(line) in report and "the optimum's touchdown" in report


@pytest.mark.slow  # two optimizations of the physical 1DoF leg on a coarse mesh
def test_the_designs_on_the_way_skip_the_replay_and_landing_the_answer_gets_them():
    """The lattice and the designs on the way to the optimum are solved without the
    MuJoCo replay and the landing assessment (columns, no height): the answer has both,
    in its own configuration, and is the optimum found with neither skipped."""
    from actuopt.optimize.search import completed, lattice_config

    config = load_config("mini-cheetah-1dof", overrides=[TINY_INTERVALS])
    assert config.simulates and config.task.landing == "check"
    optimum = optimize(config, (6.0, 16.0), workers=1, lattice_points=3)
    result = optimum.result
    assert result.config == config
    assert result.simulator.mujoco_status == "ok" and result.simulator.mujoco_error < 0.01
    assert result.landing.landing_status and not result.landing.landing_status.startswith("failed")
    assert not math.isnan(result.landing.input_torque_margin_nm)
    assert (optimum.lattice["mujoco_status"].fillna("") == "").all()
    # The same answer as with the replay and the landing left out everywhere.
    quiet = optimize(lattice_config(config), (6.0, 16.0), workers=1, lattice_points=3)
    assert quiet.ratios == optimum.ratios and quiet.height_m == optimum.height_m
    assert math.isnan(quiet.result.simulator.mujoco_height_m)
    # Completing an answer already in its configuration changes nothing.
    problem = JumpProblem(config)
    assert completed(problem, result) is result


@pytest.mark.parametrize("args, message", [
    (["--hip", "5:5"], "hip bounds need LO < HI, got 5:5"),
    (["--hip", "8:4"], "hip bounds need LO < HI, got 8:4"),
    (["--hip", "0:5"], "hip bounds must be positive gear ratios, got 0:5"),
    (["--hip", "-2:5"], "hip bounds must be positive gear ratios"),
    (["--hip", "5"], "--hip takes bounds LO:HI, got '5'"),
    (["--hip", "a:5"], "--hip takes bounds LO:HI (two numbers)"),
    (["--hip", "1:inf"], "hip bounds must be finite"),
    (["--hip", "2:5", "--knee", "2:5"], "a 1DoF leg has no knee gear ratio"),
    (["--hip", "2:5", "--design", "leg.wings"], "unknown --design key 'leg.wings'"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    status, _, stderr = actuopt_in_process(capsys, "optimize", "--preset", "seed-1dof",
                                           *args, "--out", out)
    assert_one_line_exit_2(status, stderr, message)
    assert list(tmp_path.iterdir()) == []


def test_knee_bounds_are_checked_too(tmp_path, capsys):
    status, _, stderr = actuopt_in_process(capsys, "optimize", "--preset", "seed-2dof",
                                           "--hip", "2:5", "--knee", "3:1", "--out", tmp_path / "o")
    assert_one_line_exit_2(status, stderr, "knee bounds need LO < HI, got 3:1")
    status, _, stderr = actuopt_in_process(capsys, "optimize", "--preset", "seed-2dof",
                                           "--hip", "2:5", "--out", tmp_path / "o")
    assert_one_line_exit_2(status, stderr, "a 2DoF leg needs --knee LO:HI")


def test_from_a_folder_of_another_configuration_is_refused(tmp_path, capsys):
    sweep = tmp_path / "sweep"
    status, _, _ = actuopt_in_process(capsys, "sweep", "--preset", "seed-1dof", "--set",
                                      TINY_INTERVALS, "--hip", "8", "--out", sweep,
                                      "--no-figures", "--quiet", "--workers", "1")
    assert status == 0
    out = tmp_path / "out"
    other = TINY_SEED_1DOF.fingerprint()
    status, _, stderr = actuopt_in_process(capsys, "optimize", "--preset", "seed-1dof",
                                           "--hip", "6:16", "--from", sweep, "--out", out)
    assert_one_line_exit_2(status, stderr, f"--from {sweep} holds a sweep of another "
                                           f"configuration (fingerprint {other}")
    status, _, stderr = actuopt_in_process(capsys, "optimize", "--preset", "seed-1dof",
                                           "--hip", "6:16", "--from", tmp_path, "--out", out)
    assert_one_line_exit_2(status, stderr, "no sweep store there")
    assert not out.exists()


@pytest.mark.slow
def test_from_a_sweep_folder_polishes_its_designs(tmp_path, capsys):
    sweep = tmp_path / "sweep"
    actuopt_in_process(capsys, "sweep", "--preset", "seed-1dof", "--set", TINY_INTERVALS,
                       "--hip", "6:16:2", "--out", sweep, "--no-figures", "--quiet",
                       "--workers", "1")
    optimum = optimize(TINY_SEED_1DOF, (6.0, 16.0), from_dir=sweep)
    assert optimum.starts == 6  # the sweep's designs, none solved again
    import pandas as pd
    table = pd.read_csv(sweep / "results.csv")
    assert optimum.height_m >= table["height_m"].max() * (1 - 1e-6)
    assert math.isfinite(optimum.hessian[0][0])


@pytest.mark.slow
def test_the_paper_problem_solved_accurately_is_optimized_by_height():
    """The paper's program maximizes the CoM apex and reports vz²/(2g): the optimum is
    the best ratio by that height, at least the grid's best - 0.1% (the apex's own best
    ratio was 0.3% lower). (The four presets: tests/optimize/test_optimality.py.)"""
    from actuopt.config import parse_range

    config = load_config("seed-1dof", overrides=['task.transcription="hermite_simpson"',
                                                 "task.intervals=100"])
    optimum = optimize(config, (1.0, 40.0))
    best, near = grid_region(config, parse_range("9:12:0.5"))
    assert near["hip_ratio"].min() <= optimum.hip_ratio <= near["hip_ratio"].max()
    assert optimum.height_m >= best * (1 - 1e-3)


@pytest.mark.slow
def test_free_link_lengths():
    """--design leg.thigh_length on a 1DoF leg: one length sets both links (the model
    needs them equal); with the links' masses fixed a longer stroke jumps higher, so the
    length ends on its upper bound (1.5 x 0.209 m), higher than at the configured length;
    and the configuration with that length, solved cold as any design, agrees."""
    from actuopt.optimize.design import config_with
    from actuopt.problem.jump import solve

    optimum = optimize(EXACT, (2.0, 30.0), design=["leg.thigh_length"])
    length = optimum.design["leg.thigh_length"]
    assert length == pytest.approx(1.5 * 0.209, rel=1e-6)
    assert optimum.design["leg.shank_length"] == length
    assert optimum.result.config.leg.shank_length == pytest.approx(length)
    fixed_length = optimize(EXACT, (2.0, 30.0))
    assert optimum.height_m > 1.2 * fixed_length.height_m
    alone = solve(config_with(EXACT, optimum.design), optimum.hip_ratio, continuation=False)
    assert alone.height_m == pytest.approx(optimum.height_m, rel=1e-5)
    assert optimum.checked


def test_design_keys():
    from actuopt.optimize.design import design_spec

    two = load_config("mini-cheetah-2dof")
    split = design_spec(two, ["leg.leg_length"])
    assert split.names == ("leg.thigh_length", "leg.shank_length") and split.total == (2, 3)
    assert design_spec(two, "leg.shank_length").free[-1] == ("shank_length",)
    one = design_spec(EXACT, ["leg.thigh_length"])
    assert one.free[-1] == ("thigh_length", "shank_length")
    with pytest.raises(ActuoptError, match="nothing is left to choose"):
        design_spec(EXACT, ["leg.leg_length"])
    with pytest.raises(ActuoptError, match="the body mass is set with --set leg.body_mass"):
        design_spec(EXACT, ["leg.body_mass"])


@pytest.mark.parametrize("ratio, lo, hi", [(5.0, 1.0, 30.0), (1.0, 1.0, 30.0), (30.0, 1.0, 30.0),
                                           (1.2, 1.0, 30.0)])
def test_local_map_axes_hold_the_optimum_inside_the_bounds(ratio, lo, hi):
    from actuopt.optimize.region import LOCAL_POINTS, local_axes

    (axis,) = local_axes([ratio], [2.0], [(lo, hi)])
    assert len(axis) == LOCAL_POINTS and ratio in axis
    assert np.all(np.diff(axis) > 0) and lo <= axis[0] and axis[-1] <= hi


def test_region_contour_of_a_known_bowl():
    """A paraboloid's 99% level is an ellipse: its bounding box is known exactly."""
    from actuopt.optimize.region import region_contour

    hips, knees = np.linspace(3, 7, 41), np.linspace(2, 6, 41)
    h = 1.0 - 0.01 * ((hips[:, None] - 5) ** 2 / 1.0 + (knees[None, :] - 4) ** 2 / 0.25)
    points, box = region_contour((hips, knees), h, 1.0)
    assert box["hip"] == pytest.approx([4.0, 6.0], abs=0.01)
    assert box["knee"] == pytest.approx([3.5, 4.5], abs=0.01)
    assert len(points) > 20


@pytest.mark.slow
def test_continuation_from_a_previous_optimum():
    """warm=: the optimum of a heavier leg, continued from the lighter leg's optimum,
    is the one a full multistart finds."""
    heavier = load_config("mini-cheetah-1dof", overrides=[
        "task.countermovement=false", "leg.body_mass=2.2", "leg.thigh_mass=0.5"])
    first = optimize(EXACT, (2.0, 30.0))
    continued = optimize(heavier, (2.0, 30.0), warm=first)
    fresh = optimize(heavier, (2.0, 30.0))
    assert continued.starts == 1 and continued.solves < fresh.solves
    assert continued.height_m == pytest.approx(fresh.height_m, rel=1e-4)
    assert continued.hip_ratio == pytest.approx(fresh.hip_ratio, abs=0.05)
    assert continued.height_m < first.height_m  # heavier: lower


def test_an_answer_on_a_bound_says_so_first(tmp_path, capsys):
    """The paper's 1DoF leg wants about 10: inside 2:6 its optimum is the upper bound, and
    the first line, optimum.json and the region say so."""
    out = tmp_path / "opt"
    status, stdout, _ = actuopt_in_process(
        capsys, "optimize", "--preset", "seed-1dof", "--set", TINY_INTERVALS, "--hip", "2:6",
        "--out", out, "--no-figures", "--quiet", "--workers", "1")
    assert status == 0
    first = stdout.splitlines()[0]
    assert first.startswith("optimum: hip 6.000 at the upper bound 6 of the hip (widen --hip):")
    record = json.loads((out / "optimum.json").read_text())
    assert record["at_bound"] == {"hip": "upper", "knee": None}
    assert record["region_cut"]["hip"] == "upper"
    assert "(cut short by the upper bound)" in stdout.splitlines()[1]
