"""Every reported answer says whether it passed its check, and the check sees the ground."""

import copy
import json
import math

import numpy as np
import pytest

from actuopt.answer import answer_lines
from actuopt.cli import main
from actuopt.config import load_config
from actuopt.model import GRAVITY
from actuopt.problem import JumpProblem
from actuopt.report.content import answer_sentences, read_sweep_folder
from actuopt.simulate import admissible_errors, resimulate
from actuopt.study import run_default_study


def run_cli(args, capsys):
    """The command line in this process: (exit status, stdout lines)."""
    with pytest.raises(SystemExit) as stop:
        main(args)
    return stop.value.code, capsys.readouterr().out.splitlines()


@pytest.mark.slow
def test_solve_says_first_that_a_design_failed_its_check(tmp_path, capsys):
    """The paper's (11, 8.5): the optimizer's 0.867 m fails the check; --require-check
    turns that into exit status 3, and solution.json names the artefact."""
    out = tmp_path / "design"
    status, lines = run_cli(["solve", "--preset", "seed-2dof", "--hip", "11", "--knee", "8.5",
                             "--out", str(out), "--no-figures", "--require-check"], capsys)
    assert status == 3
    assert lines[0].startswith("FAILED the check: discretization")
    record = json.loads((out / "solution.json").read_text())
    assert record["artefact"] == "discretization"
    assert record["checked_height_m"] is None
    assert record["height_m"] == pytest.approx(0.867, abs=0.001)


def test_solve_says_first_that_a_design_passed(tmp_path, capsys):
    status, lines = run_cli(["solve", "--preset", "mini-cheetah-1dof", "--hip", "10.5",
                             "--out", str(tmp_path / "d"), "--no-figures", "--require-check"],
                            capsys)
    assert status == 0
    assert lines[0].startswith("passed the 1% check: height 0.59")
    record = json.loads((tmp_path / "d" / "solution.json").read_text())
    assert record["checked_height_m"] == pytest.approx(record["height_m"])
    assert record["passed_by"] in ("open_loop", "tracked")


def test_a_sweep_headline_is_the_answer_of_summary_and_report(tmp_path, capsys):
    """A seed sweep where none passes: the CLI, summary.json and the report say the same
    sentences, the paper's answer labelled as the optimizer's and unchecked."""
    out = tmp_path / "sweep"
    status, lines = run_cli(["sweep", "--preset", "seed-1dof", "--hip", "9:12:1", "--out",
                             str(out), "--no-figures", "--quiet", "--require-check"], capsys)
    assert status == 3  # no design passed
    summary = json.loads((out / "summary.json").read_text())
    sentences = summary["answer"]["sentences"]
    assert lines[:len(sentences)] == sentences
    assert answer_sentences(read_sweep_folder(out))[:len(sentences)] == sentences
    assert sentences[0].startswith("The paper's answer (the optimizer's best")
    assert "unchecked" in sentences[0]
    assert sentences[1] == "No design passed the 1% re-simulation check: no height here is certified."
    assert "hermite_simpson" in sentences[2]
    best = json.loads((out / "best_solution.json").read_text())
    assert best["checked_height_m"] is None  # the optimizer's best, and it says so


def test_a_checked_answer_names_the_unchecked_optimum_beside_it():
    """The rule itself, on a table: the highest design failed its check, a lower one
    passed; the answer is the lower one and the higher one is labelled unchecked."""
    import pandas as pd

    config = load_config("mini-cheetah-1dof")
    table = pd.DataFrame({"hip_ratio": [8.0, 9.0, 10.0], "knee_ratio": [math.nan] * 3,
                          "height_m": [0.50, 0.60, 0.55], "check_error": [0.0, 0.2, 0.0],
                          "checked_height_m": [0.50, math.nan, 0.55],
                          "success": [True, True, True]})
    lines = answer_lines(table, config)
    assert lines[0].startswith("Best checked design: 10 at 0.5500 m (2 of 3 designs passed")
    assert lines[1] == "The optimizer's best: 9 at 0.6000 m, unchecked (its check error 20.00%)."


def test_summary_txt_states_each_study_in_the_report_words(tmp_path):
    studies = [("tiny-seed", "seed-1dof", ["task.intervals=20"], "9:10:1", None),
               ("tiny-physical", "mini-cheetah-1dof", ["task.intervals=16"], "9:10:1", None)]
    text = run_default_study(tmp_path, figures=False, studies=studies)
    for name, *_ in studies:
        sentences = answer_sentences(read_sweep_folder(tmp_path / name))
        block = text.split(f"\n{name}\n", 1)[1].split("\n\n", 1)[0].splitlines()
        stated = [line.strip() for line in block]
        assert stated == sentences[:len(stated)]


# ---------------------------------------------------------------- the ground force

@pytest.fixture(scope="module")
def physical_plan():
    problem = JumpProblem(load_config("mini-cheetah-1dof"))
    result = problem.solve(10.5)
    return problem, result


def test_a_plan_whose_replay_pulls_on_the_ground_fails(physical_plan):
    """Torques 30% higher than planned: the foot would lift off early, so the open-loop
    replay pulls on the ground, and that replay may not pass the design however close
    its height comes."""
    problem, result = physical_plan
    pushing = copy.copy(result.solution)
    pushing.controls = result.solution.controls * 1.3
    p = problem.parameters(10.5)
    out = resimulate(problem.task, problem.transcription, pushing, p)
    leg = problem.config.leg
    weight = GRAVITY * (leg.body_mass + leg.thigh_mass + leg.shank_mass)
    assert out["resim_min_ground_force"] < -problem.config.solver.ground_force_tol * weight
    assert "open_loop" not in admissible_errors(problem.config, out)
    assert out["passed_by"] == ""
    assert not out["check_error"] <= problem.config.solver.accuracy


def test_pulling_on_the_ground_alone_fails_a_replay(physical_plan):
    """The criterion apart from the height: a replay of perfect height that pulls on
    the ground by more than the tolerance is not admissible; within it, it is."""
    problem = physical_plan[0]
    leg = problem.config.leg
    weight = GRAVITY * (leg.body_mass + leg.thigh_mass + leg.shank_mass)
    tol = problem.config.solver.ground_force_tol
    out = {"resim_error": 0.0, "resim_min_ground_force": -1.01 * tol * weight,
           "tracked_error": 0.0, "feedback_energy": 0.0,
           "tracked_min_ground_force": -0.99 * tol * weight, "feedback_envelope_excess": 0.0}
    assert admissible_errors(problem.config, out) == {"tracked": 0.0}
    out["feedback_envelope_excess"] = 2 * problem.config.solver.feedback_envelope_tol
    assert admissible_errors(problem.config, out) == {}


def test_a_consistent_plan_keeps_the_ground_and_the_envelope(physical_plan):
    result = physical_plan[1]
    check = result.check
    assert check.resim_status == "ok" and check.tracked_status == "ok"
    assert check.resim_min_ground_force_n > -0.05
    assert check.feedback_envelope_excess < 0.01
    assert check.passed_by == "open_loop"
    assert np.isfinite(check.check_error) and check.check_error < 1e-4
