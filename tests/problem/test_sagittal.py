"""The sagittal half-robot (`mini-cheetah-sagittal`: a hind and a front leg on one body,
each standing for a pair): both feet leaving together inside their cones, the front leg's
own ratios, a staggered takeoff holding the simultaneous one and the other order beating
it, and the README's answers for height and distance."""

from pathlib import Path

import numpy as np
import pytest

from actuopt import JumpProblem, load_config
from actuopt.ocp.planar.task import PlanarTask
from actuopt.ocp.transcription.base import Guess


# The README's answers come from `optimize`, every start at every design; each test
# solves a design from the start that reaches that answer (the other start comes within
# 4e-3 m of it, or reaches it too), so as to run the module in half the time.
START = {kind: f'solver.starts=["{kind}"]' for kind in ("extension", "countermovement")}


def stored_start(name: str) -> Guess:
    """A plan stored in tests/data (states, controls, stance time, the program's extra
    variables), as a start: without multipliers only a starting point, with them (where
    stored) a warm start from that solution."""
    stored = np.load(Path(__file__).parents[1] / "data" / name)
    multipliers = stored["multipliers"] if "multipliers" in stored.files else None
    return Guess(stored["states"], stored["controls"], float(stored["stance_time"]),
                 "stored", multipliers, {key[len("extra_"):]: stored[key]
                                         for key in stored.files if key.startswith("extra_")})


def checked_from_store(problem, hip, knee, name: str):
    """Design ``(hip, knee)`` solved from the plan stored as ``name``
    (:func:`stored_start`): the run, which must converge, and its result, which must pass
    its check."""
    run = problem.transcription.solve(problem.parameters(hip, knee), stored_start(name))
    assert run.usable, run.status
    result = problem.assess(hip, knee, [run])
    assert result.check.passed_by, result.check.check_note
    return run, result


def forces(result):
    """Each foot's (Fx, Fz) at the plan's nodes and midpoints."""
    return result.trajectory.foot_force_x, result.trajectory.foot_force_z


@pytest.fixture(scope="module")
def together():
    """The sagittal layout at (5, 5), both feet leaving together: (config, result)."""
    config = load_config("mini-cheetah-sagittal", overrides=[
        'task.landing="none"', 'solver.starts=["countermovement"]',
        'task.contact_sequence=[["hind", "front"]]'])
    return config, JumpProblem(config).solve(5, 5)


@pytest.mark.slow
def test_the_half_robot_lifting_both_feet_at_once_passes_inside_its_cones(together):
    """The sagittal layout (two legs, each a pair), both feet leaving together."""
    config, result = together
    assert result.check.passed_by, result.check.check_note
    leg, part = config.leg, result.planar
    # The body and its ab/ad links, and four real legs' thighs and shanks.
    assert part.total_mass_kg == pytest.approx(leg.body_mass + 4 * (leg.thigh_mass
                                                                    + leg.shank_mass))
    weight = 9.81 * part.total_mass_kg
    fx, fz = forces(result)
    assert np.shape(fx) == (2, len(result.trajectory.foot_force_t))
    assert fz.min() >= -0.01 * weight
    assert np.all(np.abs(fx) <= config.ground.friction * fz + 0.01 * weight)
    for prefix in ("", "resim_", "tracked_"):
        assert getattr(part, f"{prefix}cone_excess") <= 0.01, prefix
        assert getattr(part, f"{prefix}lowest_point_m") >= -1e-3, prefix
    assert abs(part.touchdown_pitch_deg) <= config.task.landing_pitch_deg + 1e-6
    assert part.flight_momentum_drift < 1e-6 and part.flight_angular_momentum_drift < 1e-6


@pytest.mark.slow
def test_the_torque_speed_figure_draws_both_legs_in_their_pairs_boxes(
        monkeypatch, tmp_path, together):
    """torque_speed.png of the half-robot: a row per leg, each joint's box two motors'
    (each planar leg stands for a pair), and every planned torque inside it."""
    from actuopt.figures import design

    config, result = together
    drawn = []
    monkeypatch.setattr(design, "save_figure", lambda fig, path: drawn.append(fig))
    design.torque_speed(result, config, tmp_path / "torque_speed.png")
    axes = [ax for ax in drawn[0].axes if ax.get_title()]
    assert [ax.get_title() for ax in axes] == [
        "hind hip, gear 5", "hind knee, gear 5", "front hip, gear 5", "front knee, gear 5"]
    motor = PlanarTask(config).motor
    box = 2 * motor.joint_side(5.0)["max_torque"]
    assert axes[0].get_ylim()[1] == pytest.approx(1.15 * box)
    torques = np.asarray(result.trajectory.controls)
    assert np.abs(torques).max() <= box * (1 + 1e-6)
    assert np.abs(torques).max() > 0.5 * box  # a single motor's box would not hold it


@pytest.mark.slow
def test_the_front_leg_takes_its_own_ratios(together):
    """`leg.front_ratios` gives the sagittal half-robot's front leg its own gears: the
    design's own ratios there reproduce the unset case exactly, and other ratios reach
    the front joints' motors (their speeds are the joints' times the front ratios, inside
    the front motors' box) and move the answer."""
    overrides = ['task.landing="none"', 'solver.starts=["countermovement"]']
    _, shared = together
    same = JumpProblem(load_config("mini-cheetah-sagittal", overrides=[
        *overrides, "leg.front_ratios=[5.0, 5.0]"])).solve(5, 5)
    assert same.height_m == pytest.approx(shared.height_m, rel=1e-9)
    front = load_config("mini-cheetah-sagittal", overrides=[
        *overrides, "leg.front_ratios=[9.0, 9.0]"])
    result = JumpProblem(front).solve(5, 5)
    assert result.check.passed_by, result.check.check_note
    t, motor = result.trajectory, PlanarTask(front).motor
    moving = np.abs(t.joint_speed) > 1e-3
    gears = [np.median(t.motor_speed[i][moving[i]] / t.joint_speed[i][moving[i]])
             for i in range(4)]  # hind hip, hind knee, front hip, front knee
    assert gears == pytest.approx([5.0, 5.0, 9.0, 9.0], rel=1e-9)
    assert np.abs(t.motor_speed).max() <= motor.free_speed * (1 + 1e-6)
    assert np.abs(t.motor_torque).max() <= motor.saturation_torque * (1 + 1e-6)
    assert abs(result.height_m - shared.height_m) > 0.01


@pytest.mark.slow
def test_the_readme_answer_of_the_half_robot():
    """README: the sagittal half-robot, both feet leaving together, at `optimize`'s
    answer (5.63, 4.07): 0.7303 m, above the design (5, 5)'s 0.7037 m."""
    config = load_config("mini-cheetah-sagittal", overrides=[
        'task.landing="none"', START["extension"]])
    best = JumpProblem(config).solve(5.628115, 4.067336)
    assert best.check.passed_by, best.check.check_note
    assert best.height_m == pytest.approx(0.7303, abs=5e-4)
    assert best.height_m > 0.7037 + 0.02


@pytest.mark.slow
def test_the_readme_distance_answer_of_the_half_robot():
    """README: the half-robot jumps furthest forward at `optimize`'s (7.72, 5.09),
    1.5267 m; its height's optimum (5.63, 4.07) goes 5.6% shorter, and the distance's
    optimum jumps 5.0% below the best height: the two goals want different ratios."""
    def problem(*overrides):
        return JumpProblem(load_config("mini-cheetah-sagittal", overrides=[
            'task.landing="none"', *overrides]))

    best = problem('task.goal="distance"', START["extension"]).solve(7.723858, 5.087577)
    assert best.check.passed_by, best.check.check_note
    assert best.height_m == pytest.approx(1.5267, abs=5e-4)
    at_height_optimum = problem('task.goal="distance"', START["countermovement"]).solve(
        5.628115, 4.067336)
    assert at_height_optimum.check.passed_by
    assert at_height_optimum.height_m == pytest.approx(1.4412, abs=5e-4)
    at_distance_optimum = problem(START["countermovement"]).solve(7.723858, 5.087577)
    assert at_distance_optimum.check.passed_by
    assert at_distance_optimum.height_m == pytest.approx(0.6936, abs=5e-4)


@pytest.mark.slow
def test_a_staggered_takeoff_holds_the_simultaneous_one(together):
    """A given order (`[["hind", "front"], ["hind"]]`: both feet, then the hind foot
    alone) contains both feet leaving together as the case of an empty second phase. At
    (5, 5) its optimum is that case: the second phase shrinks to nothing and the height is
    the simultaneous takeoff's."""
    overrides = ['task.landing="none"', 'solver.starts=["countermovement"]']
    _, both_at_once = together
    staggered = JumpProblem(load_config("mini-cheetah-sagittal", overrides=[
        *overrides, 'task.contact_sequence=[["hind", "front"], ["hind"]]'])).solve(5, 5)
    assert staggered.check.passed_by, staggered.check.check_note
    assert staggered.planar.contact_sequence == "hind + front; hind"
    first, second = (float(d) for d in staggered.planar.phase_times_s.split(";"))
    assert second < 1e-6 * first
    assert staggered.height_m == pytest.approx(both_at_once.height_m, rel=1e-4)


@pytest.mark.slow
def test_lifting_the_hind_foot_first_jumps_higher_than_both_at_once(together):
    """The other order (`[["hind", "front"], ["front"]]`: the hind foot leaves first and
    the front leg pushes on) jumps higher at (5, 5) than both feet at once: 0.8009 m
    against 0.7037 m, inside the front foot's cone, the hind foot carrying nothing once
    it has left. `"auto"` reaches it from the takeoff of both feet at once (about 1300
    iterations); here the solve starts from that answer, stored without its multipliers
    (`tests/data/sagittal_front_last_5_5.npz`), and must converge, pass the check and
    beat the simultaneous takeoff solved here; so must this order's optimum (its plan
    stored with its multipliers, `sagittal_front_last_height_optimum.npz`)."""
    overrides = ['task.landing="none"', 'solver.starts=["countermovement"]']
    _, both_at_once = together
    problem = JumpProblem(load_config("mini-cheetah-sagittal", overrides=[
        *overrides, 'task.contact_sequence=[["hind", "front"], ["front"]]']))
    run, result = checked_from_store(problem, 5, 5, "sagittal_front_last_5_5.npz")
    assert result.planar.contact_sequence == "hind + front; front"
    first, second = (float(d) for d in result.planar.phase_times_s.split(";"))
    assert second > 0.05
    assert result.height_m == pytest.approx(0.8009, abs=5e-4)
    assert result.height_m > 1.1 * both_at_once.height_m
    fx, fz = forces(result)
    weight = 9.81 * result.planar.total_mass_kg
    later = result.trajectory.foot_force_t > first + 1e-9
    assert np.abs(np.vstack([fx[0, later], fz[0, later]])).max() < 1e-6 * weight
    assert np.all(np.abs(fx[1]) <= 0.4 * fz[1] + 0.01 * weight)
    # README: near this order's optimum (`optimize --hip 3:9 --knee 3:9 --lattice 1`:
    # 5.62 / 4.29 at 0.8150 m) the height is flat and its branches differ by 0.3%: warm
    # from (5, 5) in quarter steps towards it, the plan rises to 0.8139 m at (5.47, 4.46),
    # 11% above both feet at once's optimum (0.7303 m), and 0.8126 m at the optimum.
    heights = []
    for step in (0.25, 0.5, 0.75):
        hip, knee = 5 + step * 0.623167, 5 - step * 0.713803
        run = problem.transcription.solve(problem.parameters(hip, knee), run.as_guess())
        assert run.usable, run.status
        heights.append(run.objective)
    assert np.all(np.diff([result.height_m, *heights]) > 0)
    best = problem.assess(hip, knee, [run])
    assert best.check.passed_by, best.check.check_note
    assert best.height_m == pytest.approx(0.8139, abs=5e-4)
    assert best.height_m > 1.1 * 0.7303
    # The optimum itself. Started without multipliers, the solve there drifts to the
    # branch continuation reaches (0.8126 m); from its plan and multipliers stored
    # (`sagittal_front_last_height_optimum.npz`), it must stay on optimize's branch: a
    # solution of this program at that design, which passes its check.
    _, optimum = checked_from_store(problem, 5.623167210238298, 4.286197093047559,
                                    "sagittal_front_last_height_optimum.npz")
    assert optimum.height_m == pytest.approx(0.8150, abs=5e-4)


@pytest.mark.slow
def test_lifting_the_hind_foot_first_jumps_furthest():
    """README: for distance too the hind foot leaves first. This order's optimum
    (`optimize --hip 4:11 --knee 3:8 --lattice 1`) is (6.19, 5.00) at 1.7705 m, 16%
    beyond both feet at once's best (1.5267 m). Started from that answer, stored without
    its multipliers (`tests/data/sagittal_front_last_distance_optimum.npz`), the solve
    must converge there and pass its check, the hind foot carrying nothing once it has
    left. Warm in quarter steps to this order's height optimum (5.62, 4.29), the
    distance falls to 1.7336 m, 2.1% short."""
    hip, knee = 6.188580391137487, 4.995373807081956
    problem = JumpProblem(load_config("mini-cheetah-sagittal", overrides=[
        'task.landing="none"', 'task.goal="distance"', START["countermovement"],
        'task.contact_sequence=[["hind", "front"], ["front"]]']))
    run, best = checked_from_store(problem, hip, knee,
                                   "sagittal_front_last_distance_optimum.npz")
    assert best.height_m == pytest.approx(1.7705, abs=5e-4)
    assert best.height_m > 1.15 * 1.5267
    first = float(best.planar.phase_times_s.split(";")[0])
    fx, fz = forces(best)
    later = best.trajectory.foot_force_t > first + 1e-9
    weight = 9.81 * best.planar.total_mass_kg
    assert later.any() and np.abs(np.vstack([fx[0, later], fz[0, later]])).max() < 1e-6 * weight
    for step in (0.25, 0.5, 0.75, 1.0):
        run = problem.transcription.solve(problem.parameters(
            hip + step * (5.623167 - hip), knee + step * (4.286197 - knee)), run.as_guess())
        assert run.usable, run.status
    at_height_optimum = problem.assess(5.623167, 4.286197, [run])
    assert at_height_optimum.check.passed_by, at_height_optimum.check.check_note
    assert at_height_optimum.height_m == pytest.approx(1.7336, abs=5e-4)


@pytest.mark.slow
def test_a_ratio_of_the_half_robot_moves_both_legs_in_optimize(together):
    """Unless `leg.front_ratios` is set, the hip ratio is both legs' hip ratio (the knee's
    likewise), so `optimize` frees both legs' entries with one variable: the freed
    program's answer on its bounds is the fixed program's there (to 1e-9), and its
    bounds' multipliers are the gradient from the fixed program's multipliers (the
    envelope theorem, summed over both legs' entries of the task's own parameter order).
    Before, the front leg stayed at the start's ratios and the gradient was read at the
    rail's parameter indices (-0.009 and -11.2 m per unit ratio at (5, 5)). The
    finite differences agree to 25%: the optimal value bends on this scale (its slope at
    (5, 5) moves by 15% from a step of 0.01 to one of 0.0005)."""
    from actuopt.optimize.design import design_spec
    from actuopt.optimize.program import free_program
    from actuopt.optimize.sensitivity import objective_gradient

    config, result = together
    problem = JumpProblem(config)
    program = free_program(problem.transcription, design_spec(config, ()).free)
    free = program.solve(problem.parameters(5.0, 5.0), np.array([4.8, 4.8]),
                         np.array([5.3, 5.3]), np.array([5.0, 5.0]),
                         result.solution.as_guess())
    assert free.raw.success
    assert free.values == pytest.approx([5.3, 4.8], abs=1e-6)  # up the hip, down the knee
    found = [float(v) for v in free.values]
    fixed = problem.warm_solve(*found, free.raw)
    assert fixed.objective == pytest.approx(free.raw.objective, rel=1e-9)
    gradient = objective_gradient(problem, fixed, found)
    assert gradient[0] > 1e-3 and gradient[1] < -1e-2
    assert list(free.bound_multipliers) == pytest.approx(gradient, rel=1e-4)
    step = 0.01
    slopes = []
    for axis in range(2):
        up, down = ([5.0 + s * step * (axis == 0), 5.0 + s * step * (axis == 1)]
                    for s in (1, -1))
        slopes.append((problem.warm_solve(*up, result.solution).objective
                       - problem.warm_solve(*down, result.solution).objective) / (2 * step))
    assert objective_gradient(problem, result.solution, [5.0, 5.0]) == pytest.approx(
        slopes, rel=0.25)
