"""actuopt optimize --profile K: the optimal ratio profile from the best constant ratio,
locally optimal, within its bounds, re-solved as the design it names; its folder and
answer; the README's answers for the Mini Cheetah legs."""

import json

import numpy as np
import pytest

from actuopt.config import load_config
from actuopt.errors import ConfigError
from actuopt.optimize.profile import (constant_config, free_profile, optimize_profile,
                                      profile_config, profile_rows, profile_summary)
from actuopt.problem.jump import JumpProblem

from helpers import actuopt_in_process

COARSE = ["task.intervals=16", 'task.landing="none"', 'solver.starts=["extension"]']


@pytest.fixture(scope="module")
def found():
    config = load_config("mini-cheetah-1dof", overrides=COARSE)
    return optimize_profile(config, 3, (6.0, 16.0), curve=(2,), workers=1, lattice_points=2)


@pytest.mark.slow
def test_the_profile_beats_the_constant_ratio_within_its_bounds(found):
    """The gain is the profile's height over the constant optimum's; the knots keep the
    spline within [min_ratio, max_ratio] and its slope within max_slope (the rows of the
    program, evaluated here); the 3-knot profile holds the 2-knot (linear) one, so it
    jumps at least as high; the answer is the design its knots name, re-solved, and no
    configured start of that design jumps higher."""
    config = found.result.config
    assert found.checked and found.constant.checked
    assert found.gain == pytest.approx(found.height_m / found.constant.height_m - 1)
    assert found.gain > 0.1  # a falling ratio pays on this leg
    knots = np.asarray(found.profile["hip"]["knots"])
    rows, lo, hi = profile_rows(config, 3)
    assert np.all(rows @ knots >= lo - 1e-6) and np.all(rows @ knots <= hi + 1e-6)
    by_knots = {point["knots"]: point for point in found.curve}
    assert by_knots[3]["height_m"] == found.height_m
    assert by_knots[3]["gain"] >= by_knots[2]["gain"] - 1e-4
    named = JumpProblem(profile_config(config, [knots]))
    again = named.solve(warm=found.result)  # the design its knots name: the same height
    assert again.height_m == pytest.approx(found.height_m, rel=1e-6)
    assert max(again.start_heights.values()) <= found.height_m * (1 + 1e-6)
    assert found.profile["hip"]["falls_as_leg_extends"]


@pytest.mark.slow
def test_the_profile_is_locally_optimal(found):
    """No feasible profile with one knot moved by ±0.2 costs less (what the program
    minimizes: minus the height plus the stance-time price), each re-solved by its fixed
    program warm from the answer's solution (in the answer's basin: on a coarse mesh a
    cold start may find another family of pushes)."""
    config, answer = found.result.config, found.result.solution
    knots = np.asarray(found.profile["hip"]["knots"])
    moved_any = 0
    for i in range(len(knots)):
        for step in (-0.2, 0.2):
            moved = knots.copy()
            moved[i] += step
            try:
                other = JumpProblem(profile_config(constant_config(config), [moved]))
            except ConfigError:  # the move leaves the ratio or slope bounds
                continue
            run = other.transcription.solve(other.parameters(), answer.as_guess())
            assert run.usable
            assert run.cost >= answer.cost - 1e-7 * abs(answer.cost), (i, step)
            moved_any += 1
    assert moved_any >= 2


def _optimize_profile(capsys, out, *extra):
    return actuopt_in_process(
        capsys, "optimize", "--preset", "mini-cheetah-1dof", *sum((["--set", o] for o in COARSE), []),
        "--hip", "6:16", "--lattice", "2", "--workers", "1", "--quiet", "--profile", "2",
        *extra, "--out", out)


@pytest.mark.slow
def test_optimize_profile_folder_and_answer_first(tmp_path, capsys):
    """The command line: the profile's height, check and gain on the first line, as
    profile.json holds them; with --gain-curve, the curve over the asked knot counts and
    the asked K, its K = 2 point the answer itself; solution.json's series carry the ratio
    at every node and its profile block the knots; the figures."""
    out = tmp_path / "profile"
    status, stdout, _ = _optimize_profile(capsys, out, "--gain-curve", "3")
    assert status == 0, stdout
    record = json.loads((out / "profile.json").read_text())
    first = stdout.splitlines()[0]
    assert first.startswith("optimal 2-knot ratio profile: height ")
    assert f"{record['height_m']:.4f} m" in first and f"{100 * record['gain']:+.1f}%" in first
    assert [p["knots"] for p in record["curve"]] == [2, 3]
    assert record["curve"][0]["height_m"] == record["height_m"]
    assert record["curve"][1]["height_m"] >= record["height_m"] * (1 - 1e-4)  # holds K = 2
    assert "height gain over the constant ratio against the knots: K=2 " in stdout
    solution = json.loads((out / "solution.json").read_text())
    assert solution["profile"]["hip"]["knots"] == record["profile"]["hip"]["knots"]
    ratios = np.asarray(solution["series"]["hip_ratio_at_node"])
    assert len(ratios) == 17 and ratios[0] > ratios[-1]
    assert solution["series"]["knee_ratio_at_node"] is None
    assert json.loads((out / "constant" / "optimum.json").read_text())["height_m"] == \
        pytest.approx(record["constant"]["height_m"])
    assert {"ratio_profile.png", "torque_speed_profile.png", "height_gain.png",
            "torque_speed.png"} <= {p.name for p in (out / "figures").iterdir()}


@pytest.mark.slow
def test_optimize_profile_solves_the_asked_knots_alone(found, tmp_path, capsys):
    """Without --gain-curve: the asked profile only (no curve in profile.json or the
    answer, no height_gain.png), and it is the profile the curve holds for that K (the
    fixture's K = 2 point: the same program from the same constant optimum)."""
    out = tmp_path / "profile"
    status, stdout, _ = _optimize_profile(capsys, out)
    assert status == 0, stdout
    record = json.loads((out / "profile.json").read_text())
    assert record["curve"] == [] and record["checked"]
    two = {point["knots"]: point for point in found.curve}[2]
    assert record["height_m"] == pytest.approx(two["height_m"], rel=1e-6)
    assert record["profile"]["hip"]["knots"] == pytest.approx(
        two["profile"]["hip"]["knots"], rel=1e-6)
    assert "against the knots" not in stdout
    figures = {p.name for p in (out / "figures").iterdir()}
    assert "ratio_profile.png" in figures and "height_gain.png" not in figures


# The README's answers, from the constant optima of `actuopt optimize` (docs/findings.md,
# bench/profile_bench.py): height, the height that passed the check (2DoF: on the finer
# mesh), gain, whether each joint's slope bound binds, the touchdown's peak input-gear
# torques.
README = {
    "mini-cheetah-1dof": ((10.42,), 0.6702, 0.6702, 0.238, (True,), (2.95,)),
    "mini-cheetah-2dof": ((4.85, 4.24), 1.0286, 1.0166, 0.266, (False, True), (1.55, 4.13)),
}


@pytest.mark.slow
@pytest.mark.parametrize("preset", sorted(README))
def test_the_readme_profiles(preset):
    ratios, height, checked, gain, binds, torques = README[preset]
    # The profile has no MuJoCo replay; its constant start's replay is not under test.
    config = load_config(preset, overrides=["simulator.replay=false"])
    constant = JumpProblem(config).solve(*ratios)
    result = free_profile(config, constant, 5)
    assert result.passed
    assert result.height_m == pytest.approx(height, abs=5e-4)
    assert result.diagnosis.checked_height_m == pytest.approx(checked, abs=5e-4)
    assert result.height_m / constant.height_m - 1 == pytest.approx(gain, abs=2e-3)
    summary = profile_summary(result)
    assert all(block["falls_as_leg_extends"] for block in summary.values())
    assert tuple(block["slope_binds"] for block in summary.values()) == binds
    peaks = [getattr(result.landing, f"{j}_peak_input_torque_nm") for j in summary]
    assert peaks == pytest.approx(torques, abs=0.02)
