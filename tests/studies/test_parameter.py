"""Parameter studies (``actuopt study``): bad input, continuation, and the body mass."""

import json
import math
from types import SimpleNamespace

import pandas as pd
import pytest

from actuopt.config import load_config
from actuopt.errors import ConfigError
from actuopt.config import parameter_range, parse_bounds
from actuopt.studies.parameter import (parse_vary,
                                     run_parameter_study, study_configs)
from helpers import actuopt_in_process, assert_one_line_exit_2

# The landing and the MuJoCo replay add columns, not heights: not under test here.
STUDY = ["study", "--preset", "mini-cheetah-1dof", "--set", 'task.landing="none"',
         "--set", "simulator.replay=false"]


@pytest.mark.parametrize("args, message", [
    (["--vary", "leg.bodymass=1:2:0.5"], "--vary leg.bodymass=1: invalid configuration: "
                                         "leg.bodymass: unknown key"),
    (["--vary", "wing.span=1"], "wing: unknown key"),
    # The last value is invalid: nothing is solved (every value is checked first).
    (["--vary", "leg.body_mass=-1:1:0.5"], "--vary leg.body_mass=-1: invalid configuration: "
                                           "leg.body_mass: Input should be greater than 0"),
    (["--vary", "leg.body_mass=2:1:0.5"], "STOP is below START"),
    (["--vary", "leg.body_mass"], "expected SECTION.KEY=START:STOP:STEP"),
    (["--vary", "leg.body_mass=1:x:1"], "malformed range"),
    (["--vary", "leg.body_mass=1", "--vary", "leg.body_mass=2"], "name a key twice"),
    (["--vary", "leg.body_mass=1", "--hip", "9:5"], "hip bounds need LO < HI, got 9:5"),
    (["--vary", "leg.body_mass=1", "--hip", "5:5"], "hip bounds need LO < HI"),
    (["--vary", "leg.body_mass=1", "--hip", "0:5"], "hip bounds must be positive gear ratios"),
    (["--vary", "leg.body_mass=1", "--hip", "-2:5"], "hip bounds must be positive gear ratios"),
    (["--vary", "leg.body_mass=1", "--hip", "2"], "--hip takes bounds LO:HI"),
    (["--vary", "leg.body_mass=1", "--knee", "2:5"], "a 1DoF leg has no knee gear ratio"),
    (["--vary", "leg.thigh_length=0.1:0.3:0.1", "--complement", "leg.shank_length=0.3"],
     "--vary leg.thigh_length=0.1, leg.shank_length=0.2: invalid configuration: leg: a 1DoF "
     "leg needs thigh_length == shank_length"),
    (["--vary", "leg.thigh_length=0.2", "--complement", "leg.shank_length"], "expected SECTION.KEY=TOTAL"),
    (["--vary", "leg.dof=2"], "--vary leg.dof=2: invalid configuration: leg: a 2DoF leg needs"),
])
def test_bad_study_input_is_one_line_exit_2(capsys, tmp_path, args, message):
    out = tmp_path / "study"
    status, _, stderr = actuopt_in_process(capsys, *STUDY, *args, "--out", out)
    assert_one_line_exit_2(status, stderr, message)
    assert not out.exists()


def test_a_study_of_another_preset_key_is_refused_at_the_knee(capsys, tmp_path):
    status, _, stderr = actuopt_in_process(capsys, "study", "--preset", "mini-cheetah-2dof",
                                           "--vary", "leg.shank_inertia=1e-4:3e-4:1e-4",
                                           "--knee", "4:1", "--out", tmp_path / "s")
    assert_one_line_exit_2(status, stderr, "knee bounds need LO < HI, got 4:1")


def test_ranges_and_bounds_parse():
    assert parameter_range("1:2:0.25", "x") == [1.0, 1.25, 1.5, 1.75, 2.0]
    assert parameter_range("-0.2:0.2:0.2", "x") == [-0.2, 0.0, 0.2]
    assert parameter_range("3e-4", "x") == [3e-4]
    assert parse_vary("leg.shank_inertia=1e-4:3e-4:1e-4").values == pytest.approx(
        [1e-4, 2e-4, 3e-4])
    assert parse_bounds("1:30", "--hip") == (1.0, 30.0)
    with pytest.raises(ConfigError, match="more than 1000 values"):
        parameter_range("0:1:1e-6", "x")


def test_every_combination_is_a_validated_configuration():
    configs = study_configs("mini-cheetah-2dof", None, ["task.countermovement=false"],
                            [parse_vary("leg.body_mass=1:2:1"),
                             parse_vary("leg.shank_length=0.2:0.3:0.1")])
    assert [values for values, _ in configs] == [(1, 0.2), (1, 0.3), (2, 0.2), (2, 0.3)]
    assert [(c.leg.body_mass, c.leg.shank_length) for _, c in configs] == [
        (1, 0.2), (1, 0.3), (2, 0.2), (2, 0.3)]
    assert all(not c.task.countermovement for _, c in configs)
    split = study_configs("mini-cheetah-2dof", None, [], [parse_vary("leg.thigh_length=0.15:0.25:0.05")],
                          [("leg.shank_length", 0.418)])
    assert [values for values, _ in split] == [(0.15, 0.268), (0.2, 0.218), (0.25, 0.168)]
    assert all(c.leg.thigh_length + c.leg.shank_length == pytest.approx(0.418) for _, c in split)


def _parabola_optimizer(calls):
    """A stand-in for actuopt.optimize.optimize on a known landscape: the height
    h(g) = h0 (1 - ((g - g*)/w)^2), with g* = 4 sqrt(mass) and h0 = 1 - 0.05 mass, so
    the optimum, its height and its 1% region are known exactly. Below mass 2 the
    optimum sits at g* / 2 instead (a jump the continuation must find)."""
    def optimize(config, hip_bounds, knee_bounds=None, **options):
        calls.append((config.leg.body_mass, tuple(hip_bounds)))
        mass = config.leg.body_mass
        best = 4 * math.sqrt(mass) * (0.5 if mass < 2 else 1.0)
        ratio = min(max(best, hip_bounds[0]), hip_bounds[1])  # the optimum inside the bounds
        width = 3.0
        height = (1 - 0.05 * mass) * (1 - ((ratio - best) / width) ** 2)
        return SimpleNamespace(hip_ratio=ratio, knee_ratio=None, height_m=height, checked=True,
                               check_error=1e-5,
                               one_percent_region={"hip": [best - 0.3, best + 0.3], "knee": None},
                               solves=3, elapsed_s=0.1)
    return optimize


def test_continuation_follows_the_optimum_and_globalizes_where_it_jumps(tmp_path):
    calls = []
    configs = study_configs("mini-cheetah-1dof", None, [], [parse_vary("leg.body_mass=1:4:0.5")])
    out = tmp_path / "study"
    study = run_parameter_study(configs, ["leg.body_mass"], (1.0, 40.0), None, out,
                                figures=True, optimize=_parabola_optimizer(calls))
    table = pd.read_csv(out / "study.csv")
    assert list(table.columns[:10]) == ["leg.body_mass", "hip_ratio", "knee_ratio", "height_m",
                                        "checked", "check_error", "hip_lo", "hip_hi",
                                        "knee_lo", "knee_hi"]
    masses = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
    expected = [4 * math.sqrt(m) * (0.5 if m < 2 else 1.0) for m in masses]
    assert table["leg.body_mass"].tolist() == masses
    assert table["hip_ratio"].tolist() == pytest.approx(expected)
    assert table["height_m"].tolist() == pytest.approx([1 - 0.05 * m for m in masses])
    assert table["hip_lo"].tolist() == pytest.approx([g - 0.3 for g in expected])
    # The first value is global; 2 (the jump: the continued optimum sits on its
    # window's edge) is globalized again, and every GLOBAL_EVERY-th value is global.
    assert table["search"].tolist() == ["global", "continued", "re-globalized", "global",
                                        "continued", "continued", "global"]
    # Continued: within +-max(30%, 1) of the previous ratio (2 at mass 1).
    assert [bounds for mass, bounds in calls if mass == 1.5] == [(1.0, 3.0)]
    window, wide = [bounds for mass, bounds in calls if mass == 2.0]
    assert window == pytest.approx((4 * math.sqrt(1.5) * 0.5 - 1, 4 * math.sqrt(1.5) * 0.5 + 1))
    assert wide == (1.0, 40.0)
    assert json.loads((out / "study.json").read_text())["keys"] == ["leg.body_mass"]
    assert (out / "figures" / "study.png").stat().st_size > 10_000
    page = (out / "report.html").read_text()
    assert "The optimal gear ratio rises as leg.body_mass grows from 1 to 4 (7 values): " \
        "from 2 to 8; the height falls: from 0.9500 to 0.8000 m." in page
    assert study.table.shape[0] == 7


@pytest.mark.slow  # three optimizations of the physical 1DoF leg, and their checks
def test_body_mass_study_on_the_mini_cheetah_1dof(capsys, tmp_path):
    """Issue 16's must-show: as the body mass grows the optimal ratio does not fall and
    the height falls, every optimum passing its check. Independently of the optimizer:
    at each mass, the optimum is at least as high as a fixed-ratio solve at the previous
    mass's optimal ratio (the continuation did not stay behind)."""
    from actuopt.problem.jump import solve

    out = tmp_path / "mass"
    status, stdout, stderr = actuopt_in_process(
        capsys, *STUDY, "--vary", "leg.body_mass=1.365:3.115:0.875", "--hip", "4:30",
        "--out", out, "--workers", "2", "--no-figures")
    assert status == 0, stderr
    table = pd.read_csv(out / "study.csv")
    assert table["leg.body_mass"].tolist() == [1.365, 2.24, 3.115]
    assert table["checked"].all()
    ratios, heights = table["hip_ratio"].tolist(), table["height_m"].tolist()
    assert all(b >= a - 0.02 for a, b in zip(ratios, ratios[1:])), ratios
    assert all(b < a for a, b in zip(heights, heights[1:])), heights
    assert (table["hip_lo"] < table["hip_ratio"]).all() and (table["hip_ratio"] < table["hip_hi"]).all()
    for (mass, previous), height in zip(zip(table["leg.body_mass"][1:], ratios), heights[1:]):
        config = load_config("mini-cheetah-1dof", overrides=[f"leg.body_mass={mass}",
                                                             'task.landing="none"',
                                                             "simulator.replay=false"])
        assert height >= solve(config, previous, continuation=False).height_m * (1 - 1e-6)
    assert stdout.splitlines()[0].startswith("The optimal gear ratio")
    assert (out / "report.html").is_file()


def test_a_height_off_its_trend_is_globalized_again():
    from actuopt.studies.parameter import breaks_trend

    assert not breaks_trend(0.66, [0.72])  # -8%: no trend known yet, within 10%
    assert breaks_trend(0.56, [0.73])  # -23%: the 2DoF split's lost basin
    assert not breaks_trend(0.45, [0.60, 0.52])  # 0.01 from the line 0.44, within 5% of 0.52
    assert breaks_trend(0.40, [0.60, 0.52])  # 0.04 below the line: more than 5% of 0.52
    assert breaks_trend(0.70, [0.60, 0.52])  # a jump up
