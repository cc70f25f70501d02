"""Sweeps: ranges, continuation, refinement and the checked answer."""

import math

import numpy as np
import pytest

import actuopt.sweep.edges
from actuopt.config import load_config
from actuopt.errors import ConfigError
from actuopt.engine.backends import LocalBackend, TaskDone
from actuopt.problem.jump import JumpProblem, start_spread
from actuopt.engine.progress import SweepMonitor
from actuopt.result import Flag, StartOutcome
from actuopt.config import parse_range
from actuopt.problem import refinement_config
from actuopt.sweep import run_sweep
from actuopt.sweep.block import descends_from
from actuopt.sweep.strategies import Attempt
from helpers import TINY_SEED_1DOF, log_events

# The landing check (the physical presets' default) adds columns, not height: these tests
# are about the sweep's multistart and continuation, and run without it.
NO_LANDING = 'task.landing="none"'
# The MuJoCo replay, likewise: it adds a column per design, and most of a coarse design's time.
NO_SIMULATOR = "simulator.replay=false"
# The scenarios below (which start wins where, which designs disagree) were measured on
# the leg whose hip may touch the ground; the presets' 5 cm clearance moves them.
AS_MEASURED = "leg.hip_clearance=0"
# A coarse mesh: the sweep's machinery, not the heights, is under test here.
COARSE = "task.intervals=20"


@pytest.mark.parametrize("text, values", [
    ("1:2:0.5", [1.0, 1.5, 2.0]),
    ("7:15:0.5", list(np.arange(7, 15.01, 0.5))),
    ("3", [3.0]),
    ("0.1:0.3:0.1", [0.1, 0.2, 0.3]),
])
def test_parse_range(text, values):
    assert np.allclose(parse_range(text), values)


@pytest.mark.parametrize("text, message", [
    ("1:2", "malformed"), ("a:b:c", "malformed"), ("2:1:0.5", "STOP is below START"),
    ("1:2:-1", "STEP must be positive"), ("0:2:1", "must be positive"), ("-4", "must be positive"),
])
def test_parse_range_errors(text, message):
    with pytest.raises(ConfigError, match=message):
        parse_range(text)


def test_refinement_of_the_paper_euler_is_hermite_simpson():
    refined = refinement_config(load_config("seed-2dof"))
    assert (refined.task.transcription, refined.task.intervals) == ("hermite_simpson", 125)
    physical = refinement_config(load_config("mini-cheetah-1dof"))
    assert (physical.task.transcription, physical.task.intervals) == ("hermite_simpson", 80)


def test_checked_height_is_the_height_that_passed_its_check():
    # A deliberately coarse mesh, so that some designs fail the check and get refined.
    config = load_config("mini-cheetah-1dof", overrides=["task.intervals=6", NO_SIMULATOR])
    sweep = run_sweep(config, [6.0, 9.0, 12.0], workers=1)
    table = sweep.table
    accuracy = config.solver.accuracy
    passes = table["check_error"] <= accuracy
    assert not passes.all(), "the coarse mesh should fail somewhere"
    assert (~passes & table["checked_height_m"].notna()).any(), "and be rescued by refinement"
    for _, row in table.iterrows():
        if row["check_error"] <= accuracy:
            assert row["checked_height_m"] == row["height_m"]
            assert "discretization" not in row["artefact"]
        else:
            assert "discretization" in row["artefact"]
            assert not math.isnan(row["refined_height_m"])
            if row["refined_check_error"] <= accuracy:
                assert row["checked_height_m"] == row["refined_height_m"]
            else:
                assert math.isnan(row["checked_height_m"])
    best = sweep.best_checked
    assert best is not None and best.diagnosis.checked_height_m == table["checked_height_m"].max()


@pytest.mark.parametrize("batch_designs", [2, pytest.param(1, marks=pytest.mark.slow)])
def test_parallel_batches_equal_one_process(batch_designs):
    # The batch split depends on the grid only: any number of workers, the same numbers.
    # With one design a batch, the inner designs lie on two edges, stitched in parallel.
    config = TINY_SEED_1DOF
    hips = [6.0, 8.0, 10.0, 12.0]
    one = run_sweep(config, hips, workers=1, batch_designs=batch_designs).table
    two = run_sweep(config, hips, workers=2, batch_designs=batch_designs).table
    assert list(one["height_m"]) == list(two["height_m"])
    assert list(one["starts"]) == list(two["starts"])


@pytest.mark.slow
def test_lattice_on_a_2dof_grid_is_the_grids_and_needs_no_particular_worker_count(monkeypatch):
    # A coarse mesh (10 intervals): what is checked is where the starts are made.
    config = load_config("mini-cheetah-2dof", overrides=[
        "task.intervals=10", 'solver.refine="none"', 'solver.multistart="lattice"',
        NO_SIMULATOR])
    grid = [6.0, 8.0, 10.0]
    cold = []
    attempts = JumpProblem.attempts

    def recorded(self, hip, knee=None, warm=(), kinds=None):
        cold.append((float(hip), float(knee)))
        return attempts(self, hip, knee, warm, kinds)

    monkeypatch.setattr(JumpProblem, "attempts", recorded)
    one = run_sweep(config, grid, grid, workers=1, batch_designs=3).table  # a batch a row
    assert one["success"].all()
    # The lattice (even hip row and knee column), and the first design of the odd row.
    assert {(6.0, 6.0), (6.0, 10.0), (10.0, 6.0), (10.0, 10.0), (8.0, 6.0)} <= set(cold)
    two = run_sweep(config, grid, grid, workers=2, batch_designs=3).table
    assert list(one["height_m"]) == list(two["height_m"])
    assert list(one["starts"]) == list(two["starts"])


def test_lost_edge_tasks_leave_the_batches_results_and_are_reported(tmp_path, capsys):
    """An edge task lost with its worker adds no start; the sweep still completes."""
    class LosesEdges(LocalBackend):
        def run(self, func, tasks, on_design=None, on_retry=None):
            for task in tasks:
                if task.id.startswith("edge"):
                    yield TaskDone(task, error="worker process died (3 attempts)")
                else:
                    yield from super().run(func, [task], on_design, on_retry)

    config = TINY_SEED_1DOF
    hips = [6.0, 8.0, 10.0, 12.0]
    log = tmp_path / "events.jsonl"
    monitor = SweepMonitor(bar=False, log=log)
    lossy = run_sweep(config, hips, backend=LosesEdges(1), batch_designs=2,
                      observer=monitor).table
    monitor.close()
    normal = run_sweep(config, hips, workers=1, batch_designs=2).table
    assert lossy["success"].all()
    # The edge designs (8 and 10) got one start more from across the edge, unless lost.
    assert list(normal["starts"] - lossy["starts"]) == [0, 1, 1, 0]
    # The loss is told, on stderr and in the log.
    lost = [e for e in log_events(log) if e["event"] == "lost"]
    assert [e["task"] for e in lost] == ["edge 0 round 1"]
    assert "worker process died" in lost[0]["reason"]
    assert "edge 0 round 1 was lost" in capsys.readouterr().err


def test_an_edge_start_that_converges_to_non_finite_states_improves_nothing(monkeypatch):
    """Such a start is not usable (problem.usable): it neither replaces the design's
    solution nor counts as a solved start."""
    from actuopt.ocp.transcription.base import Transcription

    config = TINY_SEED_1DOF
    problem = JumpProblem(config)
    source = problem.solve(8.0).solution
    current = problem.solve(10.0).solution
    real_solve = Transcription.solve

    def converges_to_nan(self, parameters, guess):
        raw = real_solve(self, parameters, guess)
        raw.states = np.full_like(raw.states, np.nan)
        raw.objective = current.objective + 1.0  # "better" than the design's own
        return raw

    monkeypatch.setattr(Transcription, "solve", converges_to_nan)
    [start] = actuopt.sweep.edges.stitch_task(
        config, [((1, 0), (0, 0), 10.0, None, source, current)])
    assert start.improvement is None
    assert start.outcome.usable is False and math.isnan(start.outcome.height)


def test_continuation_counts_its_starts():
    every = load_config("mini-cheetah-1dof", overrides=['solver.multistart="every_design"', NO_LANDING, NO_SIMULATOR, AS_MEASURED])
    table = run_sweep(every, [8.0, 10.0, 12.0], workers=1).table
    # Two cold starts each, plus forward continuation from the previous design. The best
    # at 10 and at 12 is that continuation, so the backward pass, which would continue
    # back from them, skips them: their basin is known at the design they came from.
    assert list(table["best_start"][1:]) == ["continuation", "continuation"]
    assert list(table["starts"]) == [2, 3, 3]
    chained = run_sweep(load_config("mini-cheetah-1dof", overrides=['solver.multistart="chains"', NO_LANDING, NO_SIMULATOR, AS_MEASURED]),
                        [8.0, 10.0, 12.0], workers=1).table
    # Chains: cold starts only at the first design; later designs continue each chain
    # (one solve per distinct chain: here the two chains have merged).
    assert list(chained["starts"]) == [2, 1, 1]
    assert chained["iterations"][1:].sum() < table["iterations"][1:].sum()
    assert np.allclose(chained["height_m"], table["height_m"], rtol=1e-4)


def _cold_started(monkeypatch, config, hips, **options):
    """The sweep's table and the hip ratios where it solved its starts cold."""
    cold = []
    attempts = JumpProblem.attempts

    def recorded(self, hip, knee=None, warm=(), kinds=None):
        cold.append(float(hip))
        return attempts(self, hip, knee, warm, kinds)

    monkeypatch.setattr(JumpProblem, "attempts", recorded)
    return run_sweep(config, hips, workers=1, **options).table, sorted(cold)


def test_lattice_solves_cold_at_its_grid_points_only(monkeypatch):
    lattice = load_config("mini-cheetah-1dof", overrides=['solver.multistart="lattice"', NO_LANDING, NO_SIMULATOR, AS_MEASURED,
                                                          COARSE])
    hips = [6.0, 7.0, 8.0, 9.0, 10.0, 11.0]
    # Blocks of three: the lattice is the grid's (every second hip from the first), not
    # the block's; the first design of the second block (9) has nothing to continue from.
    table, cold = _cold_started(monkeypatch, lattice, hips, batch_designs=3)
    assert cold == [6.0, 8.0, 9.0, 10.0]
    assert list(table["starts"] >= 2) == [True, False, True, True, True, False]
    every = run_sweep(load_config("mini-cheetah-1dof", overrides=[
        'solver.multistart="every_design"', NO_LANDING, NO_SIMULATOR, AS_MEASURED, COARSE]), hips, workers=1,
        batch_designs=3).table
    assert np.allclose(table["height_m"], every["height_m"], rtol=1e-4)


def test_lattice_goes_on_solving_cold_next_to_a_multimodal_design(monkeypatch):
    assess = JumpProblem.assess

    def disagreeing_at_8(self, hip, knee, runs, **options):
        result = assess(self, hip, knee, runs, **options)
        if hip == 8.0:  # as if its starts had found two optima 50% apart
            result.start_spread = 0.5
        return result

    monkeypatch.setattr(JumpProblem, "assess", disagreeing_at_8)
    config = load_config("mini-cheetah-1dof", overrides=['solver.multistart="lattice"', NO_LANDING, NO_SIMULATOR, AS_MEASURED,
                                                         COARSE])
    table, cold = _cold_started(monkeypatch, config, [6.0, 7.0, 8.0, 9.0, 10.0, 11.0])
    # 9 follows 8 (forward pass) and 7 precedes it (backward pass): both start cold; 11,
    # off the lattice and next to no disagreement, does not.
    assert cold == [6.0, 7.0, 8.0, 9.0, 10.0]
    assert table["success"].all()


@pytest.mark.slow  # seconds of full-mesh solves; the fast tier checks the edge's count
def test_an_edge_improvement_keeps_the_spread_of_every_start_made_at_its_design():
    # Blocks of two designs. From 17 on, both cold starts reach only about 0.09 m (README,
    # the physical presets); 18 begins a block and gets its 0.47 m from across the edge.
    result = run_sweep(load_config("mini-cheetah-1dof", overrides=[NO_LANDING, NO_SIMULATOR, AS_MEASURED]), [14.0, 15.0, 16.0, 17.0, 18.0],
                       workers=1, batch_designs=2)
    for r in result.results.values():
        assert r.start_spread == pytest.approx(start_spread(r.start_heights, r.height_m))
    at_18 = result.result_at(18.0)
    assert at_18.best_start == "continuation"
    assert min(at_18.start_heights.values()) < 0.5 * at_18.height_m
    assert Flag.MULTIMODAL in at_18.flags
    assert "multimodal" in result.table.set_index("hip_ratio").loc[18.0, "flags"].split(";")
    assert at_18.starts == 3 and at_18.iterations > 0


def test_an_edge_start_that_improves_nothing_still_counts_among_the_starts(monkeypatch):
    """Its height enters the design's start heights, spread and flags, as a start made
    in the design's own block would."""
    real_task = actuopt.sweep.edges.stitch_task

    def lands_low(config, jobs, timeout=None, progress=None):
        # Every edge start reaches a poor basin (1 cm) and so improves nothing.
        return [start._replace(outcome=StartOutcome("edge", True, 0.01), improvement=None)
                for start in real_task(config, jobs, timeout, progress)]

    monkeypatch.setattr(actuopt.sweep.edges, "stitch_task", lands_low)
    sweep = run_sweep(TINY_SEED_1DOF, [6.0, 8.0, 10.0, 12.0], workers=1, batch_designs=2)
    for hip in (8.0, 10.0):  # the two designs on the edge
        r = sweep.result_at(hip)
        assert r.start_heights["edge"] == 0.01
        assert r.start_spread == pytest.approx(start_spread(r.start_heights, r.height_m))
        assert Flag.MULTIMODAL in r.flags
    assert "edge" not in sweep.result_at(6.0).start_heights


def test_backward_pass_skips_only_a_neighbour_whose_best_came_from_here():
    from types import SimpleNamespace

    def run(height, success=True):
        return SimpleNamespace(success=success, objective=height, stance_time=0.3,
                               states=np.full((2, 3), height))

    best = run(0.5)
    same, other = run(0.5), run(0.4)
    here, elsewhere = (2, 3), (2, 2)
    # A run from here reached the neighbour's best: its basin is known here.
    assert descends_from([Attempt(best), Attempt(same, here)], best, here)
    # From here, but to another solution; or the best reached from elsewhere only.
    assert not descends_from([Attempt(best), Attempt(other, here)], best, here)
    assert not descends_from([Attempt(best), Attempt(same, here)], best, elsewhere)
    # A failed run does not count, nor a run that reached the best from no design
    # (a cold start: only the origin an attempt carries counts, not its solution).
    failed = run(0.5, success=False)
    assert not descends_from([Attempt(failed, here)], best, here)
    impostor = run(0.5)
    assert not descends_from([Attempt(impostor)], best, here)
