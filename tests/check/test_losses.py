"""Gearbox losses and friction: the loss physics, the programs, the exact replay, the
energy audit, the greedy oracle with losses, and bad input."""

import casadi as ca
import numpy as np
import pytest

from actuopt.ocp import programs
from actuopt.ocp.transcription import base as transcription_base
from actuopt.config import load_config
from actuopt.model.gearbox import (
    friction_torque,
    gear_torque,
    loss_powers,
    rest_bounds,
    smooth_joint_torque,
)
from actuopt.check.oracle import bang_bang_jump
from actuopt.problem.jump import JumpProblem
from actuopt.check.exact_replay import energy_audit, exact_replay
from actuopt.ocp.task import JumpTask
from actuopt.ocp.parameters import LOSS_PARAMETERS, TASK_PARAMETERS
from actuopt.ocp.parameters import model_values

from helpers import assert_one_line_exit_2

LOSSES = ["gearbox.efficiency=0.9", "gearbox.backdrive_efficiency=0.85",
          "gearbox.coulomb_friction=0.2", "gearbox.viscous_friction=0.01"]
IDEAL = ["gearbox.efficiency=1", "gearbox.backdrive_efficiency=1", "gearbox.coulomb_friction=0",
         "gearbox.viscous_friction=0", "gearbox.friction_smoothing=0.1"]
SMALL_1DOF = ["task.intervals=20"]


# ------------------------------------------------------------------ the loss physics
def test_smooth_losses_tend_to_the_exact_ones_away_from_the_switches():
    u = np.array([5.0, 5.0, -5.0, -5.0])
    w = np.array([3.0, -3.0, 3.0, -3.0])
    direction = np.sign(w)
    exact = (gear_torque(u, direction, 0.9, 0.8)
             - friction_torque(w, direction, 0.2, 0.01))
    smooth = smooth_joint_torque(u, w, 0.9, 0.8, 0.2, 0.01, 1e-3, 1e-2)
    np.testing.assert_allclose(smooth, exact, rtol=1e-12)
    # Driving: eta*u; backdriven: u/eta_b (u*w < 0), minus the friction.
    np.testing.assert_allclose(exact, [0.9 * 5 - 0.23, 5 / 0.8 + 0.23, -5 / 0.8 - 0.23,
                                       -0.9 * 5 + 0.23])


def test_losses_dissipate_and_rest_band_is_ordered():
    rng = np.random.default_rng(1)
    u, w = rng.normal(0, 10, 200), rng.normal(0, 5, 200)
    direction = np.sign(w)
    gear = gear_torque(u, direction, 0.85, 0.8)
    for k in range(len(u)):
        _, gear_loss, friction_loss = loss_powers(u[k], gear[k], w[k], direction[k], 0.2, 0.01)
        assert gear_loss >= 0 and friction_loss >= 0
    forward, backward = rest_bounds(u, 0.85, 0.8, 0.2)
    assert np.all(forward <= backward)


# ------------------------------------------------------------------ defaults change nothing
@pytest.mark.slow
def test_lossless_program_reads_no_loss_parameter():
    """With an ideal gearbox the program's functions do not depend on the loss values."""
    indices = [TASK_PARAMETERS.index(name) for name in LOSS_PARAMETERS]

    def read(overrides):
        opti = programs.transcription_for(load_config("mini-cheetah-1dof", overrides=overrides)).opti
        program = ca.Function("program", [opti.x, opti.p], [ca.vertcat(opti.f, opti.g)])
        depends = program.which_depends("i1", ["o0"], 1, False)  # per parameter
        return {i for i in indices if depends[i]}

    assert read(SMALL_1DOF) == set()
    assert read(SMALL_1DOF + LOSSES)  # the hip's loss values and the widths


@pytest.mark.parametrize("preset", ["seed-1dof", pytest.param(
    "mini-cheetah-1dof", marks=pytest.mark.slow)])
def test_explicit_ideal_gearbox_gives_identical_heights(preset, monkeypatch):
    results = []
    for overrides in (SMALL_1DOF, SMALL_1DOF + IDEAL):
        monkeypatch.setattr(transcription_base, "PROGRAMS", {})  # build each program afresh
        results.append(JumpProblem(load_config(preset, overrides=overrides)).solve(10.0))
    absent, ideal = results
    assert absent.height_m == ideal.height_m
    assert absent.check.resim_height_m == ideal.check.resim_height_m
    assert absent.check.tracked_height_m == ideal.check.tracked_height_m
    assert absent.energy.loss_j == 0 and absent.energy.audit_error < 1e-5


# ------------------------------------------------------------------ the exact replay
def _holding_torque(task, p):
    """The joint torque that holds the 1DoF leg still in its start pose."""
    x0 = np.asarray(task.start_state(p), float).ravel()
    free = float(task.model.acceleration(x0, [0.0], model_values(p)))
    unit = float(task.model.acceleration(x0, [1.0], model_values(p))) - free
    return x0, -free / unit


@pytest.mark.parametrize("margin, moves", [(-0.19, False), (-0.01, False), (0.01, True)])
def test_stiction_holds_a_leg_until_the_torque_leaves_the_band(margin, moves):
    """A constant torque ``u`` whose forward joint torque ``eta*u - tau_c`` is ``margin``
    N*m from the torque that holds the leg still: below it (and ``u/eta_b + tau_c`` above
    it) the leg stays at rest, above it the leg rises (the band of docs/theory/losses.md)."""
    task = JumpTask(load_config("mini-cheetah-1dof", overrides=LOSSES))
    p = task.parameters(10.0)
    x0, hold = _holding_torque(task, p)
    u = (hold + margin + 0.2) / 0.9
    assert u / 0.85 + 0.2 > hold
    edges = np.linspace(0, 0.05, 6)
    profile = np.full((1, 5), u)
    replay = exact_replay(task, x0, edges, profile, profile, p)
    assert replay["status"] == "ok"
    if moves:
        assert replay["ends"][1, -1] > 1e-3
        assert energy_audit(task, x0, replay, p)["audit_error"] < 1e-8
    else:
        np.testing.assert_array_equal(replay["ends"][1], 0.0)
        assert replay["motor_work"] == 0


@pytest.mark.slow
def test_energy_audit_of_a_solved_lossy_1dof_design():
    config = load_config("mini-cheetah-1dof", overrides=LOSSES)
    result = JumpProblem(config).solve(10.0)
    energy = result.energy
    assert result.check.passed_by
    assert energy.audit_error < 5e-3
    assert energy.gear_loss_j > 0 and energy.friction_loss_j > 0
    # the gear loss at least (1 - eta) of the driving work
    assert energy.gear_loss_j > 0.09 * energy.motor_work_j


def test_audit_fails_when_the_replay_and_its_accounting_disagree():
    """The audit is not trivially satisfied: accounting the friction twice breaks it."""
    task = JumpTask(load_config("mini-cheetah-1dof", overrides=LOSSES))
    p = task.parameters(10.0)
    x0, hold = _holding_torque(task, p)
    edges = np.linspace(0, 0.03, 4)
    profile = np.full((1, 3), 2.0 * hold)
    replay = exact_replay(task, x0, edges, profile, profile, p)
    good = energy_audit(task, x0, replay, p)
    assert good["audit_error"] < 1e-8 and good["friction_loss_j"] > 0
    replay["friction_loss"] *= 2
    assert energy_audit(task, x0, replay, p)["audit_error"] > 1e-3


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("setting, message", [
    ("gearbox.efficiency=0", "gearbox.efficiency: Input should be greater than 0"),
    ("gearbox.efficiency=1.1", "gearbox.efficiency: Input should be less than or equal to 1"),
    ("gearbox.backdrive_efficiency=-0.5", "gearbox.backdrive_efficiency"),
    ("gearbox.coulomb_friction=-0.2", "gearbox.coulomb_friction: Input should be greater than"),
    ("gearbox.viscous_friction=-1", "gearbox.viscous_friction: Input should be greater than"),
])
def test_bad_losses_are_one_line_and_exit_2(run_cli, tmp_path, setting, message):
    out = tmp_path / "out"
    status, _, stderr = run_cli("solve", "--preset", "mini-cheetah-1dof", "--set", setting,
                                "--hip", "5", "--out", str(out))
    assert_one_line_exit_2(status, stderr, message)
    assert not out.exists()


def test_losses_under_the_seed_convention_are_refused(run_cli, tmp_path):
    status, _, stderr = run_cli("solve", "--preset", "seed-1dof", "--set",
                                "gearbox.efficiency=0.9", "--hip", "5", "--out",
                                str(tmp_path / "out"))
    assert_one_line_exit_2(status, stderr, 'gearbox losses need leg.convention = "physical"')


# ------------------------------------------------------------------ slow: solves
# Not a preset: a heavier body, a lossier gearbox, more friction. The body may touch the
# ground (clearance 0), as the greedy push's stroke and the measured smoothing error
# below assume; at the preset's 0.05 m the g = 16 plan fails its check (3.0% open loop).
ORACLE = ["task.countermovement=false", "leg.hip_clearance=0", "leg.body_mass=1.7",
          "gearbox.efficiency=0.85",
          "gearbox.backdrive_efficiency=0.8", "gearbox.coulomb_friction=0.3",
          "gearbox.viscous_friction=0.02"]


@pytest.mark.slow
@pytest.mark.parametrize("gear", [4.0, 9.0, 16.0])
def test_optimizer_matches_the_greedy_push_with_losses(gear):
    config = load_config("mini-cheetah-1dof", overrides=ORACLE)
    result = JumpProblem(config).solve(gear)
    oracle = bang_bang_jump(JumpTask(config), gear)
    lossless = bang_bang_jump(JumpTask(load_config("mini-cheetah-1dof", overrides=ORACLE[:3])),
                              gear)
    assert oracle["height"] < 0.97 * lossless["height"]  # the losses matter here
    assert result.height_m == pytest.approx(oracle["height"], rel=0.01)
    # The check through the exact switches passes: the smoothing error is within 1%
    # (measured 2026-12-15 with friction_smoothing 0.1 rad/s: g = 9 1.8e-6, g = 16 0.90%,
    # the feedback's share of the work; 0.5 rad/s gave 1.09% and 1.08%, failing).
    assert result.check.passed_by


@pytest.mark.slow
@pytest.mark.parametrize("gear", [6.0, 14.0])
def test_height_falls_as_losses_grow(gear):
    """Monotonicity: lower efficiency, more Coulomb or viscous friction, lower height."""
    def height(*settings):
        config = load_config("mini-cheetah-1dof", overrides=[
            "task.countermovement=false", 'task.landing="none"', "simulator.replay=false",
            *settings])  # the optimizer's heights are compared: no replay under test
        return JumpProblem(config).solve(gear).height_m

    by_efficiency = [height(f"gearbox.efficiency={eta}") for eta in (1.0, 0.9, 0.8)]
    by_coulomb = [height(f"gearbox.coulomb_friction={c}") for c in (0.0, 0.2, 0.5)]
    by_viscous = [height(f"gearbox.viscous_friction={b}") for b in (0.0, 0.02, 0.05)]
    for heights in (by_efficiency, by_coulomb, by_viscous):
        assert heights[0] > heights[1] > heights[2], heights


@pytest.mark.slow
def test_energy_audit_of_a_solved_lossy_2dof_design():
    # The jump's audit is under test, not the landing or the MuJoCo replay.
    no_landing = ['task.landing="none"', "simulator.replay=false"]
    result = JumpProblem(load_config("mini-cheetah-2dof-losses", overrides=no_landing)).solve(
        5.0, 4.5)
    assert result.success and result.check.passed_by
    assert result.energy.audit_error < 5e-3
    assert result.energy.loss_j > 0
    lossless = JumpProblem(load_config("mini-cheetah-2dof", overrides=no_landing)).solve(5.0, 4.5)
    assert lossless.energy.audit_error < 5e-3 and lossless.energy.loss_j == 0
    assert result.height_m < lossless.height_m


def test_solution_json_has_the_energy_block(run_cli, tmp_path):
    import json

    out = tmp_path / "design"
    status, _, stderr = run_cli("solve", "--preset", "seed-1dof", "--set", "task.intervals=20",
                                "--hip", "10", "--no-figures", "--out", str(out))
    assert status == 0, stderr
    record = json.loads((out / "solution.json").read_text())
    assert record["series"]["joint_torque"] == record["series"]["torque"]  # no losses
    energy = record["energy"]
    assert set(energy) >= {"motor_work_j", "mechanical_energy_gain_j", "loss_j",
                           "electrical_energy_j", "audit_error"}
    assert energy["loss_j"] == 0 and energy["audit_error"] < 1e-6
    assert energy["motor_work_j"] == pytest.approx(energy["mechanical_energy_gain_j"], rel=1e-6)


def test_smoothing_widths_without_losses_leave_the_fingerprint():
    plain = load_config("mini-cheetah-1dof")
    widths = load_config("mini-cheetah-1dof", overrides=["gearbox.friction_smoothing=0.3",
                                                         "gearbox.power_smoothing=7"])
    assert widths.fingerprint() == plain.fingerprint()
    lossy = load_config("mini-cheetah-1dof-losses")
    assert load_config("mini-cheetah-1dof-losses", overrides=[
        "gearbox.friction_smoothing=0.3"]).fingerprint() != lossy.fingerprint()
