"""Planar jumping leg: kinematics and Lagrangian dynamics, derived once symbolically.

Geometry (both conventions, as in the paper's code): the hip rides a vertical rail at
x = 0; angles are measured from the horizontal, the thigh (hip -> knee) at ``th1``
and the shank (knee -> foot) at ``th2``. Generalized coordinates are ``(y, th1, th2)``
(2DoF) or ``(y, th)`` (1DoF, where ``th2 = pi - th1``), with ``y`` the foot height,
so that the foot-on-ground constraint is simply ``y = 0`` and the ground reaction
force ``F`` is the generalized force on ``y``. The foot slides freely sideways.

Conventions differ only in how the actuators enter:

* ``physical``: hip torque acts between body and thigh, knee torque between thigh and
  shank; joint speeds are relative (``w2 = th2' - th1'``); each rotor spins at ``g*w``.
* ``seed``: the paper code's formulation: torques act on the absolute angles, joint
  speeds are absolute angle rates and the rotor energy is
  ``0.5*Jr*((g2+1)*th2')**2 + 0.5*Jr*((g1+1)*th1' + th2')**2`` (1DoF: ``0.5*Jr*((g+1)*th')**2``).

All physical numbers are CasADi parameters, so one model serves every design.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

GRAVITY = 9.81  # m/s^2, as in the paper

# Order of the parameter vector ``p`` taken by every model function.
PARAMETERS = (
    "thigh_length",
    "shank_length",
    "thigh_mass",
    "thigh_com",
    "thigh_inertia",
    "shank_mass",
    "shank_com",
    "shank_inertia",
    "body_mass",
    "rotor_inertia",
    "hip_ratio",
    "knee_ratio",
)
CONVENTIONS = ("physical", "seed")


@dataclass(frozen=True)
class LegModel:
    """CasADi functions of a leg in stance (foot on the ground, ``y = y' = 0``).

    The stance state is ``x = (angles, angle rates)``; ``u`` holds the joint torques.
    """

    dof: int
    convention: str
    acceleration: ca.Function  # (x, u, p) -> angle accelerations
    ground_force: ca.Function  # (x, u, p) -> vertical ground reaction force
    stance: ca.Function  # (x, u, p) -> (accelerations, ground force), sharing their work
    mass_matrix: ca.Function  # (angles, p) -> (M_aa, M_ya): angle block and foot-height row
    bias: ca.Function  # (x, p) -> (h_a, h_y): Coriolis + gravity terms
    actuation: ca.Function  # (u) -> generalized forces on the angles
    joint_speed: ca.Function  # (x) -> motor-side joint speeds (before the gearbox)
    com: ca.Function  # (x, p) -> (x_com, z_com, vx_com, vz_com)
    heights: ca.Function  # (angles, p) -> (knee height, hip height) above the foot
    points: ca.Function  # (angles, y, p) -> 2x3 matrix of hip, knee, foot positions
    energy: ca.Function  # (q, qd, p) -> total mechanical energy, rotors included, full coords
    full_dynamics: ca.Function  # (q, qd, p) -> (M, h) in full coordinates (y first)

    @property
    def n_angles(self) -> int:
        return self.dof

    @property
    def n_joints(self) -> int:
        return self.dof

    @property
    def n_state(self) -> int:
        return 2 * self.dof


def _rotor_energy(dof, convention, rates, rotor_inertia, hip_ratio, knee_ratio):
    if dof == 1:
        (rate,) = rates
        spin = (hip_ratio + 1) * rate if convention == "seed" else hip_ratio * rate
        return 0.5 * rotor_inertia * spin**2
    thigh_rate, shank_rate = rates
    if convention == "seed":
        knee_spin = (knee_ratio + 1) * shank_rate
        hip_spin = (hip_ratio + 1) * thigh_rate + shank_rate
    else:
        hip_spin = hip_ratio * thigh_rate
        knee_spin = knee_ratio * (shank_rate - thigh_rate)
    return 0.5 * rotor_inertia * (hip_spin**2 + knee_spin**2)


def build_leg_model(dof: int, convention: str) -> LegModel:
    """Derive the equations of motion of the leg with ``dof`` actuated joints."""
    if dof not in (1, 2):
        raise ValueError(f"dof must be 1 or 2, got {dof}")
    if convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {CONVENTIONS}, got {convention!r}")
    p = ca.SX.sym("p", len(PARAMETERS))
    par = {name: p[i] for i, name in enumerate(PARAMETERS)}
    l1, l2 = par["thigh_length"], par["shank_length"]

    angles = ca.SX.sym("angles", dof)
    rates = ca.SX.sym("rates", dof)
    foot_height = ca.SX.sym("y")
    foot_rate = ca.SX.sym("y_rate")
    q = ca.vertcat(foot_height, angles)
    qd = ca.vertcat(foot_rate, rates)

    th1 = angles[0]
    th2 = angles[1] if dof == 2 else ca.pi - angles[0]
    thigh_dir = ca.vertcat(ca.cos(th1), -ca.sin(th1))
    shank_dir = ca.vertcat(ca.cos(th2), -ca.sin(th2))
    hip = ca.vertcat(0, foot_height + l1 * ca.sin(th1) + l2 * ca.sin(th2))
    knee = hip + l1 * thigh_dir
    foot = knee + l2 * shank_dir
    thigh_com = hip + par["thigh_com"] * thigh_dir
    shank_com = knee + par["shank_com"] * shank_dir

    def velocity(point):
        return ca.jtimes(point, q, qd)

    thigh_rate = rates[0]
    shank_rate = rates[1] if dof == 2 else -rates[0]
    masses = (par["body_mass"], par["thigh_mass"], par["shank_mass"])
    bodies = (hip, thigh_com, shank_com)
    kinetic = sum(0.5 * m * ca.sumsqr(velocity(r)) for m, r in zip(masses, bodies))
    kinetic += 0.5 * par["thigh_inertia"] * thigh_rate**2
    kinetic += 0.5 * par["shank_inertia"] * shank_rate**2
    kinetic += _rotor_energy(
        dof,
        convention,
        [thigh_rate] if dof == 1 else [thigh_rate, shank_rate],
        par["rotor_inertia"],
        par["hip_ratio"],
        par["knee_ratio"],
    )
    potential = GRAVITY * sum(m * r[1] for m, r in zip(masses, bodies))

    # Euler-Lagrange: M(q) q'' + h(q, q') = Q, with h = d(M q')/dq q' - dT/dq + dV/dq.
    mass = ca.hessian(kinetic, qd)[0]
    bias_full = (
        ca.jtimes(ca.mtimes(mass, qd), q, qd)
        - ca.gradient(kinetic, q)
        + ca.gradient(potential, q)
    )

    # Actuation: generalized forces on the angles from the joint torques, and the joint
    # speeds the motors see. In the physical convention the knee torque acts between
    # thigh and shank, so it reacts on the thigh (Q_th1 = tau1 - tau2).
    u = ca.SX.sym("u", dof)
    if dof == 2 and convention == "physical":
        actuation = ca.vertcat(u[0] - u[1], u[1])
        joint_speed = ca.vertcat(rates[0], rates[1] - rates[0])
    else:
        actuation = u
        joint_speed = rates

    # Stance: y = y' = y'' = 0.
    foot_state, grounded = ca.vertcat(foot_height, foot_rate), ca.vertcat(0, 0)
    stance_mass = ca.substitute(mass, foot_state, grounded)
    stance_bias = ca.substitute(bias_full, foot_state, grounded)
    mass_aa = stance_mass[1:, 1:]
    mass_ya = stance_mass[0, 1:]
    bias_a = stance_bias[1:]
    bias_y = stance_bias[0]
    accel = ca.solve(mass_aa, actuation - bias_a)
    ground_force = ca.mtimes(mass_ya, accel) + bias_y

    x = ca.vertcat(angles, rates)
    total_mass = sum(masses)
    com_pos = sum(m * r for m, r in zip(masses, bodies)) / total_mass
    com_vel = ca.jtimes(com_pos, q, qd)
    com_stance = ca.substitute(ca.vertcat(com_pos, com_vel), foot_state, grounded)
    knee_height = ca.substitute(knee[1], foot_height, 0)
    hip_height = ca.substitute(hip[1], foot_height, 0)

    f = ca.Function
    return LegModel(
        dof=dof,
        convention=convention,
        acceleration=f("acceleration", [x, u, p], [accel]),
        ground_force=f("ground_force", [x, u, p], [ground_force]),
        stance=f("stance", [x, u, p], [accel, ground_force]),
        mass_matrix=f("mass_matrix", [angles, p], [mass_aa, mass_ya]),
        bias=f("bias", [x, p], [bias_a, bias_y]),
        actuation=f("actuation", [u], [actuation]),
        joint_speed=f("joint_speed", [x], [joint_speed]),
        com=f("com", [x, p], [com_stance]),
        heights=f("heights", [angles, p], [ca.vertcat(knee_height, hip_height)]),
        points=f("points", [angles, foot_height, p], [ca.horzcat(hip, knee, foot)]),
        energy=f("energy", [q, qd, p], [kinetic + potential]),
        full_dynamics=f("full_dynamics", [q, qd, p], [mass, bias_full]),
    )
