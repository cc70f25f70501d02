"""The jump of a leg (or two) on a free planar body, as an optimal control problem:
stance phases with sticking feet inside their friction cones, then a ballistic flight.

A :class:`PlanarTask` answers what :class:`actuopt.ocp.task.JumpTask` answers for the
rail (the parameter vector of a design, the structure of its program, the height
reached from a takeoff state) and adds what the floating base needs: the phases and
their contacts, the locked body coordinates, the body's outline, the friction cone, the
goal (height or distance) and the pitch at touchdown. Every number is a parameter.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from actuopt.config import Config
from actuopt.config.planar import LEG_NAMES, body_values, legs_per_planar_leg
from actuopt.config.ranges import joint_ratios
from actuopt.model import GRAVITY
from actuopt.model.planar import BODY_COORDINATES, PlanarModel, build_planar_model
from actuopt.motor import Motor, envelope_slack
from actuopt.ocp.planar.parameters import PlanarParameters, planar_task_parameters

SHARED_LEG_KEYS = ("thigh_length", "shank_length", "thigh_mass", "thigh_com", "thigh_inertia",
                   "shank_mass", "shank_com", "shank_inertia")
# The leg's numbers each planar leg carries `pair` times (a pair of real legs).
DOUBLED = ("thigh_mass", "thigh_inertia", "shank_mass", "shank_inertia", "rotor_inertia")


@functools.lru_cache(maxsize=None)
def planar_model(legs: int) -> PlanarModel:
    return build_planar_model(legs)


@dataclass(frozen=True)
class Phase:
    """A stance phase: the legs whose feet stick (``switching``: the phase after both
    feet, in which the program's sequence variable chooses the foot that stays)."""

    feet: tuple[int, ...]
    switching: bool = False


@dataclass(frozen=True)
class PlanarTask:
    """Structure of a planar jump; its numbers come from :meth:`parameters`."""

    config: Config
    planar = True
    knots = ()  # a constant ratio per joint: no ratio profile on this base
    minimizes_energy = False  # its goals are height and distance

    # ------------------------------------------------------------ structure
    @property
    def dof(self) -> int:
        return self.config.leg.dof

    @property
    def legs(self) -> int:
        return self.config.leg.legs

    def ratio_entries(self) -> tuple[tuple[str, ...], ...]:
        """The parameter entries each of the design's gear ratios sets (the hip's, then
        the knee's). The half-robot's front leg has ratio entries of its own: they are
        the design's too unless ``leg.front_ratios`` sets them."""
        if self.legs == 2 and self.config.leg.front_ratios is None:
            return (("hip_ratio", "front_hip_ratio"), ("knee_ratio", "front_knee_ratio"))
        return (("hip_ratio",), ("knee_ratio",))

    @property
    def convention(self) -> str:
        return "physical"

    @property
    def model(self) -> PlanarModel:
        return planar_model(self.legs)

    @property
    def motor(self) -> Motor:
        return self.config.motor.motor()

    @property
    def envelope(self) -> str:
        return self.config.motor.envelope

    @property
    def line_sides(self) -> tuple[str, ...]:
        return ("both",) * (2 * self.legs)

    @property
    def free_time(self) -> bool:
        return self.config.task.stance_time == "free"

    @property
    def lossless(self) -> bool:
        return True

    @property
    def power_limits(self) -> tuple[bool, bool]:
        return False, False

    @property
    def constrains_landing(self) -> bool:
        return False

    @property
    def prices_torque_rate(self) -> bool:
        return self.config.task.torque_smoothing > 0

    @property
    def frictionless(self) -> bool:
        """A frictionless ground: the feet slide, only their normal force acts."""
        return self.config.ground.friction == 0

    @property
    def locked(self) -> tuple[int, ...]:
        """Indices of the body coordinates held fixed."""
        return tuple(BODY_COORDINATES.index(name) for name in self.config.leg.lock_body)

    @property
    def free_coordinates(self) -> tuple[int, ...]:
        return tuple(k for k in range(self.model.n_coordinates) if k not in self.locked)

    @property
    def fixed_sequence(self) -> bool:
        return self.config.task.contact_sequence != "auto"

    def phases(self) -> tuple[Phase, ...]:
        """The stance phases: the monoped's one; two legs: both feet, then (unless the
        sequence lifts both at once) one foot, the program's choice or the configured."""
        sequence = self.config.task.contact_sequence
        if self.legs == 1:
            return (Phase((0,)),)
        if sequence != "auto" and len(sequence) == 1:
            return (Phase((0, 1)),)
        return (Phase((0, 1)), Phase((0, 1), switching=True))

    def configured_sequence(self) -> float:
        """The sequence variable of a configured two-phase sequence: 1 keeps the hind
        foot last, 0 the front foot (NaN: the program chooses)."""
        sequence = self.config.task.contact_sequence
        if sequence == "auto" or len(sequence) < 2:
            return float("nan")
        return 1.0 if LEG_NAMES[2][0] in sequence[1] else 0.0

    def phase_intervals(self) -> tuple[int, ...]:
        """Mesh intervals per phase: ``task.intervals`` for the first, half of it (at
        least 4) for a later one."""
        first = self.config.task.intervals
        return tuple(first if k == 0 else max(4, first // 2) for k in range(len(self.phases())))

    def structure(self) -> tuple:
        task, solver, leg = self.config.task, self.config.solver, self.config.leg
        return ("planar", self.legs, self.phases(), self.fixed_sequence, self.locked,
                self.frictionless, leg.front_ratios is not None,
                None if leg.knee_angle_limits_deg is None else tuple(leg.knee_angle_limits_deg),
                task.goal, task.travel, task.objective,
                self.envelope, self.free_time, task.countermovement, task.intervals,
                task.mesh_grading, self.prices_torque_rate, solver.max_iter, solver.tol,
                solver.warm_start, solver.warm_start_barrier)

    # ------------------------------------------------------------ numbers
    @property
    def parameter_names(self) -> tuple[str, ...]:
        return planar_task_parameters(self.legs)

    def unpack(self, p) -> PlanarParameters:
        return PlanarParameters(p, self.legs)

    def parameters(self, hip: float, knee: float | None = None) -> np.ndarray:
        """Parameter vector of the design with gear ratios ``hip`` and ``knee``."""
        hip, knee = joint_ratios(self.dof, hip, knee)
        leg, task, motor = self.config.leg, self.config.task, self.motor
        body = body_values(self.config)
        pair = legs_per_planar_leg(self.legs)
        inertial = leg.inertial_values(self.config.motor.actuator_mass())
        gained = inertial["body_mass"] - leg.body_mass  # per real leg, at its hip
        front = leg.front_ratios or (hip, knee)
        values = {
            **{k: getattr(leg, k) for k in SHARED_LEG_KEYS},
            **{k: inertial[k] for k in ("thigh_mass", "thigh_com", "thigh_inertia")},
            "rotor_inertia": motor.rotor_inertia,
            "body_mass": leg.body_mass + self.legs * pair * gained,
            "body_pitch_inertia": body["pitch_inertia"] + pair * gained * sum(
                x**2 + z**2 for x, z in body["hip_offsets"]),
            "body_length": body["length"], "body_height": body["height"],
            "hip_ratio": hip, "knee_ratio": knee,
            "front_hip_ratio": front[0], "front_knee_ratio": front[1], "pair": pair,
            **{k: getattr(motor, k) for k in ("saturation_torque", "free_speed",
                                              "line_intercept", "line_slope")},
            "thigh_min": np.radians(leg.thigh_angle_limits_deg[0]),
            "thigh_max": np.radians(leg.thigh_angle_limits_deg[1]),
            "shank_min": np.radians(leg.shank_angle_limits_deg[0]),
            "shank_max": np.radians(leg.shank_angle_limits_deg[1]),
            "start_thigh": np.radians(leg.initial_thigh_angle_deg),
            "start_shank": np.radians(leg.initial_shank_angle_deg),
            "stance_time": task.max_stance_time if self.free_time else task.stance_time,
            "min_stance_time": task.min_stance_time, "max_stance_time": task.max_stance_time,
            "time_penalty": task.time_penalty if self.free_time else 0.0,
            "torque_smoothing": task.torque_smoothing,
            "friction": self.config.ground.friction,
            "landing_pitch": np.radians(task.landing_pitch_deg),
            "sequence": self.configured_sequence(),
        }
        for i, (x, z) in enumerate(body["hip_offsets"]):
            values[f"hip_x_{i}"], values[f"hip_z_{i}"] = x, z
        values["sequence"] = 1.0 if np.isnan(values["sequence"]) else values["sequence"]
        return np.array([float(values[k]) for k in self.parameter_names])

    def model_parameters(self, p):
        """The model's parameter vector (``model.planar.planar_parameters``) from ``p``:
        each leg's masses, inertias and rotor ``pair`` times the leg's, its ratios the
        design's (or, for the front leg, ``leg.front_ratios``)."""
        par = self.unpack(p)
        out = [par["body_mass"], par["body_pitch_inertia"], par["body_length"],
               par["body_height"]]
        for i in range(self.legs):
            ratios = ((par["hip_ratio"], par["knee_ratio"]) if i == 0 else
                      (par["front_hip_ratio"], par["front_knee_ratio"]))
            out += [par[f"hip_x_{i}"], par[f"hip_z_{i}"]]
            out += [par[k] * (par["pair"] if k in DOUBLED else 1) for k in SHARED_LEG_KEYS]
            out += [par["rotor_inertia"] * par["pair"], *ratios]
        return ca.vertcat(*out) if isinstance(p, (ca.SX, ca.MX)) else np.array(out, float)

    def total_mass(self, p) -> float:
        """The robot's mass [kg]: the body and every real leg."""
        par = self.unpack(p)
        return float(par["body_mass"] + self.legs * par["pair"]
                     * (par["thigh_mass"] + par["shank_mass"]))

    def weight(self, p) -> float:
        return GRAVITY * self.total_mass(p)

    def gears(self, p) -> list:
        """Each joint's ratio: hip and knee of leg 0, then of leg 1."""
        par = self.unpack(p)
        gears = [par["hip_ratio"], par["knee_ratio"]]
        if self.legs == 2:
            gears += [par["front_hip_ratio"], par["front_knee_ratio"]]
        return gears

    # ------------------------------------------------------------ the start
    def start_state(self, p):
        """At rest, every foot on the ground, the body level: ``(q, qd)`` stacked."""
        par = self.unpack(p)
        thigh, shank = par["start_thigh"], par["start_shank"]
        hip_height = par["thigh_length"] * ca.sin(thigh) + par["shank_length"] * ca.sin(shank)
        q = [0, hip_height - par["hip_z_0"], 0] + [thigh, shank] * self.legs
        return ca.vertcat(*q, *([0] * self.model.n_coordinates))

    def start_com(self, p):
        n = self.model.n_coordinates
        x0 = self.start_state(p)
        return self.model.com(x0[:n], x0[n:], self.model_parameters(p))

    # ------------------------------------------------------------ slacks
    def motor_slacks(self, x, u, p):
        """Envelope slacks (>= 0 when feasible): each real motor carries ``1/pair`` of
        its planar joint's torque."""
        par = self.unpack(p)
        n = self.model.n_coordinates
        speeds = self.model.joint_speed(x[n:])
        slacks = []
        for j, gear in enumerate(self.gears(p)):
            slacks += envelope_slack(u[j] / par["pair"], speeds[j], gear,
                                     par["saturation_torque"], par["free_speed"],
                                     par["line_intercept"], par["line_slope"], self.envelope)
        return ca.vertcat(*slacks)

    def state_slacks(self, x, p):
        """Joint limits (with ``leg.knee_angle_limits_deg``, the knee's own, constants of
        the program as on the rail), knees above the ground, the body's outline above it,
        and (without countermovement) every hip at least at its start height."""
        par = self.unpack(p)
        n, mp = self.model.n_coordinates, self.model_parameters(p)
        points = self.model.points(x[:n], mp)
        knee_limits = self.config.leg.knee_angle_limits_deg
        slacks = []
        for i in range(self.legs):
            thigh, shank = x[3 + 2 * i], x[4 + 2 * i]
            slacks += [thigh - par["thigh_min"], par["thigh_max"] - thigh,
                       shank - par["shank_min"], par["shank_max"] - shank]
            if knee_limits is not None:
                lo, hi = np.radians(knee_limits)
                slacks += [shank - thigh - lo, hi - shank + thigh]
            slacks.append(points[1, 3 * i + 1])  # the knee
        slacks += [points[1, 3 * self.legs + c] for c in range(4)]  # the body's corners
        if self.config.task.countermovement is False:
            start = self.model.points(self.start_state(p)[:n], mp)
            slacks += [points[1, 3 * i] - start[1, 3 * i] for i in range(self.legs)]
        return ca.vertcat(*slacks)

    def cone_slacks(self, force, p):
        """``Fz >= 0`` and, on a ground with friction, ``|Fx| <= mu Fz`` per foot (``force``:
        each foot's (Fx, Fz), or its Fz alone on a frictionless ground)."""
        if self.frictionless:
            return ca.vertcat(*[force[i] for i in range(self.legs)])
        mu = self.unpack(p)["friction"]
        rows = []
        for i in range(self.legs):
            fx, fz = force[2 * i], force[2 * i + 1]
            rows += [fz, mu * fz - fx, mu * fz + fx]
        return ca.vertcat(*rows)

    # ------------------------------------------------------------ takeoff and flight
    def flight_time(self, x, p):
        """Ballistic time until the CoM falls back to its takeoff height."""
        n = self.model.n_coordinates
        vz = self.model.com(x[:n], x[n:], self.model_parameters(p))[3]
        return 2 * vz / GRAVITY

    def touchdown_pitch(self, x, p):
        """The pitch at touchdown with the legs held in their takeoff pose: the body turns
        at the takeoff angular momentum over the pose's inertia about the CoM."""
        n = self.model.n_coordinates
        if 2 in self.locked:
            return x[2]
        momentum = self.model.momentum(x[:n], x[n:], self.model_parameters(p))
        return x[2] + momentum[2] / momentum[3] * self.flight_time(x, p)

    def terminal_slacks(self, x_final, p):
        """Takeoff upwards, and (with the pitch free) the touchdown pitch within bounds."""
        rows = [self.takeoff_velocity(x_final, p)]
        if 2 not in self.locked:
            bound = self.unpack(p)["landing_pitch"]
            pitch = self.touchdown_pitch(x_final, p)
            rows += [bound - pitch, bound + pitch]
        return ca.vertcat(*rows)

    def takeoff_velocity(self, x, p):
        n = self.model.n_coordinates
        return self.model.com(x[:n], x[n:], self.model_parameters(p))[3]

    def objective(self, x_final, p):
        """The goal's value at the takeoff state ``x_final``: the CoM's apex above its
        start (``com_apex``) or its rise in flight ``vz²/2g`` (``foot_clearance``); or the
        CoM's horizontal travel from its start until it falls back to its takeoff height,
        along ``task.travel``."""
        n = self.model.n_coordinates
        com = self.model.com(x_final[:n], x_final[n:], self.model_parameters(p))
        start = self.start_com(p)
        if self.config.task.goal == "distance":
            travel = com[0] - start[0] + com[2] * 2 * com[3] / GRAVITY
            return travel if self.config.task.travel == "forward" else -travel
        rise = com[3] ** 2 / (2 * GRAVITY)
        if self.config.task.objective == "com_apex":
            return com[1] - start[1] + rise
        return rise

    def height(self, x_final, p) -> float:
        """The reported goal value (height or distance [m]) at the takeoff state."""
        x = np.asarray(x_final, float)
        if float(self.takeoff_velocity(x, p)) < 0:
            x = x.copy()
            x[self.model.n_coordinates:] = 0.0  # no flight: nothing gained
        return float(self.objective(x, p))
