"""The touchdown (actuopt.landing): the rigid impact against a mass matrix built here
independently and against the 1DoF closed form, the energy it loses, the pad
simulation against Katz's relation, the landing stance against its re-simulation, the
"constrain" mode's promise, and bad input."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pandas as pd
import pytest

from actuopt.config import load_config
from actuopt.landing.assess import land
from actuopt.model.impact import katz_input_torque, rigid_impact
from actuopt.landing.pad import pad_touchdown
from actuopt.landing.stance import node_fractions
from actuopt.ocp.task import JumpTask
from actuopt.ocp.parameters import model_values
from helpers import actuopt_in_process, assert_one_line_exit_2
from independent_leg import IndependentLeg

LANDING = ['task.landing="check"']


def _task(preset, *overrides):
    return JumpTask(load_config(preset, overrides=list(LANDING) + list(overrides)))


def _independent_mass_matrix(leg: IndependentLeg, angles) -> np.ndarray:
    """H in full coordinates (y, angles) from each point's velocity ez·y' + J·(link
    rates), the links' own spin and the rotors' spin s·(link rates): nothing from
    actuopt.model."""
    zero = np.zeros(leg.dof)
    points = leg.points(angles, zero)
    # Link rates (thigh, shank) per generalized angle rate.
    links = np.array([[1.0], [-1.0]]) if leg.dof == 1 else np.eye(2)
    size = leg.dof + 1
    H = np.zeros((size, size))
    for mass, name in ((leg.body_mass, "hip"), (leg.thigh_mass, "thigh_com"),
                       (leg.shank_mass, "shank_com")):
        J = np.hstack([[[0.0], [1.0]], points[name].jacobian @ links])
        H += mass * J.T @ J
    for inertia, row in ((leg.thigh_inertia, 0), (leg.shank_inertia, 1)):
        spin = np.concatenate([[0.0], links[row]])
        H += inertia * np.outer(spin, spin)
    for spin_vector, _ in leg.rotors(np.ones(leg.dof))[0]:
        spin = np.concatenate([[0.0], spin_vector @ links])
        H += leg.rotor_inertia * np.outer(spin, spin)
    return H


@pytest.mark.parametrize("hip, knee, angles", [(5, 5, (60, 120)), (9, 15, (72, 132)),
                                               (2, 12, (30, 150)), (20, 3, (85, 100))])
def test_effective_and_locked_mass_match_an_independent_mass_matrix(hip, knee, angles):
    task = _task("mini-cheetah-2dof")
    pose = np.radians(angles)
    mp = model_values(task.parameters(hip, knee))
    impact = rigid_impact(task.model, pose, 3.0, mp)
    H = _independent_mass_matrix(IndependentLeg.from_config(task.config, hip, knee), pose)
    effective = 1 / np.linalg.inv(H)[0, 0]
    assert impact["effective_mass"] == pytest.approx(effective, rel=1e-9)
    assert impact["locked_mass"] == pytest.approx(H[0, 0], rel=1e-12)
    leg = task.config.leg
    assert H[0, 0] == pytest.approx(leg.body_mass + leg.thigh_mass + leg.shank_mass)
    assert impact["mitigation"] == pytest.approx(1 - effective / H[0, 0], rel=1e-9)
    # The rates jump by H⁻¹Jᵀ·(Λ v), which stops the foot: y' goes from -v to 0.
    jump = np.linalg.solve(H, np.eye(3)[0]) * impact["impulse"]
    assert jump[0] == pytest.approx(3.0, rel=1e-9)
    np.testing.assert_allclose(impact["rate_jump"], jump[1:], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("gear, angle", [(1, 60), (10.5, 45), (30, 80)])
def test_one_dof_effective_mass_has_its_closed_form(gear, angle):
    """1DoF, th2 = pi - th: Λ = M - H_yθ²/H_θθ, the Schur complement of the angle."""
    task = _task("mini-cheetah-1dof")
    leg, jr = task.config.leg, task.motor.rotor_inertia
    th, l, c1, c2 = math.radians(angle), leg.thigh_length, leg.thigh_com, leg.shank_com
    mb, m1, m2 = leg.body_mass, leg.thigh_mass, leg.shank_mass
    cos, sin = math.cos(th), math.sin(th)
    # Heights above the foot: hip 2l sin, thigh CoM (2l - c1) sin, shank CoM (l - c2) sin;
    # sideways: thigh CoM c1 cos, shank CoM (l - c2) cos.
    h_y = (2 * l * mb + (2 * l - c1) * m1 + (l - c2) * m2) * cos
    h_th = (mb * (2 * l * cos) ** 2 + m1 * (((2 * l - c1) * cos) ** 2 + (c1 * sin) ** 2)
            + m2 * (l - c2) ** 2 + leg.thigh_inertia + leg.shank_inertia + jr * gear**2)
    total = mb + m1 + m2
    mp = model_values(task.parameters(gear))
    impact = rigid_impact(task.model, [th], 2.0, mp)
    assert impact["effective_mass"] == pytest.approx(total - h_y**2 / h_th, rel=1e-9)
    assert impact["locked_mass"] == pytest.approx(total, rel=1e-12)
    assert impact["mitigation"] == pytest.approx(h_y**2 / (total * h_th), rel=1e-9)


@pytest.mark.parametrize("preset", ["mini-cheetah-1dof", "mini-cheetah-2dof"])
def test_mitigation_falls_as_the_reflected_inertia_grows(preset):
    task = _task(preset)
    pose = np.radians([60, 120][: task.dof])
    factors = [rigid_impact(task.model, pose, 3.0,
                            model_values(task.parameters(g, g if task.dof == 2 else None)))["mitigation"]
               for g in (1, 2, 4, 8, 16, 32, 64)]
    assert all(a > b for a, b in zip(factors, factors[1:])), factors
    assert factors[0] > 0.9 and factors[-1] < 0.5


@pytest.mark.parametrize("hip, knee", [(5, 5), (9, 15)])
def test_the_rigid_impact_loses_half_lambda_v_squared(hip, knee):
    """The model's own energy function, before (all falling at -v) and after (foot
    stopped, rates jumped)."""
    task = _task("mini-cheetah-2dof")
    pose, speed = np.radians([70, 130]), 3.5
    mp = model_values(task.parameters(hip, knee))
    impact = rigid_impact(task.model, pose, speed, mp)
    q = np.concatenate([[0.0], pose])
    before = float(task.model.energy(q, [-speed, 0, 0], mp))
    after = float(task.model.energy(q, np.concatenate([[0.0], impact["rate_jump"]]), mp))
    assert before - after == pytest.approx(impact["energy_lost"], rel=1e-9)
    assert impact["energy_lost"] == pytest.approx(impact["effective_mass"] * speed**2 / 2)


def _pad_peak(task, p, pose, speed, frequency, steps):
    mp = model_values(p)
    impact = rigid_impact(task.model, pose, speed, mp)
    omega = 2 * math.pi * frequency
    out = pad_touchdown(task.model, pose, speed, mp, impact["effective_mass"] * omega**2, 0.0,
                        2 * math.pi / omega, steps)
    katz = katz_input_torque(task.motor.rotor_inertia, task.gears(p), impact["joint_speed_jump"],
                             omega)
    return out["peak_input_torque"], np.array(katz, float)


def test_pad_simulation_converges_with_its_step():
    task = _task("mini-cheetah-2dof")
    p, pose = task.parameters(9, 9), np.radians([60, 120])
    coarse, _ = _pad_peak(task, p, pose, 4.0, 100, 100)
    fine, _ = _pad_peak(task, p, pose, 4.0, 100, 400)
    finer, _ = _pad_peak(task, p, pose, 4.0, 100, 1600)
    assert np.all(np.abs(finer - fine) < 0.1 * np.abs(fine - coarse) + 1e-9)
    np.testing.assert_allclose(fine, finer, rtol=2e-4)


def test_peak_input_torque_grows_linearly_with_a_stiff_pad_as_katz_says():
    task = _task("mini-cheetah-2dof")
    p, pose = task.parameters(9, 15), np.radians([60, 120])
    peaks, estimates = zip(*[_pad_peak(task, p, pose, 4.0, f, 800) for f in (200, 400, 800)])
    # The knee, whose speed jumps most (the hip's small jump is swamped by the knee's
    # Coriolis reaction, which the stiff pad does not scale).
    per_hertz = [peak[1] / f for peak, f in zip(peaks, (200, 400, 800))]
    assert max(per_hertz) / min(per_hertz) < 1.03  # linear in the pad frequency
    for peak, estimate in zip(peaks, estimates):
        assert peak[1] == pytest.approx(estimate[1], rel=0.03)  # Jr·g·Δw·ω_n
    # The estimate for the start pose after a 0.8 m jump, knee ratios 5, 9, 15.
    speed = math.sqrt(2 * 9.81 * 0.8)
    knee = [_pad_peak(task, task.parameters(9, g), pose, speed, 100, 400)[0][1] for g in (5, 9, 15)]
    np.testing.assert_allclose(knee, [7, 11, 14], rtol=0.05)


@pytest.mark.slow
def test_landing_stance_passes_its_resimulation():
    task = _task("mini-cheetah-2dof")
    p, pose = task.parameters(9, 9), np.radians([72, 132])
    out = land(task, p, pose, 2.5)
    assert out["own"].success and out["most"].success
    assert out["own_check"]["check_error"] <= 0.01
    assert out["most_check"]["check_error"] <= 0.01
    assert out["most"].speed > 2.5
    # At rest at the end, having started at the post-impact rates.
    impact = rigid_impact(task.model, pose, 2.5, model_values(p))
    np.testing.assert_allclose(out["own"].states[2:, 0], impact["rate_jump"], rtol=1e-6)
    np.testing.assert_allclose(out["own"].states[2:, -1], 0, atol=1e-8)


@pytest.mark.parametrize("gear", [6.0, 30.0])
def test_landing_stance_input_torque_matches_its_joint_accelerations(gear):
    """The stance's input-gear torque series (what the report plots) against
    ``u/g − Jr·g·ẇ`` with ẇ differenced from the stance's own joint speeds, and its
    peak against the program's minimized peak variable (the minimax is active)."""
    task = _task("mini-cheetah-1dof")
    p, pose = task.parameters(gear), np.radians([70.0])
    own = land(task, p, pose, 2.0)["own"]
    assert own.success
    t = own.stance_time * node_fractions(own.states.shape[1] - 1)
    speed = np.array([np.asarray(task.model.joint_speed(x)).ravel() for x in own.states.T]).T
    accel = np.vstack([np.gradient(row, t) for row in speed])
    rotor = task.motor.rotor_inertia
    differenced = own.controls / gear - rotor * gear * accel
    peak = np.abs(own.input_torque).max()
    assert peak == pytest.approx(own.peak_input_torque, rel=1e-6)
    assert np.abs(differenced - own.input_torque)[:, 1:-1].max() < 0.02 * peak


@pytest.mark.slow
@pytest.mark.parametrize("failure, overloaded", [(5.0, True), (20.0, False)])
def test_a_design_is_flagged_where_its_touchdown_overloads_the_gearbox(failure, overloaded):
    """The flag follows the pad's peak against the failure torque: the same design at
    (9, 15), its knee's peak input-gear torque between 5 and 20 N·m, is flagged with a
    5 N·m gear and not with a 20 N·m one."""
    from actuopt.problem import JumpProblem
    from actuopt.result import Flag

    config = load_config("mini-cheetah-2dof", overrides=[
        "task.intervals=24", 'solver.starts=["extension"]', f"gearbox.failure_torque={failure}"])
    result = JumpProblem(config).solve(9.0, 15.0)
    peak = max(result.landing.hip_peak_input_torque_nm, result.landing.knee_peak_input_torque_nm)
    assert 5.0 < peak < 20.0
    assert result.landing.input_torque_margin_nm == pytest.approx(failure - peak)
    assert (Flag.GEARBOX_OVERLOAD in result.flags) == overloaded


@pytest.mark.parametrize("override, message", [
    ("landing.pad_stiffness=0", "landing.pad_stiffness: Input should be greater than 0"),
    ("landing.pad_stiffness=-5", "landing.pad_stiffness: Input should be greater than 0"),
    ("gearbox.failure_torque=0", "gearbox.failure_torque: Input should be greater than 0"),
    ("task.landing=sideways", "task.landing: Input should be 'none', 'check' or 'constrain'"),
    ("landing.pad_frequency_hz=-1", "landing.pad_frequency_hz"),
])
def test_bad_landing_input_exits_2(capsys, tmp_path, override, message):
    code, _, err = actuopt_in_process(capsys, "solve", "--preset", "mini-cheetah-1dof",
                                      "--hip", "10", "--set", override, "--out", tmp_path / "o")
    assert_one_line_exit_2(code, err, message)
    assert not (tmp_path / "o").exists()


def test_constrain_needs_a_failure_torque_and_landing_the_physical_leg():
    from actuopt.config import build_config, preset_data
    from actuopt.errors import ConfigError

    data = preset_data("mini-cheetah-1dof")
    del data["gearbox"]
    data["task"]["landing"] = "constrain"
    with pytest.raises(ConfigError, match='landing = "constrain" needs gearbox.failure_torque'):
        build_config(data)
    # The seed convention's rotors are not driven through their gears: no landing there.
    seed = load_config("mini-cheetah-2dof", overrides=['leg.convention="seed"'])
    assert seed.task.landing == "check" and not seed.lands
    assert load_config("mini-cheetah-2dof").lands


def test_landing_at_its_default_leaves_the_fingerprint():
    """Sweeps stored before the landing existed still resume: its defaults are left out."""
    plain = load_config("seed-2dof")
    same = load_config("seed-2dof", overrides=['task.landing="none"',
                                               "landing.pad_frequency_hz=100"])
    assert same.fingerprint() == plain.fingerprint()
    assert load_config("seed-2dof", overrides=["landing.pad_damping_ratio=0.1"]).fingerprint() \
        != plain.fingerprint()
    physical = load_config("mini-cheetah-2dof")
    assert physical.task.landing == "check" and physical.gearbox.failure_torque == 11


@pytest.mark.slow
@pytest.mark.parametrize("gear", [6, 10.5, 16])
def test_constrain_keeps_the_input_gear_within_its_limit_and_no_higher(gear):
    """With a limit the own jumps overload (the 1DoF leg's ~5.5 N·m at 10.5), "constrain"
    lowers the jump until the pad simulation's peak is within it, and never raises it."""
    from actuopt.problem.jump import solve

    limit = ["gearbox.failure_torque=4"]
    free = solve(load_config("mini-cheetah-1dof", overrides=LANDING + limit), gear, continuation=False)
    kept = solve(load_config("mini-cheetah-1dof",
                             overrides=['task.landing="constrain"'] + limit), gear, continuation=False)
    assert free.success and kept.success
    assert "gearbox_overload" in free.row()["flags"]
    assert kept.landing.hip_peak_input_torque_nm <= 4
    assert "gearbox_overload" not in kept.row()["flags"]
    assert kept.height_m <= free.height_m
    assert kept.landing.landable == 1 and kept.passed


def test_solution_json_has_the_landing_block():
    from actuopt.output import solution_record
    from actuopt.result import JumpResult, Landing

    result = JumpResult(hip_ratio=7.0, knee_ratio=5.0)
    result.landing = Landing(hip_peak_input_torque_nm=3.1, knee_peak_input_torque_nm=7.8,
                             landable=1.0, effective_mass_kg=0.25)
    record = solution_record(result, load_config("mini-cheetah-2dof"))
    assert list(record["landing"]) == [
        "effective_mass_kg", "locked_mass_kg", "impact_mitigation_factor",
        "touchdown_speed_mps", "impulse_ns", "peak_input_torque_nm", "peak_ground_force_n",
        "landable", "max_landing_height_m"]
    assert record["landing"]["peak_input_torque_nm"] == [3.1, 7.8]
    assert record["landing"]["landable"] is True
    assert "landing" not in solution_record(result, load_config("seed-2dof"))
    peaks = [c for c in record if "peak_input" in c or "katz" in c]
    assert peaks and all("input_torque" in c for c in peaks)


# ------------------------------------------------------------------ what the user sees

def _landing_table(rows):
    columns = ["hip_ratio", "knee_ratio", "success", "checked_height_m", "landable", "flags",
               "hip_peak_input_torque_nm", "knee_peak_input_torque_nm"]
    return pd.DataFrame(rows, columns=columns)


def test_the_answer_names_the_best_survivable_design_and_its_cost():
    from actuopt.answers.sweep import sweep_lines

    config = load_config("mini-cheetah-2dof")
    table = _landing_table([
        (5.0, 5.0, True, 0.80, 0, "", 6.0, 7.0),  # the highest: cannot land
        (7.0, 5.0, True, 0.76, 1, "", 5.0, 6.5),  # the best that lands
        (9.0, 5.0, True, 0.78, 0, "gearbox_overload", 9.0, 11.5),
        (3.0, 3.0, False, np.nan, np.nan, "failed", np.nan, np.nan),
    ])
    for column in ("height_m", "check_error"):
        table[column] = table["checked_height_m"]
    text = " ".join(sweep_lines(table, config))
    assert "Best survivable design with the 11 N·m input-gear limit: hip 7 / knee 5" in text
    assert "1 design(s) overload the gearbox" in text
    assert "costs 0.0400 m (5.0%)" in text  # 0.80 - 0.76 of the best checked height
    table["landable"] = 0
    assert "No design with the 11 N·m input-gear limit lands" in " ".join(
        sweep_lines(table, config))


@pytest.mark.slow
def test_a_landing_sweep_writes_its_columns_figures_and_sentences(tmp_path):
    from actuopt.studies.sweep_folder import write_sweep
    from actuopt.sweep import run_sweep

    config = load_config("mini-cheetah-2dof", overrides=[  # the replay is not under test
        "task.intervals=24", 'solver.refine="none"', 'solver.starts=["extension"]',
        "simulator.replay=false"])
    result = run_sweep(config, [5.0, 9.0], [5.0, 9.0], workers=1)
    write_sweep(result, tmp_path, figures=True)
    table = pd.read_csv(tmp_path / "results.csv")
    peaks = ["hip_peak_input_torque_nm", "knee_peak_input_torque_nm"]
    assert set(peaks) <= {c for c in table.columns if "input_torque" in c}
    solved = table[table["height_m"].notna()]
    assert len(solved) >= 3 and solved[peaks].notna().all().all() and (solved[peaks] > 0).all().all()
    # Flagged exactly where a peak exceeds the failure torque.
    overloaded = (solved[peaks] > 11).any(axis=1)
    flagged = solved["flags"].fillna("").str.contains("gearbox_overload")
    assert (overloaded == flagged).all()
    for name in ("input_torque_map.png", "height_landing_map.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 10_000
    answer = json.loads((tmp_path / "summary.json").read_text())["answer"]
    # The best survivable design, read from the table: the highest checked design that
    # lands and does not overload its gear. On this grid one does.
    lands = solved[(solved["landable"] == 1) & solved["checked_height_m"].notna()
                   & ~solved["flags"].fillna("").str.contains("gearbox_overload")]
    assert len(lands) >= 1
    expected = lands.loc[lands["checked_height_m"].idxmax()]
    assert answer["survivable"] == {"hip_ratio": expected["hip_ratio"],
                                    "knee_ratio": expected["knee_ratio"],
                                    "height_m": expected["checked_height_m"]}
    assert any(line.startswith("Best survivable design") for line in answer["sentences"])
    html = (tmp_path / "report.html").read_text()
    assert "peak_input_torque" in html and "failure_torque_nm" in html
    # The page carries the landing figures themselves (base64 PNG).
    data = json.loads(re.search(r'id="report-data">(.*?)</script>', html, re.S).group(1))
    figures = {f["title"].split(":")[0]: f for f in data["landing"]["figures"]}
    assert [f["mime"] for f in figures.values()] == ["image/png"] * 3 + ["image/gif"]
    assert "The best design's jump, continued through the flight into the touchdown and " \
           "the landing" in figures
    assert all(len(f["data"]) > 10_000 for f in figures.values())
