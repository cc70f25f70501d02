"""The scripts of examples/ run as a user runs them, and say what they should."""

import re
import runpy
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _run(name, capsys) -> str:
    capsys.readouterr()
    runpy.run_path(str(EXAMPLES / name), run_name="__main__")
    return capsys.readouterr().out


def _numbers(line: str) -> list[float]:
    return [float(x) for x in re.findall(r"\d+\.\d+", line)]


@pytest.mark.slow
def test_solve_one_design(capsys):
    out = _run("solve_one_design.py", capsys).splitlines()
    assert out[0].startswith("height 0.810")  # the grid's (5, 4.5): 0.8104 m
    assert out[1].startswith("checked: True")
    assert "lands its own jump" in out[-1]


@pytest.mark.slow
def test_optimize_2dof(capsys):
    out = _run("optimize_2dof.py", capsys).splitlines()
    hip, knee, height = _numbers(out[0])
    assert out[0].endswith("checked: True")
    hip_lo, hip_hi, knee_lo, knee_hi = _numbers(out[1])
    assert hip_lo < hip < hip_hi and knee_lo < knee < knee_hi
    # The 0.5-step grid's best, (5, 4), jumps 0.8105 m; the optimum is at least as high.
    assert 4.0 < hip < 5.5 and 4.0 < knee < 5.0 and height > 0.8105


@pytest.mark.slow
def test_custom_leg(capsys):
    out = _run("custom_leg.py", capsys).splitlines()
    assert out[0] == "my-leg: a longer, heavier 1DoF leg"
    grid = [_numbers(line) for line in out[1:-1]]
    assert [g for g, _ in grid] == [6.0, 9.0, 12.0, 15.0, 18.0]
    assert all(line.endswith("checked: True") for line in out[1:-1])
    ratio, height, lo, hi = _numbers(out[-1])
    assert "checked: True" in out[-1] and lo <= ratio <= hi and 6 < ratio < 18
    assert height >= max(h for _, h in grid) - 1e-4  # the optimum is at least the grid's best
