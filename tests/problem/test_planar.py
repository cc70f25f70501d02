"""The jump on a free planar body (``leg.base = "planar"``): bad input refused in one
line; the monoped's plan and its replays inside the friction cone, on the ground's side,
its flight conserving momentum; the rail reproduced with the body's x and pitch held on a
frictionless ground; a narrower cone that binds and costs height."""

import dataclasses

import numpy as np
import pytest

from actuopt import JumpProblem, load_config
from actuopt.check.resimulate import resimulate
from actuopt.ocp.planar.task import PlanarTask

from helpers import COARSE, actuopt_in_process, assert_one_line_exit_2, planar

PLANAR = ["--preset", "mini-cheetah-planar", "--hip", "5", "--knee", "5"]


@pytest.mark.parametrize("args, message", [
    (["--set", "ground.friction=-0.1"], "ground.friction"),
    (["--set", 'task.goal="sideways"'], "task.goal"),
    (["--set", 'task.contact_sequence=[["leg"], ["front"]]'], "names the leg 'front'"),
    (["--set", "body.hip_offsets=[[0.3, 0.0]]"], "lies outside the body"),
    (["--set", "body.height=0.8"], "below the ground"),
    (["--set", 'task.goal="distance"', "--set", 'leg.base="rail"'], "needs leg.base"),
    (["--set", 'task.travel="backward"'], "task.travel needs task.goal"),
])
def test_bad_planar_input_is_one_line_exit_2(capsys, tmp_path, args, message):
    status, _, stderr = actuopt_in_process(capsys, "solve", *PLANAR, *args, "--out",
                                           str(tmp_path / "out"), cwd=tmp_path)
    assert_one_line_exit_2(status, stderr, message)
    assert list(tmp_path.iterdir()) == []


def forces(result):
    """Each foot's (Fx, Fz) at the plan's nodes and midpoints."""
    return result.trajectory.foot_force_x, result.trajectory.foot_force_z


@pytest.fixture(scope="module")
def monoped():
    config = planar()
    return config, JumpProblem(config).solve(5, 5)


@pytest.mark.slow
def test_the_monoped_passes_inside_its_cone_above_the_ground(monoped):
    config, result = monoped
    assert result.success and result.check.passed_by, result.check.check_note
    weight = PlanarTask(config).weight(PlanarTask(config).parameters(5, 5))
    mu, tolerance = config.ground.friction, 0.01 * weight  # the 1% of the weight
    fx, fz = (np.atleast_2d(f) for f in forces(result))
    assert fz.min() >= -tolerance
    assert np.all(np.abs(fx) <= mu * fz + tolerance)
    planar_part = result.planar
    for prefix in ("", "resim_", "tracked_"):
        assert getattr(planar_part, f"{prefix}cone_excess") <= 0.01, prefix
        assert getattr(planar_part, f"{prefix}lowest_point_m") >= -1e-3, prefix
    # The cone binds: the best push leans on its edge.
    assert planar_part.friction_ratio == pytest.approx(mu, rel=1e-6)
    # The landing-pitch bound holds in the plan and, within a degree, in its replay.
    bound = config.task.landing_pitch_deg
    assert abs(planar_part.touchdown_pitch_deg) <= bound + 1e-6
    assert abs(planar_part.replay_touchdown_pitch_deg) <= bound + 1.0


@pytest.mark.slow
def test_the_replayed_flight_conserves_momentum(monoped):
    _, result = monoped
    assert result.planar.flight_status == "ok"
    assert result.planar.flight_momentum_drift < 1e-6
    assert result.planar.flight_angular_momentum_drift < 1e-6
    # Ballistic: the apex is the takeoff CoM's height plus vz^2 / 2g.
    t = result.trajectory
    rise = t.com_vz[-1] ** 2 / (2 * 9.81)
    assert result.planar.com_rise_m == pytest.approx(rise, rel=1e-9)
    assert result.planar.com_apex_m == pytest.approx(t.com_z[-1] - t.com_z[0] + rise, rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("hip, knee, intervals", [(5, 5, 40), (7, 4, 40), (9, 9, 80)])
def test_held_body_on_frictionless_ground_is_the_rail(hip, knee, intervals):
    """The held monoped on frictionless ground jumps as high as the rail's 2DoF leg
    (within the issue's 0.1%), and the physics agree: its plan's torques replayed on the
    rail's own model (``model/leg.py``, derived apart from ``model/planar.py``) reach the
    heights its replays on the planar model reach. At (9, 9) on 40 intervals the rail's
    program stops on a plan of 0.28 s stance (0.5569 m, passing its check) that the
    planar one does not reach from its starts (0.5386 m, 0.39 s); on 80 both reach the
    0.39 s plan, 0.002% apart."""
    mesh = f"task.intervals={intervals}"
    common = [*COARSE, 'task.objective="foot_clearance"', mesh]
    rail_problem = JumpProblem(load_config("mini-cheetah-2dof", overrides=common))
    rail = rail_problem.solve(hip, knee)
    held = JumpProblem(planar('task.objective="foot_clearance"', "ground.friction=0",
                              'leg.lock_body=["x", "pitch"]', mesh))
    cold = held.solve(hip, knee)
    assert rail.check.passed_by and cold.check.passed_by
    assert cold.height_m == pytest.approx(rail.height_m, rel=1e-3)  # the 0.1%
    plan = cold.solution
    on_rail = dataclasses.replace(
        rail.solution, states=np.vstack([plan.states[3:5], plan.states[8:10]]),
        controls=plan.controls, stance_time=plan.stance_time, extra={})
    replay = resimulate(rail_problem.task, rail_problem.transcription, on_rail,
                        rail_problem.parameters(hip, knee))
    # Open loop, the same torques on the two models: the same height (at (5, 5) they
    # agree to 6e-6 where the open loop itself drifts 4% from the plan). The tracked
    # replays hold the plan by feedback laws of their own: each reproduces the plan.
    assert replay["resim_height"] == pytest.approx(cold.check.resim_height_m, rel=1e-4)
    assert replay["tracked_height"] == pytest.approx(cold.height_m, rel=1e-3)


@pytest.mark.slow
def test_a_narrow_cone_binds_and_costs_height(monoped):
    _, wide = monoped
    narrow = JumpProblem(planar("ground.friction=0.2")).solve(5, 5)
    assert narrow.check.passed_by
    assert narrow.planar.friction_ratio == pytest.approx(0.2, rel=1e-6)
    assert narrow.height_m < wide.height_m * 0.99


@pytest.mark.slow
def test_the_trajectory_holds_what_a_replay_needs(monoped):
    config, result = monoped
    t, leg = result.trajectory, config.leg
    # The robot's mass by hand: the body (with the ab/ad link) and the one leg's links.
    assert t.total_mass_kg == pytest.approx(leg.body_mass + leg.thigh_mass + leg.shank_mass)
    nodes = len(t.t)
    for name in ("body_x", "body_z", "pitch", "body_vx", "body_vz", "pitch_rate", "com_x",
                 "com_z", "com_vx", "com_vz", "phase"):
        assert np.shape(getattr(t, name)) == (nodes,), name
    assert np.atleast_2d(t.foot_force_x).shape == (1, len(t.foot_force_t))
    # The body starts level and at rest, its hip above the foot.
    assert t.pitch[0] == 0 and t.body_vz[0] == 0
    assert t.body_z[0] == pytest.approx(leg.start_hip_height())


@pytest.mark.slow
def test_a_rail_configuration_on_the_planar_base_solves():
    """`--set leg.base='"planar"'` on the rail's 2DoF preset, with the stated defaults."""
    config = load_config("mini-cheetah-2dof", overrides=[
        'leg.base="planar"', 'task.landing="none"', "task.intervals=40",
        'solver.starts=["countermovement"]'])
    result = JumpProblem(config).solve(5, 5)
    assert result.check.passed_by, result.check.check_note
    assert result.planar.friction_ratio <= config.ground.friction * (1 + 1e-6)
    assert abs(result.planar.touchdown_pitch_deg) <= config.task.landing_pitch_deg + 1e-6


@pytest.mark.slow
def test_the_drawn_flight_lands_at_the_replayed_pitch(monoped, tmp_path):
    """The figures' flight (the takeoff pose held, turned about the CoM at the takeoff
    angular momentum) starts from the plan's last outline and lands at the pitch the
    hybrid replay integrated; the planar figures are written instead of the rail's."""
    from actuopt.figures.design import design_figures
    from actuopt.figures.planar import flight_poses

    config, result = monoped
    t = result.trajectory
    _, duration = flight_poses(result, config, [])
    (takeoff, touchdown), _ = flight_poses(result, config, [0.0, duration])
    assert np.abs(takeoff - np.vstack([t.outline_x[:, -1], t.outline_z[:, -1]])).max() < 1e-12

    def pitch(outline):  # the box's first edge, level at the start
        return np.degrees(np.arctan2(outline[1, 1] - outline[1, 0],
                                     outline[0, 1] - outline[0, 0]))

    assert pitch(takeoff) == pytest.approx(np.degrees(t.pitch[-1]), abs=1e-9)
    assert pitch(touchdown) == pytest.approx(result.planar.replay_touchdown_pitch_deg, abs=0.05)
    assert abs(pitch(touchdown) - pitch(takeoff)) > 1.0  # it does turn
    design_figures(result, config, tmp_path)
    assert {p.name for p in tmp_path.iterdir()} == {
        "torque_speed.png", "time_series.png", "jump.png", "friction_cone.png", "jump.gif"}


@pytest.mark.slow
def test_the_knees_own_limits_hold_on_the_planar_base(monoped):
    """`leg.knee_angle_limits_deg` (shank minus thigh) binds the planar plan as it binds
    the rail's, and a tighter knee costs height."""
    config, free = monoped
    bent = np.degrees(free.trajectory.angles[1] - free.trajectory.angles[0])
    start = config.leg.initial_shank_angle_deg - config.leg.initial_thigh_angle_deg
    hi = (start + bent.max()) / 2  # below the free plan's deepest bend, above the start
    assert bent.max() > hi + 5
    limited = planar(f"leg.knee_angle_limits_deg=[0.0, {hi}]")
    result = JumpProblem(limited).solve(5, 5)
    assert result.check.passed_by, result.check.check_note
    knee = np.degrees(result.trajectory.angles[1] - result.trajectory.angles[0])
    assert knee.min() >= -1e-6 and knee.max() <= hi + 1e-6
    # It binds: the nodes come within 0.1° of it (it holds at the midpoints too).
    assert knee.max() >= hi - 0.1
    assert result.height_m < free.height_m


@pytest.mark.slow
def test_the_touchdown_holds_the_flight_and_sticks_or_says_it_slides(monoped):
    """`task.landing = "check"` on the planar base: the held flight ends at the pitch the
    program bounded; the impact's numbers are finite and consistent (the energy lost is
    at most the kinetic energy at touchdown, Katz's estimate against the failure
    torque); a foot whose impulse leaves its cone is said to slide."""
    from actuopt.model.planar_touchdown import flight_duration, held_flight

    config, result = monoped
    checking = planar('task.landing="check"')
    landed = JumpProblem(checking).landed(result)
    part, task = landed.planar, PlanarTask(checking)
    assert landed.height_m == result.height_m  # the landing adds columns, not height
    assert part.touchdown_status in ("ok", "slides")
    assert (part.touchdown_status == "ok") == (
        part.touchdown_impulse_ratio <= checking.ground.friction * (1 + 1e-9))
    p = task.parameters(5, 5)
    mp, n = task.model_parameters(p), task.model.n_coordinates
    final = result.solution.states[:, -1]
    q, qd = held_flight(task.model, final[:n], final[n:], mp,
                        flight_duration(task.model, final[:n], final[n:], mp))
    assert np.degrees(q[2]) == pytest.approx(part.touchdown_pitch_deg, abs=1e-9)
    kinetic = float(task.model.energy(q, qd, mp)) - float(task.model.energy(q, 0 * qd, mp))
    assert 0 < part.touchdown_energy_lost_j <= kinetic
    assert part.touchdown_foot_speed_mps > 0 and part.touchdown_impulse_ns > 0
    failure = min(checking.gearbox.values("failure_torque", 2))
    assert part.touchdown_input_torque_margin_nm == pytest.approx(
        failure - part.touchdown_katz_input_torque_nm)
    assert ("gearbox_overload" in landed.row()["flags"]) == (part.touchdown_input_torque_margin_nm < 0)


