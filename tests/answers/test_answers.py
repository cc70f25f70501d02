"""Every reported answer says whether it passed its check, and the check sees the ground."""

import copy
import json
import math

import numpy as np
import pytest

from actuopt.studies.paper import SweepSpec

from actuopt.answers.sweep import sweep_lines
from actuopt.cli import main
from actuopt.config import load_config
from actuopt.problem.jump import JumpProblem
from actuopt.report.content import answer_sentences, read_sweep_folder
from actuopt.check.rule import admissible_errors, ground_pull
from actuopt.check.resimulate import resimulate
from actuopt.studies.paper import run_paper_study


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
    assert lines[0].startswith("passed the 1% check: height 0.54")  # 10.5: 0.5415 m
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
    lines = sweep_lines(table, config)
    # The answer lies on the grid's edge, and says so where it is given.
    assert lines[0].startswith("Best checked design: 10 at 0.5500 m (on the grid's upper "
                               "edge, hip 10: widen --hip) (2 of 3 designs passed")
    assert lines[1] == "The optimizer's best: 9 at 0.6000 m, unchecked (its check error 20.00%)."
    inside = table.assign(hip_ratio=[8.0, 10.0, 9.0])  # the checked best now inside the grid
    assert "edge" not in sweep_lines(inside, config)[0]


def _table(heights, checked):
    import pandas as pd

    count = len(heights)
    return pd.DataFrame({"hip_ratio": [float(k + 1) for k in range(count)],
                         "knee_ratio": [math.nan] * count, "height_m": heights,
                         "check_error": [0.0] * count, "checked_height_m": checked,
                         "success": [True] * count})


@pytest.mark.parametrize("preset", ["seed-1dof", "mini-cheetah-1dof"])
def test_the_few_that_pass_far_below_the_best_are_not_named(preset):
    """seed-1dof's grid today: 2 of 79 pass, the best of them 1.5 at 0.055 m against the
    optimizer's 0.612 m. No design is named as checked; the sentences say why."""
    heights = [0.008, 0.054] + [0.3 + 0.004 * k for k in range(77)]
    checked = [0.008, 0.055] + [math.nan] * 77
    config = load_config(preset)
    lines = sweep_lines(_table(heights, checked), config)
    text = " ".join(lines)
    assert "Best checked design" not in text and "0.055" not in text
    assert "Only 2 of the 79 solved designs passed the 1% re-simulation check, none of them " \
        "near the optimizer's best" in text
    assert ("backward Euler" in text) == (preset == "seed-1dof")
    from actuopt.answers.sweep import answer_record, short_answer
    record = answer_record(_table(heights, checked), config)
    assert record["checked"] is False and record["checked_design"] is None
    assert "unchecked (2 of 79 solved designs passed" in short_answer(_table(heights, checked),
                                                                        config)


def test_a_passing_design_near_the_best_is_named_however_few_pass():
    heights = [0.50, 0.60, 0.55, 0.52]
    checked = [math.nan, 0.595, math.nan, math.nan]  # 1 of 4, within 5% of the best
    lines = sweep_lines(_table(heights, checked), load_config("mini-cheetah-1dof"))
    assert lines[0] == "Best checked design: 2 at 0.5950 m (1 of 4 designs passed the 1% " \
        "re-simulation check)."


@pytest.mark.slow  # a paper study of two sweeps
def test_summary_txt_states_each_study_in_the_report_words(tmp_path):
    studies = [SweepSpec("tiny-seed", "seed-1dof", ("task.intervals=20",), "9:10:1", None),
               SweepSpec("tiny-physical", "mini-cheetah-1dof", ("task.intervals=16",), "9:10:1", None)]
    text = run_paper_study(tmp_path, figures=False, studies=studies)
    for name in (spec.name for spec in studies):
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
    out = resimulate(problem.task, problem.transcription, pushing, problem.parameters(10.5))
    assert out["resim_min_ground_force"] < 0
    assert out["resim_ground_pull"] > problem.config.solver.ground_pull_tol
    assert "open_loop" not in admissible_errors(problem.config, out)
    assert "open loop, it pulls on the ground" in out["check_note"]
    assert out["passed_by"] == ""
    assert not out["check_error"] <= problem.config.solver.accuracy


def test_pulling_on_the_ground_alone_fails_a_replay(physical_plan):
    """The criteria apart from the height: a replay of perfect height that pulls on the
    ground by more than the tolerance is not admissible; within it, it is; and a held
    replay with too much torque outside the envelope is not either."""
    config = physical_plan[0].config
    tol = config.solver.ground_pull_tol
    out = {"resim_status": "ok", "tracked_status": "ok",
           "resim_error": 0.0, "resim_ground_pull": 1.01 * tol,
           "tracked_error": 0.0, "feedback_energy": 0.0, "tracked_ground_pull": 0.99 * tol,
           "torque_outside_envelope": 0.0}
    assert admissible_errors(config, out) == {"tracked": 0.0}
    out["torque_outside_envelope"] = 1.01 * config.solver.envelope_excess_tol
    assert admissible_errors(config, out) == {}


def test_ground_pull_is_the_negative_impulse_over_the_positive():
    # 2 s at +10 N and 1 s at -5 N: it pulls a quarter of what it pushes.
    assert ground_pull([10.0, -5.0, 0.0], [2.0, 1.0, 3.0]) == pytest.approx(0.25)
    assert ground_pull([1.0, 2.0], [1.0, 1.0]) == 0.0


def test_a_consistent_plan_keeps_the_ground_and_the_envelope(physical_plan):
    result = physical_plan[1]
    check = result.check
    assert check.resim_status == "ok" and check.tracked_status == "ok"
    assert check.resim_ground_pull == 0.0 and check.tracked_ground_pull < 1e-3
    assert check.torque_outside_envelope < 1e-3
    assert check.passed_by == "open_loop" and check.check_note == ""
    assert np.isfinite(check.check_error) and check.check_error < 1e-4


def test_an_optimum_says_whether_it_lands_its_own_jump():
    from actuopt.answers.landing import landing_clause

    landing = {"landable": 1.0, "max_landing_height_m": 0.8566,
               "peak_input_torque_nm": [2.43, 7.83], "failure_torque_nm": [11.0, 11.0]}
    assert landing_clause({"landing": landing}) == (
        "; it lands its own jump, so it is the survivable optimum too (peak input-gear "
        "torque 2.43/7.83 N·m of the 11 N·m limit; its landing stance brakes falls up to "
        "0.857 m)")
    assert landing_clause({"landing": {**landing, "landable": 0.0}}).startswith(
        "; it cannot land its own jump (for the survivable optimum: optimize with")
    assert landing_clause({"landing": {**landing, "landable": 0.0, "mode": "constrain"}}).startswith(
        "; it cannot land its own jump, even with the landing constrained (peak")
    assert landing_clause({"landing": {**landing, "landable": None, "status": "failed: singular"}}) == (
        "; its landing was not assessed (failed: singular)")
    assert landing_clause({"landing": None}) == "" == landing_clause({})


def test_every_file_states_the_verdict_as_a_boolean(tmp_path):
    """The paper's backward Euler on a coarse mesh: no design passes, and results.csv,
    summary.json and best_solution.json each say so with a boolean."""
    import json

    import pandas as pd

    from actuopt.studies.sweep_folder import run_and_write_sweep

    config = load_config("seed-1dof", overrides=["task.intervals=20", 'solver.refine="none"'])
    run_and_write_sweep(config, [9.0, 10.0], None, tmp_path, figures=False, workers=1)
    table = pd.read_csv(tmp_path / "results.csv")
    assert table["checked"].dtype == bool and not table["checked"].any()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["answer"]["checked"] is False and summary["answer"]["checked_design"] is None
    best = json.loads((tmp_path / "best_solution.json").read_text())
    assert best["checked"] is False and best["success"] is True
