"""The rigid impact at touchdown (Wensing et al. 2017, IEEE T-RO 33(3), Sec. III).

In the model's full coordinates ``q = (y, angles)``, ``y`` the foot height, the hip's
rail is built in (the hip has no sideways coordinate) and the foot is free to slide
sideways, so the contact constrains one velocity only, the foot's vertical one,
``y'``: the contact Jacobian is the single row ``J = e_y = (1, 0, ...)``. The full mass
matrix ``H`` (``model.full_dynamics``) holds the reflected rotor inertias
``Jr·(g·w)²``, so the rotors are free (backdriven) in the impact. Then

* ``Λ = (J H⁻¹ Jᵀ)⁻¹ = 1 / (H⁻¹)_yy``, the effective mass at the foot;
* ``Λ_L = H_yy``, the locked mass (the leg rigid, only ``y`` moving: the total mass);
* ``ξ = 1 - Λ/Λ_L``, the impact mitigation factor;
* for a touchdown at speed ``v`` with the pose held in flight (``q' = (-v, 0, ...)``):
  the impulse ``P = Λ·v``, the energy lost ``Λ·v²/2`` and the jump of the angle rates
  ``Δq' = H⁻¹ Jᵀ P``, whose joint speeds are the joint-speed jumps ``Δw``.

Every function works on CasADi expressions, so that the jump program can hold the
impact as a smooth function of its takeoff state (``task.landing = "constrain"``).
"""

from __future__ import annotations

import casadi as ca

from actuopt.model.gearbox import input_gear_torque
from actuopt.model.leg import PARAMETERS, parameter

_FUNCTIONS: dict[tuple, ca.Function] = {}


def impact_terms(model, angles, mp):
    """``(Λ, Λ_L, rate jump per m/s, joint-speed jump per m/s)`` at pose ``angles``
    (model parameters ``mp``): the jumps are per unit touchdown speed, positive
    upward impulse (they scale linearly with the speed)."""
    n = model.dof
    q = ca.vertcat(0, angles)
    H = model.full_dynamics(q, ca.DM.zeros(n + 1), mp)[0]
    unit = ca.DM.zeros(n + 1)
    unit[0] = 1
    column = ca.solve(H, unit)  # H^-1 J^T
    effective = 1 / column[0]
    locked = H[0, 0]
    rate_jump = column[1:] * effective  # Δq' per m/s of touchdown speed
    speed_jump = model.joint_speed(ca.vertcat(angles, rate_jump))
    return effective, locked, rate_jump, speed_jump


def impact_function(model) -> ca.Function:
    """:func:`impact_terms` as a function ``(angles, mp) -> (Λ, Λ_L, Δq'/v, Δw/v)``."""
    key = (model.dof, model.convention)
    if key not in _FUNCTIONS:
        angles = ca.SX.sym("angles", model.dof)
        mp = ca.SX.sym("mp", model.full_dynamics.size1_in(2))
        _FUNCTIONS[key] = ca.Function("impact", [angles, mp],
                                      list(impact_terms(model, angles, mp)))
    return _FUNCTIONS[key]


def rigid_impact(model, angles, speed: float, mp) -> dict:
    """The rigid impact's numbers at pose ``angles`` and touchdown speed ``speed`` [m/s]."""
    effective, locked, rate_jump, speed_jump = (
        ca.DM(v).full().ravel() for v in impact_function(model)(angles, mp))
    effective, locked = float(effective[0]), float(locked[0])
    return {"effective_mass": effective, "locked_mass": locked,
            "mitigation": 1 - effective / locked, "impulse": effective * speed,
            "energy_lost": effective * speed**2 / 2, "rate_jump": rate_jump * speed,
            "joint_speed_jump": speed_jump * speed}


def katz_input_torque(rotor_inertia, gears, joint_speed_jump, omega, motor_torque=0.0):
    """Katz's estimate of the peak input-gear torque of a stiff pad [N·m, motor side]:
    the rotor's speed ``g·Δw`` stopped within ``1/ω``, ``Jr·g·|Δw|·ω`` (plus the motor's
    own torque). ``joint_speed_jump`` and ``gears``: one value per joint."""
    return [rotor_inertia * g * abs(w) * omega + abs(motor_torque)
            for g, w in zip(gears, joint_speed_jump)]


def katz_slacks(model, angles, speed, mp, rotor_inertia, gears, omega_of, failure):
    """Slacks (>= 0 when the gearbox survives) of Katz's estimate against the failure
    torque per joint, smooth in the pose and the speed (both signs of the jump)."""
    effective, _, _, speed_jump = impact_function(model)(angles, mp)
    omega = omega_of(effective)
    slacks = []
    for j, gear in enumerate(gears):
        torque = rotor_inertia * gear * speed_jump[j] * speed * omega
        slacks += [failure[j] - torque, failure[j] + torque]
    return ca.vertcat(*slacks)


def pad_dynamics(model) -> ca.Function:
    """The leg on a compliant foot pad, motors passive: ``(z, mp, k, c) -> (z', ground
    force, input-gear torques)`` for ``z = (q, q')`` in full coordinates. The pad pushes
    only while compressed (``y < 0``): ``F = max(0, -k·y - c·y')``."""
    n = model.dof
    z = ca.SX.sym("z", 2 * (n + 1))
    mp = ca.SX.sym("mp", len(PARAMETERS))
    k, c = ca.SX.sym("k"), ca.SX.sym("c")
    q, qd = z[: n + 1], z[n + 1:]
    H, h = model.full_dynamics(q, qd, mp)
    force = ca.if_else(q[0] < 0, ca.fmax(0, -k * q[0] - c * qd[0]), 0)
    motor = ca.DM.zeros(n)  # passive
    generalized = ca.vertcat(force, model.actuation(motor))
    qdd = ca.solve(H, generalized - h)
    joint_accel = model.joint_speed(ca.vertcat(q[1:], qdd[1:]))  # linear in the rates
    gears = [parameter(mp, "hip_ratio"), parameter(mp, "knee_ratio")][:n]
    rotor = parameter(mp, "rotor_inertia")
    torque = ca.vertcat(*[input_gear_torque(motor[j], gears[j], rotor, joint_accel[j])
                          for j in range(n)])
    return ca.Function("pad", [z, mp, k, c], [ca.vertcat(qd, qdd), force, torque])


