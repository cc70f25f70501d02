"""One design solved alone is as robust as a design in a sweep: where its own cold
starts are trapped in a poor local optimum, continuation from designs around it finds
the sweep's height, and the first line says which starts were trapped."""

import pytest

import actuopt
from helpers import actuopt_in_process


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [17.0, 18.0])
def test_a_design_solved_alone_reaches_the_sweeps_height(capsys, tmp_path, ratio):
    # The audit's leg, whose body may touch the ground: with the preset's 0.05 m
    # clearance the cold starts at 17 and 18 are not trapped.
    config = actuopt.load_config("mini-cheetah-1dof", overrides=['task.landing="none"',
                                                                 "leg.hip_clearance=0"])
    sweep = actuopt.run_sweep(config, actuopt.parse_range("14:18:1"), workers=1)
    in_sweep = sweep.result_at(ratio).height_m
    # The design's own cold starts alone reach a push too short to crouch (the audit's
    # 0.1024 m at 17 against the sweep's 0.4886 m).
    cold = actuopt.solve(config, ratio, continuation=False)
    assert cold.height_m < 0.5 * in_sweep
    alone = actuopt.solve(config, ratio)
    assert alone.height_m == pytest.approx(in_sweep, rel=0.01)
    assert alone.best_start.startswith("continuation from")
    assert {"extension", "countermovement"} <= set(alone.diagnosis.trapped_starts)
    status, out, _ = actuopt_in_process(capsys, "solve", "--preset", "mini-cheetah-1dof",
                                        "--set", 'task.landing="none"', "--set", "leg.hip_clearance=0",
                                        "--hip", ratio,
                                        "--out", tmp_path / "design", "--no-figures")
    first = out.splitlines()[0]
    assert status == 0 and f"height {alone.height_m:.4f} m" in first
    assert "reached only" in first and "a local optimum there" in first
