"""The planar floating base's dynamics against a second derivation (recursive
Newton-Euler in NumPy, ``independent_planar.py``), at random states, both layouts."""

import casadi as ca
import numpy as np
import pytest

from actuopt.model.planar import build_planar_model

from independent_planar import NewtonEulerBase, parameter_vector, random_values

SAMPLES = 20
AGREEMENT = 1e-9  # relative; the two derivations differ by rounding only


def relative(ours, theirs):
    return float(np.max(np.abs(ours - theirs)) / max(np.max(np.abs(theirs)), 1.0))


# The two-leg model takes some 14 s of CPU to derive where the disk cache is cold.
@pytest.mark.parametrize("legs", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_mass_matrix_bias_and_feet_agree_with_newton_euler(legs):
    rng = np.random.default_rng(24 + legs)
    model = build_planar_model(legs)
    n = model.n_coordinates
    for _ in range(SAMPLES):
        values = random_values(legs, rng)
        mp = parameter_vector(legs, values)
        other = NewtonEulerBase(legs, values)
        q, qd = rng.uniform(-2, 2, n), rng.uniform(-5, 5, n)
        assert relative(np.array(model.mass_matrix(q, mp)), other.mass_matrix(q)) < AGREEMENT
        assert relative(np.asarray(model.bias(q, qd, mp)).ravel(), other.bias(q, qd)) < AGREEMENT
        assert relative(np.array(model.foot_jacobian(q, mp)), other.foot_jacobian(q)) < AGREEMENT
        assert relative(np.asarray(model.foot_bias(q, qd, mp)).ravel(), other.foot_bias(q, qd)) < AGREEMENT
        ours = np.asarray(model.momentum(q, qd, mp)).ravel()
        assert relative(ours, other.momentum(q, qd)[0]) < AGREEMENT


def test_held_body_on_frictionless_ground_has_the_rails_dynamics():
    """The monoped with its body's x and pitch held and its foot sliding is the rail leg:
    its angle accelerations and normal force are the rail model's (``model/leg.py``,
    derived apart) at random stance states, torques and parameters."""
    from actuopt.model.leg import PARAMETERS, build_leg_model
    from actuopt.model.planar import constrained_dynamics

    rng = np.random.default_rng(7)
    rail, model = build_leg_model(2, "physical"), build_planar_model(1)
    for _ in range(SAMPLES):
        values = random_values(1, rng)
        values.update(hip_x_0=0.0, hip_z_0=0.0)
        leg = {name: values.get(f"{name}_0", values.get(name)) for name in PARAMETERS}
        mp = parameter_vector(1, values)
        angles = [rng.uniform(0.1, 1.4), rng.uniform(1.7, 3.0)]
        rates, torques = rng.uniform(-5, 5, 2), rng.uniform(-20, 20, 2)
        q = np.array([0.0, 0.0, 0.0, *angles])
        q[1] = -float(model.points(q, mp)[1, 2])  # the foot on the ground
        qd = np.zeros(5)
        qd[3:] = rates
        qd[1] = -float((model.foot_jacobian(q, mp) @ qd)[1])  # the foot's height held
        accel, force = constrained_dynamics(model, q, qd, torques, mp, (0,), True, (1, 3, 4))
        x = np.concatenate([angles, rates])
        theirs = np.asarray(rail.acceleration(x, torques, [leg[k] for k in PARAMETERS])).ravel()
        # CasADi expressions of numbers (constrained_dynamics): evaluated to numbers.
        assert relative(np.asarray(ca.evalf(accel)).ravel()[3:], theirs) < AGREEMENT
        normal = float(rail.ground_force(x, torques, [leg[k] for k in PARAMETERS]))
        assert relative(float(force[0]), normal) < AGREEMENT
