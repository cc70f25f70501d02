"""A free body in the sagittal plane on one leg (a monoped) or two (the hind and front
legs of the sagittal half-robot): kinematics, Lagrangian dynamics and each foot's
contact Jacobian, derived once symbolically.

Coordinates ``q = (x, z, pitch, then the thigh and shank angle of each leg)``. ``(x, z)``
is the body's centre of mass, the centre of its box outline; x points forward, z up,
and the pitch turns the body nose up. A leg's angles are the rail's
(``model/leg.py``: thigh and shank from the horizontal, downwards) measured in the body
frame from its backward axis, so that the knee points back as on the Mini Cheetah and
at zero pitch the leg is the rail's leg mirrored. The thigh's direction in the world is
``-(cos(pitch + th1), sin(pitch + th1))``; the hip sits at ``(hip_x, hip_z)`` in the
body frame.

The actuators are the rail's physical convention: the hip torque acts between body and
thigh, the knee torque between thigh and shank (``Q_th1 = tau1 - tau2``, ``Q_th2 =
tau2``, no generalized force on the body's coordinates: its reaction is in the
equations through the relative angles), each rotor adds ``0.5 Jr (g w)**2`` with ``w``
its joint speed. As on the rail the rotor's coupling to the rotation of the frame that
carries it is left out, so the model is the rail's once the body's x and pitch are held.

The mass matrix is ``sum m J_v' J_v + I J_w' J_w`` over the bodies plus the rotors, the
bias ``h = dM/dt qd - dT/dq + dV/dq`` in Kane's form (``sum m J_v' (dJ_v/dt qd) + dV/dq``:
the same equations of Lagrange, with fewer terms to expand). Every expression is a
polynomial in the sines and cosines of the pitch and of the links' angles in the world
(``pitch + th``), the rates and the parameters; the CasADi expressions are built in the
compact form of ``model/leg.py`` (parameter-only coefficients times monomials).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca

from actuopt.model.leg import GRAVITY, _Converter

BODY_PARAMETERS = ("body_mass", "body_pitch_inertia", "body_length", "body_height")
LEG_PARAMETERS = ("hip_x", "hip_z", "thigh_length", "shank_length", "thigh_mass",
                  "thigh_com", "thigh_inertia", "shank_mass", "shank_com", "shank_inertia",
                  "rotor_inertia", "hip_ratio", "knee_ratio")
BODY_COORDINATES = ("x", "z", "pitch")


def planar_parameters(legs: int) -> tuple[str, ...]:
    """The order of the parameter vector of the model with ``legs`` legs: the body's,
    then each leg's (``hip_x_0``, ..., ``knee_ratio_1``)."""
    return BODY_PARAMETERS + tuple(f"{name}_{i}" for i in range(legs) for name in LEG_PARAMETERS)


@dataclass(frozen=True)
class PlanarModel:
    """CasADi functions of the floating base with ``legs`` legs (``n = 3 + 2 legs``
    coordinates, ``2 legs`` joints: hip and knee of leg 0, then of leg 1)."""

    legs: int
    mass_matrix: ca.Function  # (q, mp) -> M (n x n), the rotors included
    bias: ca.Function  # (q, qd, mp) -> h (n): Coriolis, centrifugal and gravity terms
    actuation: ca.Function  # (u) -> B u, generalized forces of the joint torques
    joint_speed: ca.Function  # (qd) -> joint speeds (joint side)
    foot_jacobian: ca.Function  # (q, mp) -> (2 legs) x n: the x and z rows of each foot
    foot_bias: ca.Function  # (q, qd, mp) -> dJ/dt qd (2 legs): the feet's acceleration at qdd = 0
    points: ca.Function  # (q, mp) -> 2 x (3 legs + 4): hip, knee, foot of each leg, body corners
    com: ca.Function  # (q, qd, mp) -> (x, z, vx, vz) of the centre of mass
    momentum: ca.Function  # (q, qd, mp) -> (px, pz, L about the CoM, pitch inertia about the CoM)
    energy: ca.Function  # (q, qd, mp) -> kinetic (rotors included) plus potential energy

    @property
    def n_coordinates(self) -> int:
        return 3 + 2 * self.legs

    @property
    def n_joints(self) -> int:
        return 2 * self.legs

    @property
    def convention(self) -> str:
        return "physical"


@functools.lru_cache(maxsize=None)
def build_planar_model(legs: int) -> PlanarModel:
    """The floating base with ``legs`` legs (1 or 2): derived once, then read from the
    disk cache (``model/cache.py``)."""
    from actuopt.model.cache import load_model, save_model

    if legs not in (1, 2):
        raise ValueError(f"legs must be 1 or 2, got {legs}")
    identity = {"legs": legs}
    model = load_model(PlanarModel, legs, "physical", kind="planar", identity=identity)
    if model is None:
        model = derive_planar_model(legs)
        save_model(model, legs, "physical", kind="planar")
    return model


class _Symbols:
    """The derivation's symbols: coordinates, rates, parameters and the trigonometric
    atoms, with each atom's derivative along each coordinate."""

    def __init__(self, legs: int):
        import sympy as sp

        self.legs, self.n = legs, 3 + 2 * legs
        self.names = planar_parameters(legs)
        self.par = dict(zip(self.names, sp.symbols(self.names, real=True)))
        self.q = sp.symbols(f"q0:{self.n}", real=True)
        self.qd = sp.symbols(f"qd0:{self.n}", real=True)
        self.sin_pitch, self.cos_pitch = sp.symbols("s_pitch c_pitch", real=True)
        # The sine and cosine of each link's angle in the world, pitch + th.
        self.link_sin = [sp.symbols(f"s_{i}_0:2", real=True) for i in range(legs)]
        self.link_cos = [sp.symbols(f"c_{i}_0:2", real=True) for i in range(legs)]
        self.slopes = {self.sin_pitch: {2: self.cos_pitch}, self.cos_pitch: {2: -self.sin_pitch}}
        for i in range(legs):
            for j in range(2):
                k = 3 + 2 * i + j
                s, c = self.link_sin[i][j], self.link_cos[i][j]
                self.slopes[s] = {2: c, k: c}
                self.slopes[c] = {2: -s, k: -s}

    def leg(self, i: int, name: str):
        return self.par[f"{name}_{i}"]

    def diff(self, expr, k: int):
        """d expr / d q_k, the atoms' chain rule included."""
        import sympy as sp

        out = sp.diff(expr, self.q[k])
        for atom, slope in self.slopes.items():
            if k in slope:
                out += sp.diff(expr, atom) * slope[k]
        return out

    def jacobian(self, point) -> list[list]:
        return [[self.diff(component, k) for k in range(self.n)] for component in point]

    def velocity_product(self, jacobian) -> list:
        """dJ/dt qd of a point: its acceleration with every qdd zero."""
        import sympy as sp

        out = []
        for row in jacobian:
            rate = sum(entry * self.qd[k] for k, entry in enumerate(row))
            out.append(sp.expand(sum(self.diff(rate, k) * self.qd[k] for k in range(self.n))))
        return out


def _kinematics(s: _Symbols) -> dict:
    """Points of the body and legs (world frame), and each link's angular-rate index."""
    x, z = s.q[0], s.q[1]

    def rotate(vx, vz):
        return (x + s.cos_pitch * vx - s.sin_pitch * vz, z + s.sin_pitch * vx + s.cos_pitch * vz)

    legs = []
    for i in range(s.legs):
        hip = rotate(s.leg(i, "hip_x"), s.leg(i, "hip_z"))
        thigh = (-s.link_cos[i][0], -s.link_sin[i][0])
        shank = (-s.link_cos[i][1], -s.link_sin[i][1])

        def along(origin, direction, length):
            return tuple(o + length * d for o, d in zip(origin, direction))

        knee = along(hip, thigh, s.leg(i, "thigh_length"))
        legs.append({"hip": hip, "knee": knee,
                     "foot": along(knee, shank, s.leg(i, "shank_length")),
                     "thigh_com": along(hip, thigh, s.leg(i, "thigh_com")),
                     "shank_com": along(knee, shank, s.leg(i, "shank_com"))})
    half_l, half_h = s.par["body_length"] / 2, s.par["body_height"] / 2
    corners = [rotate(sx * half_l, sz * half_h) for sx, sz in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    return {"legs": legs, "corners": corners, "body": (x, z)}


def _masses(s: _Symbols, kin: dict) -> list:
    """(mass, point, angular-rate row, inertia) of every body."""
    n = s.n

    def unit(*indices):
        v = [0] * n
        for k in indices:
            v[k] = 1
        return v

    bodies = [(s.par["body_mass"], kin["body"], unit(2), s.par["body_pitch_inertia"])]
    for i, leg in enumerate(kin["legs"]):
        bodies.append((s.leg(i, "thigh_mass"), leg["thigh_com"], unit(2, 3 + 2 * i),
                       s.leg(i, "thigh_inertia")))
        bodies.append((s.leg(i, "shank_mass"), leg["shank_com"], unit(2, 4 + 2 * i),
                       s.leg(i, "shank_inertia")))
    return bodies


def _rotor_rows(s: _Symbols) -> list:
    """(rotor inertia, row of the rotor's spin g*w in the rates) of every rotor."""
    rows = []
    for i in range(s.legs):
        hip, knee = 3 + 2 * i, 4 + 2 * i
        g1, g2, jr = s.leg(i, "hip_ratio"), s.leg(i, "knee_ratio"), s.leg(i, "rotor_inertia")
        hip_row, knee_row = [0] * s.n, [0] * s.n
        hip_row[hip] = g1
        knee_row[knee], knee_row[hip] = g2, -g2
        rows += [(jr, hip_row), (jr, knee_row)]
    return rows


def _dynamics(s: _Symbols, kin: dict):
    """Mass matrix, bias, energy, CoM and momentum (SymPy)."""
    import sympy as sp

    n, qd = s.n, sp.Matrix(s.qd)
    mass = sp.zeros(n, n)
    bias = sp.zeros(n, 1)
    total = sum(m for m, *_ in _masses(s, kin))
    com = [sum(m * r[c] for m, r, *_ in _masses(s, kin)) / total for c in (0, 1)]
    potential = GRAVITY * sum(m * r[1] for m, r, *_ in _masses(s, kin))
    for m, point, spin, inertia in _masses(s, kin):
        jac = sp.Matrix(s.jacobian(point))
        mass += m * jac.T * jac + inertia * sp.Matrix(spin) * sp.Matrix(spin).T
        bias += m * jac.T * sp.Matrix(s.velocity_product(jac.tolist()))
    for jr, row in _rotor_rows(s):
        mass += jr * sp.Matrix(row) * sp.Matrix(row).T
    bias += sp.Matrix([s.diff(potential, k) for k in range(n)])
    mass = mass.applyfunc(sp.expand)
    kinetic = sp.expand((qd.T * mass * qd)[0] / 2)
    com_vel = [sum(s.diff(c, k) * s.qd[k] for k in range(n)) for c in com]
    return mass, bias, kinetic + potential, com, com_vel, _momentum(s, kin, com, com_vel)


def _momentum(s: _Symbols, kin: dict, com, com_vel) -> list:
    """Linear momentum, angular momentum of the bodies about the CoM, and their pitch
    inertia about the CoM with the joints held (the rotors spin with their joints only)."""
    total = sum(m for m, *_ in _masses(s, kin))
    angular, inertia_about = 0, 0
    for m, point, spin, inertia in _masses(s, kin):
        dx, dz = point[0] - com[0], point[1] - com[1]
        vx, vz = (sum(s.diff(point[c], k) * s.qd[k] for k in range(s.n)) for c in (0, 1))
        rate = sum(w * r for w, r in zip(spin, s.qd))
        angular += m * (dx * (vz - com_vel[1]) - dz * (vx - com_vel[0])) + inertia * rate
        inertia_about += m * (dx**2 + dz**2) + inertia
    return [total * com_vel[0], total * com_vel[1], angular, inertia_about]


def derive_planar_model(legs: int) -> PlanarModel:
    """Derive the floating base's equations of motion (SymPy, then CasADi)."""
    import sympy as sp

    s = _Symbols(legs)
    kin = _kinematics(s)
    mass, bias, energy, com, com_vel, momentum = _dynamics(s, kin)
    q, qd = ca.SX.sym("q", s.n), ca.SX.sym("qd", s.n)
    p = ca.SX.sym("p", len(s.names))
    symbols = dict(zip(s.par.values(), ca.vertsplit(p)))
    symbols.update(zip(s.q, ca.vertsplit(q)))
    symbols.update(zip(s.qd, ca.vertsplit(qd)))
    symbols[s.sin_pitch], symbols[s.cos_pitch] = ca.sin(q[2]), ca.cos(q[2])
    for i in range(legs):
        for j in range(2):
            angle = q[2] + q[3 + 2 * i + j]
            symbols[s.link_sin[i][j]], symbols[s.link_cos[i][j]] = ca.sin(angle), ca.cos(angle)
    atoms = [s.sin_pitch, s.cos_pitch] + [a for i in range(legs) for a in
                                           (*s.link_sin[i], *s.link_cos[i])]
    to_ca = _Converter(symbols, atoms + list(s.qd) + [s.q[0], s.q[1]])

    feet = [leg["foot"] for leg in kin["legs"]]
    foot_jac = [row for foot in feet for row in s.jacobian(foot)]
    foot_bias = s.velocity_product(foot_jac)
    points = [p_ for leg in kin["legs"] for p_ in (leg["hip"], leg["knee"], leg["foot"])]
    points += kin["corners"]
    u = ca.SX.sym("u", 2 * legs)
    actuation, speeds = ca.SX.zeros(s.n), []
    for i in range(legs):
        hip, knee = 3 + 2 * i, 4 + 2 * i
        actuation[hip] = u[2 * i] - u[2 * i + 1]
        actuation[knee] = u[2 * i + 1]
        speeds += [qd[hip], qd[knee] - qd[hip]]

    def column(values):
        return to_ca.matrix(sp.Matrix(values))

    f = ca.Function
    return PlanarModel(
        legs=legs,
        mass_matrix=f("mass_matrix", [q, p], [to_ca.matrix(mass)]),
        bias=f("bias", [q, qd, p], [column(list(bias))]),
        actuation=f("actuation", [u], [actuation]),
        joint_speed=f("joint_speed", [qd], [ca.vertcat(*speeds)]),
        foot_jacobian=f("foot_jacobian", [q, p], [to_ca.matrix(sp.Matrix(foot_jac))]),
        foot_bias=f("foot_bias", [q, qd, p], [column(foot_bias)]),
        points=f("points", [q, p], [to_ca.matrix(sp.Matrix(points).T)]),
        com=f("com", [q, qd, p], [column([*com, *com_vel])]),
        momentum=f("momentum", [q, qd, p], [column(momentum)]),
        energy=f("energy", [q, qd, p], [to_ca(energy)]),
    )


def contact_rows(legs: int, feet, frictionless: bool) -> list[int]:
    """Rows of ``foot_jacobian`` that the sticking ``feet`` constrain: x and z of each,
    or z alone on a frictionless ground."""
    return [2 * i + c for i in feet for c in ((1,) if frictionless else (0, 1))]


def constrained_dynamics(model: PlanarModel, q, qd, u, mp, feet, frictionless: bool,
                         free) -> tuple:
    """Accelerations and contact forces with ``feet`` sticking (their ``contact_rows``) and
    only the ``free`` coordinates moving (the others held): the solution of

        [M_ff  -J_f'] [a_f]   [B u - h]_f
        [J_f     0  ] [ f ] = [-dJ/dt qd]

    CasADi expressions; ``a`` is returned in all coordinates (zero where held), ``f``
    stacks the feet's (Fx, Fz), or Fz alone, in the order of ``feet``."""
    n = model.n_coordinates
    free = list(free)
    rows = contact_rows(model.legs, feet, frictionless)
    mass = model.mass_matrix(q, mp)[free, free]
    rhs = (model.actuation(u) - model.bias(q, qd, mp))[free]
    if rows:
        jac = model.foot_jacobian(q, mp)[rows, free]
        drift = model.foot_bias(q, qd, mp)[rows]
        zeros = ca.MX.zeros(len(rows), len(rows)) if isinstance(q, ca.MX) else ca.SX.zeros(
            len(rows), len(rows))
        system = ca.vertcat(ca.horzcat(mass, -jac.T), ca.horzcat(jac, zeros))
        solution = ca.solve(system, ca.vertcat(rhs, -drift))
    else:
        solution = ca.solve(mass, rhs)
    accel = (ca.MX if isinstance(q, ca.MX) else ca.SX).zeros(n)
    for j, k in enumerate(free):
        accel[k] = solution[j]
    return accel, solution[len(free):]
