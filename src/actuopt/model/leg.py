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

The Lagrangian is written and differentiated in SymPy, and every result is brought into
its compact form before it becomes a CasADi expression: a sum of terms, each a
coefficient that depends on the physical parameters only times a monomial in the sines
and cosines of the angles and the rates. The programs differentiate these expressions
twice at every mesh node, and the coefficients are shared by all nodes; the same
derivation through CasADi's own differentiation gave expressions several times longer
(a backward-Euler node's Lagrangian Hessian took 1809 operations instead of a few
hundred). All physical numbers are CasADi parameters, so one model serves every design.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca

if TYPE_CHECKING:
    import sympy as sp

# SymPy is imported where the model is derived (a second per model), not at import: a
# model read from the disk cache (model/cache.py) needs no SymPy.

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


def parameter(model_parameters, name: str):
    """Entry ``name`` of a model parameter vector (``PARAMETERS`` order)."""
    return model_parameters[PARAMETERS.index(name)]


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
    joint_speed: ca.Function  # (x) -> joint speeds (joint side; the motor spins g times faster)
    com: ca.Function  # (x, p) -> (x_com, z_com, vx_com, vz_com)
    heights: ca.Function  # (angles, p) -> (knee height, hip height) above the foot
    points: ca.Function  # (angles, y, p) -> 2x3 matrix of hip, knee, foot positions
    energy: ca.Function  # (q, qd, p) -> total mechanical energy, rotors included, full coords
    full_dynamics: ca.Function  # (q, qd, p) -> (M, h) in full coordinates (y first)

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
        return rotor_inertia * spin**2 / 2
    thigh_rate, shank_rate = rates
    if convention == "seed":
        knee_spin = (knee_ratio + 1) * shank_rate
        hip_spin = (hip_ratio + 1) * thigh_rate + shank_rate
    else:
        hip_spin = hip_ratio * thigh_rate
        knee_spin = knee_ratio * (shank_rate - thigh_rate)
    return rotor_inertia * (hip_spin**2 + knee_spin**2) / 2


class _Converter:
    """SymPy expressions -> CasADi SX, in compact (coefficient x monomial) form."""

    def __init__(self, symbols: dict, atoms: list):
        self.symbols = symbols  # sympy symbol -> SX
        self.atoms = atoms  # state-dependent sympy atoms: sin/cos of angles, rates, y

    def plain(self, expr):
        """Direct translation of the expression tree."""
        import sympy as sp

        if expr.is_Symbol:
            return self.symbols[expr]
        if expr.is_number:  # any constant, pi included
            return float(expr)
        args = [self.plain(a) for a in expr.args]
        if expr.is_Add:
            return sum(args[1:], args[0])
        if expr.is_Mul:
            out = args[0]
            for a in args[1:]:
                out = out * a
            return out
        if expr.is_Pow:
            return args[0] ** args[1]
        if expr.func is sp.sin:
            return ca.sin(args[0])
        if expr.func is sp.cos:
            return ca.cos(args[0])
        raise TypeError(f"cannot translate {expr.func} to CasADi")

    def __call__(self, expr):
        """Compact translation: the parameter-only coefficients are separate factors,
        so every node's expressions share them."""
        import sympy as sp

        expr = sp.expand(sp.expand_trig(expr))
        if expr == 0:
            return ca.SX(0)
        poly = sp.Poly(expr, *self.atoms)
        total = ca.SX(0)
        for powers, coefficient in poly.terms():
            term = self.plain(sp.factor(coefficient))
            for atom, power in zip(self.atoms, powers):
                if power:
                    term = term * self.plain(atom) ** power
            total = total + term
        return total

    def matrix(self, matrix):
        rows, cols = matrix.shape
        return ca.vertcat(*[ca.horzcat(*[self(matrix[i, j]) for j in range(cols)])
                            for i in range(rows)])


@dataclass
class _SymbolicLeg:
    """The leg's geometry, energies and Euler-Lagrange terms in SymPy (full coordinates:
    the foot height first, then the angles)."""

    parameters: tuple
    angles: tuple
    rates: tuple
    foot_height: sp.Symbol
    foot_rate: sp.Symbol
    hip: sp.Matrix
    knee: sp.Matrix
    foot: sp.Matrix
    kinetic: sp.Expr
    potential: sp.Expr
    mass: sp.Matrix
    bias: sp.Matrix
    com_pos: sp.Matrix
    com_vel: sp.Matrix


def _derive(dof: int, convention: str) -> _SymbolicLeg:
    """The Lagrangian of the leg with ``dof`` actuated joints, and its equations of motion."""
    import sympy as sp

    p_sym = sp.symbols(PARAMETERS, real=True)
    par = dict(zip(PARAMETERS, p_sym))
    l1, l2 = par["thigh_length"], par["shank_length"]
    angles = sp.symbols(f"angle0:{dof}", real=True)
    rates = sp.symbols(f"rate0:{dof}", real=True)
    foot_height, foot_rate = sp.symbols("y y_rate", real=True)
    q = sp.Matrix([foot_height, *angles])
    qd = sp.Matrix([foot_rate, *rates])

    th1 = angles[0]
    th2 = angles[1] if dof == 2 else sp.pi - angles[0]
    thigh_dir = sp.Matrix([sp.cos(th1), -sp.sin(th1)])
    shank_dir = sp.Matrix([sp.cos(th2), -sp.sin(th2)])
    hip = sp.Matrix([0, foot_height + l1 * sp.sin(th1) + l2 * sp.sin(th2)])
    knee = hip + l1 * thigh_dir
    foot = knee + l2 * shank_dir
    thigh_com = hip + par["thigh_com"] * thigh_dir
    shank_com = knee + par["shank_com"] * shank_dir

    def time_derivative(expr):
        return expr.jacobian(q) * qd

    thigh_rate = rates[0]
    shank_rate = rates[1] if dof == 2 else -rates[0]
    masses = (par["body_mass"], par["thigh_mass"], par["shank_mass"])
    bodies = (hip, thigh_com, shank_com)
    kinetic = sum(m * time_derivative(r).dot(time_derivative(r)) / 2
                  for m, r in zip(masses, bodies))
    kinetic += par["thigh_inertia"] * thigh_rate**2 / 2 + par["shank_inertia"] * shank_rate**2 / 2
    kinetic += _rotor_energy(dof, convention, [thigh_rate] if dof == 1 else [thigh_rate, shank_rate],
                             par["rotor_inertia"], par["hip_ratio"], par["knee_ratio"])
    potential = GRAVITY * sum(m * r[1] for m, r in zip(masses, bodies))

    # Euler-Lagrange: M(q) q'' + h(q, q') = Q, with h = d(M q')/dq q' - dT/dq + dV/dq.
    kinetic = sp.expand(kinetic)
    mass = sp.hessian(kinetic, qd)
    bias_full = (time_derivative(mass * qd) - sp.Matrix([kinetic]).jacobian(q).T
                 + sp.Matrix([potential]).jacobian(q).T)
    total_mass = sum(masses)
    com_pos = sum((m * r for m, r in zip(masses, bodies)), sp.zeros(2, 1)) / total_mass
    return _SymbolicLeg(p_sym, angles, rates, foot_height, foot_rate, hip, knee, foot,
                        kinetic, potential, mass, bias_full, com_pos, time_derivative(com_pos))


def _actuation(u, x_rates, dof: int, convention: str):
    """Generalized forces on the angles from the joint torques, and the joint speeds the
    motors see. In the physical convention the knee torque acts between thigh and
    shank, so it reacts on the thigh (Q_th1 = tau1 - tau2)."""
    if dof == 2 and convention == "physical":
        return ca.vertcat(u[0] - u[1], u[1]), ca.vertcat(x_rates[0], x_rates[1] - x_rates[0])
    return u, x_rates


def build_leg_model(dof: int, convention: str) -> LegModel:
    """The equations of motion of the leg with ``dof`` actuated joints: derived once, then
    read from the disk cache (``model/cache.py``)."""
    from actuopt.model.cache import load_model, save_model

    if dof not in (1, 2):
        raise ValueError(f"dof must be 1 or 2, got {dof}")
    if convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {CONVENTIONS}, got {convention!r}")
    model = load_model(LegModel, dof, convention)
    if model is None:
        model = derive_leg_model(dof, convention)
        save_model(model)
    return model


def derive_leg_model(dof: int, convention: str) -> LegModel:
    """Derive the equations of motion (SymPy, then CasADi)."""
    import sympy as sp

    leg = _derive(dof, convention)
    p_sym, angles, rates = leg.parameters, leg.angles, leg.rates
    foot_height, foot_rate = leg.foot_height, leg.foot_rate
    hip, knee, foot = leg.hip, leg.knee, leg.foot
    kinetic, potential, mass, bias_full = leg.kinetic, leg.potential, leg.mass, leg.bias
    com_pos, com_vel = leg.com_pos, leg.com_vel

    # CasADi symbols and the translation.
    p = ca.SX.sym("p", len(PARAMETERS))
    x_angles, x_rates = ca.SX.sym("angles", dof), ca.SX.sym("rates", dof)
    y, y_rate = ca.SX.sym("y"), ca.SX.sym("y_rate")
    symbols = dict(zip(p_sym, ca.vertsplit(p)))
    symbols.update(zip(angles, ca.vertsplit(x_angles)))
    symbols.update(zip(rates, ca.vertsplit(x_rates)))
    symbols.update({foot_height: y, foot_rate: y_rate})
    atoms = [f(a) for a in angles for f in (sp.sin, sp.cos)] + list(rates) + [foot_height, foot_rate]
    to_ca = _Converter(symbols, atoms)

    stance_values = {foot_height: 0, foot_rate: 0}
    stance_mass = to_ca.matrix(mass.subs(stance_values))
    stance_bias = to_ca.matrix(bias_full.subs(stance_values))
    mass_aa, mass_ya = stance_mass[1:, 1:], stance_mass[0, 1:]
    bias_a, bias_y = stance_bias[1:], stance_bias[0]

    u = ca.SX.sym("u", dof)
    actuation, joint_speed = _actuation(u, x_rates, dof, convention)
    # Stance: y = y' = y'' = 0.
    accel = ca.solve(mass_aa, actuation - bias_a)
    ground_force = ca.mtimes(mass_ya, accel) + bias_y

    x = ca.vertcat(x_angles, x_rates)
    q_ca, qd_ca = ca.vertcat(y, x_angles), ca.vertcat(y_rate, x_rates)
    com_stance = to_ca.matrix(sp.Matrix([*com_pos, *com_vel]).subs(stance_values))
    heights = to_ca.matrix(sp.Matrix([knee[1], hip[1]]).subs(foot_height, 0))
    points = to_ca.matrix(sp.Matrix.hstack(hip, knee, foot))

    f = ca.Function
    return LegModel(
        dof=dof,
        convention=convention,
        acceleration=f("acceleration", [x, u, p], [accel]),
        ground_force=f("ground_force", [x, u, p], [ground_force]),
        stance=f("stance", [x, u, p], [accel, ground_force]),
        mass_matrix=f("mass_matrix", [x_angles, p], [mass_aa, mass_ya]),
        bias=f("bias", [x, p], [bias_a, bias_y]),
        actuation=f("actuation", [u], [actuation]),
        joint_speed=f("joint_speed", [x], [joint_speed]),
        com=f("com", [x, p], [com_stance]),
        heights=f("heights", [x_angles, p], [heights]),
        points=f("points", [x_angles, y, p], [points]),
        energy=f("energy", [q_ca, qd_ca, p], [to_ca(kinetic + potential)]),
        full_dynamics=f("full_dynamics", [q_ca, qd_ca, p], [to_ca.matrix(mass), to_ca.matrix(bias_full)]),
    )
