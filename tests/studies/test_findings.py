"""The README's figures, each recomputed (the seed reproduction is in test_seed.py, the
bang-bang oracle in test_oracle.py)."""

import pytest

from actuopt.config import load_config
from actuopt.problem.jump import solve
from actuopt.config import parse_range
from actuopt.sweep import run_sweep

ACCURATE_SEED = ['task.transcription="hermite_simpson"', "task.intervals=100"]


def test_the_paper_euler_step_replays_to_0_70_m_at_10_5():
    """'0.70 m instead of 0.61 m at g = 10.5': the paper's own torque profile, replayed
    in continuous time, jumps 10-18% away from its optimizer's height."""
    result = solve(load_config("seed-1dof"), 10.5, continuation=False)
    assert result.height_m == pytest.approx(0.612, abs=0.0005)
    assert result.check.resim_height_m == pytest.approx(0.70, abs=0.005)
    assert 0.10 <= result.check.resim_error <= 0.18


@pytest.mark.slow
def test_the_seed_problem_solved_accurately_jumps_0_608_m_at_10_5():
    result = solve(load_config("seed-1dof", overrides=ACCURATE_SEED), 10.5, continuation=False)
    assert result.height_m == pytest.approx(0.608, abs=0.0005)
    assert result.check.resim_error < 1e-4  # "a re-simulation error of 0.001%"
    assert result.passed


@pytest.mark.slow
def test_the_paper_failed_2dof_jump_at_11_8_5_does_not_occur():
    result = solve(load_config("seed-2dof"), 11.0, 8.5, continuation=False)
    assert result.success and result.height_m == pytest.approx(0.867, abs=0.0005)


@pytest.mark.slow
def test_mini_cheetah_1dof_optimum_stays_at_10_5_and_every_design_passes():
    """The physical 1DoF sweep of `actuopt run --study paper` (1:40:0.5), the body 0.05 m
    clear of the ground: best 10.5 at 0.5415 m, every solved design within the 1% check;
    at g = 1 the motor cannot hold the leg up, and that design has no solution."""
    # The landing check adds columns, no height: left out here.
    sweep = run_sweep(load_config("mini-cheetah-1dof", overrides=['task.landing="none"']),
                      parse_range("1:40:0.5"), workers=2)
    best = sweep.best_checked
    assert (best.hip_ratio, round(best.diagnosis.checked_height_m, 4)) == (10.5, 0.5415)
    table = sweep.table
    assert list(table.loc[~table["success"], "hip_ratio"]) == [1.0]
    assert table.loc[table["success"], "checked_height_m"].notna().all()
    assert table["check_error"].median() < 1e-5 and table["check_error"].max() < 0.005


@pytest.mark.slow
def test_mini_cheetah_2dof_best_designs_and_their_one_percent_region():
    """Around the physical 2DoF optimum, the body 0.05 m clear of the ground: (5, 4) at
    0.8105 m, (5, 4.5) 0.017% lower, every hip ratio from 4 to 5.5 with a knee ratio of 4
    to 4.5 within 1%, knee 5 not."""
    sweep = run_sweep(load_config("mini-cheetah-2dof", overrides=['task.landing="none"']),
                      parse_range("4:5.5:0.5"), parse_range("4:5:0.5"), workers=2)
    table = sweep.table.set_index(["hip_ratio", "knee_ratio"])
    assert table["checked_height_m"].notna().all()
    best = sweep.best_checked
    assert best.ratios == (5.0, 4.0)
    assert best.diagnosis.checked_height_m == pytest.approx(0.8105, abs=0.0001)
    tied = table.loc[(5.0, 4.5), "checked_height_m"]
    assert 1 - tied / best.diagnosis.checked_height_m == pytest.approx(1.7e-4, abs=3e-5)
    within = table["checked_height_m"] >= 0.99 * best.diagnosis.checked_height_m
    knees = table.index.get_level_values("knee_ratio")
    assert within[knees <= 4.5].all() and not within[knees == 5.0].any()
