"""actuopt's physics against a model derived apart from it (``independent_leg.py``).

The other physics tests (the bang-bang oracle, the replays, compact vs AD) share
``leg_model``, ``task.parameters`` and the motor's joint-side envelope with the
optimizer, so an error there would go unseen. Here the stance dynamics come from a
Newton-Euler model written by hand, fed from the ``Config`` and the gear ratios only, and
the 1DoF jump's exact optimum is integrated on that model.
"""

import numpy as np
import pytest

from actuopt.config import load_config
from actuopt.check.oracle import bang_bang_jump
from actuopt.ocp.task import JumpTask

from independent_leg import replay_height, IndependentLeg, greedy_push

PRESETS = ("seed-1dof", "seed-2dof", "mini-cheetah-1dof", "mini-cheetah-2dof")
# Numbers unlike any preset's, so that a parameter taken from the wrong place (or a
# preset value built into a formula) shows. A 1DoF leg needs equal link lengths.
OTHER_LEG = ["leg.thigh_mass=0.5", "leg.thigh_com=0.035", "leg.thigh_inertia=1.6e-3",
             "leg.shank_mass=0.11", "leg.shank_com=0.08", "leg.shank_inertia=3.5e-4",
             "leg.body_mass=1.8", "motor.saturation_torque=2.4", "motor.free_speed=210",
             "motor.line_intercept=3.3", "motor.rotor_inertia=5e-5"]
OTHER_LENGTHS = {1: ["leg.thigh_length=0.23", "leg.shank_length=0.23"],
                 2: ["leg.thigh_length=0.23", "leg.shank_length=0.19"]}
CASES = ([pytest.param(name, [], id=name) for name in PRESETS]
         + [pytest.param(name, OTHER_LEG + OTHER_LENGTHS[1 if "1dof" in name else 2],
                         id=f"{name}-other-numbers") for name in PRESETS])
SAMPLES = 100
AGREEMENT = 1e-9  # relative; the two derivations differ by rounding only (about 1e-14)


def relative_difference(ours, theirs, floor):
    """Largest difference relative to the largest magnitude (at least ``floor``)."""
    ours, theirs = np.atleast_1d(ours), np.atleast_1d(theirs)
    return float(np.max(np.abs(ours - theirs)) / max(np.max(np.abs(theirs)), floor))


def random_stance(rng, dof, config):
    """Angles over and beyond the joint limits, rates of tens of rad/s, torques up to
    the motors' saturation, gear ratios 1-30: every term of the dynamics matters."""
    if dof == 1:
        angles = rng.uniform(np.radians(-10), np.radians(100), 1)
    else:
        angles = np.array([rng.uniform(np.radians(-20), np.radians(110)),
                           rng.uniform(np.radians(60), np.radians(300))])
    rates = rng.normal(0.0, 8.0, dof)
    gears = rng.uniform(1.0, 30.0, dof)
    torques = rng.uniform(-1, 1, dof) * gears * config.motor.motor().saturation_torque
    return angles, rates, gears, torques


@pytest.mark.parametrize("preset, overrides", CASES)
def test_stance_dynamics_agree_with_newton_euler(preset, overrides):
    """Accelerations, ground force, CoM (position, velocity) and joint speeds of
    actuopt's model equal the Newton-Euler model's at random states, torques, gears."""
    config = load_config(preset, overrides=overrides)
    task, dof = JumpTask(config), config.leg.dof
    model = task.model
    rng = np.random.default_rng(17)
    weight = 9.81 * (config.leg.body_mass + config.leg.thigh_mass + config.leg.shank_mass)
    worst = dict.fromkeys(("acceleration", "ground_force", "com", "joint_speed"), 0.0)
    for _ in range(SAMPLES):
        angles, rates, gears, torques = random_stance(rng, dof, config)
        leg = IndependentLeg.from_config(config, *gears)
        p = task.unpack(task.parameters(*gears)).model
        x = np.concatenate([angles, rates])
        accelerations, ground_force = leg.stance(angles, rates, torques)
        theirs = {"acceleration": np.asarray(model.acceleration(x, torques, p)).ravel(),
                  "ground_force": float(model.ground_force(x, torques, p)),
                  "com": np.asarray(model.com(x, p)).ravel(),
                  "joint_speed": np.asarray(model.joint_speed(x)).ravel()}
        ours = {"acceleration": accelerations, "ground_force": ground_force,
                "com": leg.com(angles, rates), "joint_speed": leg.joint_speeds(angles, rates)}
        floors = {"acceleration": 1.0, "ground_force": weight, "com": 1e-3, "joint_speed": 1.0}
        for key in worst:
            worst[key] = max(worst[key], relative_difference(ours[key], theirs[key], floors[key]))
    assert max(worst.values()) < AGREEMENT, worst


@pytest.mark.parametrize("preset", ["mini-cheetah-1dof", "mini-cheetah-2dof"])
def test_the_comparison_tells_the_conventions_apart(preset):
    """The check can fail: the same leg's Newton-Euler model under one convention
    disagrees with actuopt's model under the other by far more than the agreement
    demanded above (the rotors' spin; in 2DoF also the knee's reaction)."""
    rng = np.random.default_rng(5)
    for ours, theirs in (("physical", "seed"), ("seed", "physical")):
        ours_config, theirs_config = (load_config(preset, overrides=[f'leg.convention="{c}"'])
                                      for c in (ours, theirs))
        task, dof = JumpTask(theirs_config), theirs_config.leg.dof
        angles, rates, gears, torques = random_stance(rng, dof, theirs_config)
        x = np.concatenate([angles, rates])
        p = task.unpack(task.parameters(*gears)).model
        theirs_accel = np.asarray(task.model.acceleration(x, torques, p)).ravel()
        ours_accel = IndependentLeg.from_config(ours_config, *gears).stance(angles, rates, torques)[0]
        assert relative_difference(ours_accel, theirs_accel, 1.0) > 1e-3


# ---------------------------------------------------------------- the exact optimum

# The physical 1DoF leg without countermovement, with numbers unlike the preset's.
ORACLE_OVERRIDES = (["task.countermovement=false", "leg.initial_thigh_angle_deg=50",
                     "leg.thigh_angle_limits_deg=[0, 80]"] + OTHER_LEG + OTHER_LENGTHS[1])
# (envelope, gear ratio, whether the joint speed limit S/g lowers the height). At g = 4
# the stance ends on the joint limit, elsewhere when the foot unloads; with the box the
# push reaches S/g before its CoM speed peaks from g = 10 on (S/g = 13.1 and 8.75 rad/s
# at 16 and 24). The line through (S, 0) offers no torque at S/g, so it never binds there.
ORACLE_CASES = [("line", 4.0, False), ("line", 12.0, False), ("line", 24.0, False),
                ("box", 8.0, False), ("box", 16.0, True), ("box", 24.0, True)]
# The fast tier solves one case; the slow tier all of them (both envelopes, the box's
# speed limit binding or not).
FAST_ORACLE_CASES = {("line", 12.0)}


def _oracle_params(with_binds=True):
    return [pytest.param(*((envelope, gear, binds) if with_binds else (envelope, gear)),
                         marks=() if (envelope, gear) in FAST_ORACLE_CASES else pytest.mark.slow)
            for envelope, gear, binds in ORACLE_CASES]


def oracle_config(envelope):
    return load_config("mini-cheetah-1dof",
                       overrides=ORACLE_OVERRIDES + [f'motor.envelope="{envelope}"'])


def optimizer_height(config, hip):
    """The optimizer's jump height for one design (the one call into actuopt's solver)."""
    from actuopt.problem.jump import solve

    result = solve(config, hip, continuation=False)
    assert result.success, result.status
    return result.height_m


def exact_optimum(envelope, gear):
    config = oracle_config(envelope)
    # The greedy push maximizes the takeoff speed vz, which is what this objective
    # prices (com_apex would add the CoM height).
    assert config.task.objective == "foot_clearance"
    return config, greedy_push(IndependentLeg.from_config(config, gear), envelope)


@pytest.mark.parametrize("envelope, gear, binds", _oracle_params())
def test_optimizer_reaches_the_exact_optimum(envelope, gear, binds):
    """The optimizer's height equals the greedy push's on the independent model: no
    higher (it is the optimum, up to the mesh's error) and at most 0.2% lower. The
    gap is the mesh's: 0.075% at g = 4 on the preset's 40 intervals, 0.003% on 80."""
    config, exact = exact_optimum(envelope, gear)
    assert exact["speed_limit_binds"] == binds
    height = optimizer_height(config, gear)
    assert exact["height"] * (1 - 2e-3) < height < exact["height"] * (1 + 1e-4)



@pytest.mark.parametrize("envelope, gear", _oracle_params(with_binds=False))
def test_bang_bang_oracle_equals_the_greedy_push(envelope, gear):
    """actuopt's own oracle (on actuopt's model) against the greedy push on the
    independent model: the same takeoff speed."""
    config, exact = exact_optimum(envelope, gear)
    oracle = bang_bang_jump(JumpTask(config), gear)
    assert oracle["height"] == pytest.approx(exact["height"], rel=1e-7)
    assert oracle["takeoff_velocity"] == pytest.approx(exact["takeoff_velocity"], rel=1e-7)


@pytest.mark.parametrize("preset, ratios", [
    ("mini-cheetah-1dof", (10.5,)),
    pytest.param("mini-cheetah-2dof", (5.0, 4.5), marks=pytest.mark.slow)])
def test_the_open_loop_replay_is_the_independent_models(preset, ratios):
    """actuopt's open-loop re-simulation (CVODES on its own model) and the independent
    model under the same torque profile (DOP853) give the same height. The independent
    model holds the foot on the ground throughout, so the body may touch it (clearance
    0): at the 2DoF preset's 0.05 m the open-loop replay of (5, 4.5) pulls on the ground
    (-97 N) and takes off early, where the two models rightly part."""
    from actuopt.problem.jump import solve

    config = load_config(preset, overrides=["leg.hip_clearance=0"])
    result = solve(config, *ratios, continuation=False)
    replayed = replay_height(IndependentLeg.from_config(config, *ratios), result.trajectory.t,
                             result.trajectory.torque, result.trajectory.angles[:, 0])
    assert result.check.resim_height_m == pytest.approx(replayed, rel=1e-6)
