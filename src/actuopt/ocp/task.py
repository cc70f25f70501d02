"""The maximum-height jump as an optimal control problem, independent of transcription.

A task says what the stance phase must satisfy (start pose, motor envelopes, joint
limits, ground clearance, no pulling on the ground) and what is maximized; a
transcription (``actuopt.ocp.transcription``) turns it into a nonlinear program. Every
number that differs between designs (gear ratios, masses, motor data, limits, start
pose, stance time) is a parameter, so one program serves a whole sweep. A ratio profile
(``[transmission]``) is a leg model of its own (``actuopt.model.transmission``), its
knots parameters too: the envelope then applies at each node's own ratio.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from actuopt.config import Config
from actuopt.model import GRAVITY, LegModel, build_leg_model
from actuopt.model.gearbox import LOSS_KEYS, smooth_joint_torque
from actuopt.model.impact import katz_slacks
from actuopt.model.transmission import profile_names, profiled_model
from actuopt.motor import Motor, envelope_slack
from actuopt.ocp.parameters import (MOTOR_PARAMETERS, NO_SPEED_CAP, TASK_PARAMETERS,
                                    Parameters)
from actuopt.config.ranges import joint_ratios
from actuopt.ocp.energy import resolved_measure
from actuopt.ocp.pricing import priced_parameters, priced_values

# The leg's own numbers among the model's parameters (the rest: rotor and gears).
LEG_KEYS = ("thigh_length", "shank_length", "thigh_mass", "thigh_com", "thigh_inertia",
            "shank_mass", "shank_com", "shank_inertia", "body_mass")


@functools.lru_cache(maxsize=None)
def leg_model(dof: int, convention: str, knots: tuple[int, ...] = ()) -> LegModel:
    """The leg's model; with ``knots`` (per joint), its ratios follow profiles."""
    if knots:
        return profiled_model(dof, convention, knots)
    return build_leg_model(dof, convention)


@dataclass(frozen=True)
class JumpTask:
    """Structure of a jump problem; its numbers come from :meth:`parameters`."""

    config: Config

    # ------------------------------------------------------------ structure
    @property
    def dof(self) -> int:
        return self.config.leg.dof

    @property
    def convention(self) -> str:
        return self.config.leg.convention

    def ratio_entries(self) -> tuple[tuple[str, ...], ...]:
        """The parameter entries each design ratio sets (the hip's, then the knee's)."""
        return (("hip_ratio",), ("knee_ratio",))[: self.dof]

    @property
    def knots(self) -> tuple[int, ...]:
        """Knots per joint of the ratio profiles (empty: a constant ratio per joint)."""
        return tuple(len(k) for k in self.config.transmission.knots(self.dof))

    @property
    def model(self) -> LegModel:
        return leg_model(self.dof, self.convention, self.knots)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The names of the parameter vector's entries (a profile's after the task's)."""
        return TASK_PARAMETERS + profile_names(self.knots)

    @property
    def n_parameters(self) -> int:
        return len(self.parameter_names)

    @property
    def motor(self) -> Motor:
        return self.config.motor.motor()

    @property
    def envelope(self) -> str:
        return self.config.motor.envelope

    @property
    def free_time(self) -> bool:
        return self.config.task.stance_time == "free"

    @property
    def prices_torque_rate(self) -> bool:
        """Whether the cost has the torque-rate term (built only for a positive weight)."""
        return self.config.task.torque_smoothing > 0

    @property
    def power_limits(self) -> tuple[bool, bool]:
        """Whether the program bounds each motor's electrical power from above (motoring)
        and from below (regenerating): built only for a set ``[driver]`` limit."""
        driver = self.config.driver
        return driver.max_power is not None, driver.max_regen_power is not None

    @property
    def line_sides(self) -> tuple[str, ...]:
        """Which sides of the voltage band each joint's motor obeys (``Config.line_sides``)."""
        return self.config.line_sides

    # ------------------------------------------------------------ numbers
    def parameters(self, hip: float | None = None, knee: float | None = None) -> np.ndarray:
        """Parameter vector of the design with gear ratios ``hip`` (and ``knee``); with
        profiles, of the configured knots (the ratio entries then hold each profile's
        mean, :meth:`profile_ratios`, and ``hip`` and ``knee`` are not read)."""
        if self.knots:
            hip, knee = self.profile_ratios()
        hip, knee = joint_ratios(self.dof, hip, knee)
        knee = hip if knee is None else knee  # a 1DoF leg's knee entry repeats the hip's
        leg, task, motor = self.config.leg, self.config.task, self.motor
        thigh_lo, thigh_hi = np.radians(leg.thigh_angle_limits_deg)
        shank_lo, shank_hi = np.radians(leg.shank_angle_limits_deg)
        start_shank = np.radians(leg.initial_shank_angle_deg or 0.0)
        values = {
            **{k: getattr(leg, k) for k in LEG_KEYS},
            # The actuators' masses where they sit (leg.count_actuator_mass; else as given).
            # (a gearbox map's mass replaces the body's below, ocp/pricing.py).
            **leg.inertial_values(self.config.motor.actuator_mass() or 0.0),
            "rotor_inertia": motor.rotor_inertia,
            "hip_priced_ratio": hip, "knee_priced_ratio": knee,
            "hip_ratio": hip,
            "knee_ratio": knee,
            **{k: getattr(motor, k) for k in MOTOR_PARAMETERS},
            "thigh_min": thigh_lo, "thigh_max": thigh_hi,
            "shank_min": shank_lo, "shank_max": shank_hi,
            "start_thigh": np.radians(leg.initial_thigh_angle_deg),
            "start_shank": start_shank,
            "hip_clearance": leg.hip_clearance,
            "stance_time": task.max_stance_time if self.free_time else task.stance_time,
            "min_stance_time": task.min_stance_time,
            "max_stance_time": task.max_stance_time,
            "time_penalty": task.time_penalty if self.free_time else 0.0,
            "torque_smoothing": task.torque_smoothing,
            **self._loss_values(),
            **self._driver_values(),
            "max_takeoff_speed": NO_SPEED_CAP,
            "impact_torque_share": 1.0,
            "min_height": task.min_height or 0.0,
        }
        values.update(priced_values(self.config, self.gearbox_map, values, hip, knee))
        return np.concatenate([[float(values[k]) for k in TASK_PARAMETERS],
                               self.config.transmission.parameter_values(self.config.leg)])

    @property
    def gearbox_map(self):
        """The gearbox map (``gearbox.map``; None for the ideal gearbox)."""
        return self.config.gearbox.gearbox_map()

    def priced(self, p):
        """Parameter vector ``p`` with the gearbox map's values as functions of its gear
        ratios (CasADi): ``p`` itself for the ideal gearbox. So a program whose ratio
        entries are freed sees the map's gradients (:func:`priced_parameters`)."""
        if self.gearbox_map is None:
            return p
        return priced_parameters(self.config, self.gearbox_map, p)

    def failure_torques(self, hip: float, knee: float | None = None):
        """The input gear's limit per joint [N*m, motor side] at these ratios: the map's
        ``failure_torque_nm`` where it has one, else ``gearbox.failure_torque`` (None:
        no limit)."""
        gearbox_map = self.gearbox_map
        if gearbox_map is not None and gearbox_map.has("failure_torque_nm"):
            ratios = (hip,) if self.dof == 1 else (hip, hip if knee is None else knee)
            return tuple(float(gearbox_map.value("failure_torque_nm", r)) for r in ratios)
        return self.config.gearbox.values("failure_torque", self.dof)

    def profile_ratios(self) -> tuple[float, float | None]:
        """Each profile's mean ratio over its range (``(hip, None)`` for 1DoF): a
        profiled design's ratios in its result."""
        return self.config.transmission.mean_ratios(self.dof)

    def _loss_values(self) -> dict:
        gearbox = self.config.gearbox
        values = {}
        for key in LOSS_KEYS:
            per_joint = gearbox.values(key, self.dof)
            values[f"hip_{key}"], values[f"knee_{key}"] = per_joint[0], per_joint[-1]
        values["friction_smoothing"] = gearbox.friction_smoothing
        values["power_smoothing"] = gearbox.power_smoothing
        return values

    def _driver_values(self) -> dict:
        """The power limits and the electrical data they need (placeholders, unused,
        where no limit is set)."""
        driver, motor = self.config.driver, self.motor
        return {"max_power": driver.max_power or 1.0,
                "max_regen_power": driver.max_regen_power or 1.0,
                "torque_constant": motor.torque_constant or 1.0,
                "phase_resistance": motor.phase_resistance or 0.0}

    def structure(self) -> tuple:
        """What shapes the program (everything else is a parameter value)."""
        task, solver = self.config.task, self.config.solver
        return (self.dof, self.convention, self.envelope, self.free_time,
                task.countermovement, task.objective, task.transcription, task.intervals,
                task.mesh_grading, self.prices_torque_rate, solver.max_iter, solver.tol,
                solver.warm_start, solver.warm_start_barrier, self.lossless,
                self.power_limits) + self.landing_structure() + self.knee_structure() + (
                    self.map_structure()) + (
                    ("energy", self.energy_measure) if self.minimizes_energy else ()) + (
                    ("profile", self.knots) if self.knots else ())

    @property
    def minimizes_energy(self) -> bool:
        """Whether the program minimizes the energy per jump (``task.goal = "energy"``)."""
        return self.config.task.goal == "energy"

    @property
    def energy_measure(self) -> str:
        """``task.energy`` resolved (``ocp/energy.py``)."""
        return resolved_measure(self.config.task.energy, self.motor)

    def map_structure(self) -> tuple:
        """What a gearbox map puts into the program (its rows are constants there)."""
        if self.gearbox_map is None:
            return ()
        leg = self.config.leg
        return ("map", self.gearbox_map.digest, leg.count_actuator_mass, leg.knee_actuator_at)

    def knee_structure(self) -> tuple:
        """The knee's joint limits, constants of the program (set only from a URDF)."""
        limits = self.config.leg.knee_angle_limits_deg
        return () if limits is None else ("knee", tuple(limits))

    @property
    def lossless(self) -> bool:
        """Whether the gearbox is ideal: then the dynamics take the program's torque as
        it is, and the program is built exactly as without a ``[gearbox]`` section."""
        return self.config.gearbox.lossless(self.dof)

    @property
    def constrains_landing(self) -> bool:
        return self.config.lands and self.config.task.landing == "constrain"

    def landing_structure(self) -> tuple:
        """The impact constraint's constants (``task.landing = "constrain"`` only)."""
        if not self.constrains_landing:
            return ()
        landing = self.config.landing
        return ("landing", self.config.gearbox.values("failure_torque", self.dof),
                landing.pad_frequency_hz, landing.pad_stiffness, landing.touchdown_pose)

    # ------------------------------------------------------------ symbolic pieces
    @staticmethod
    def unpack(p) -> Parameters:
        """The named view of parameter vector ``p``: ``unpack(p).hip_ratio``,
        ``unpack(p).model`` (the leg model's parameters)."""
        return Parameters(p)

    def gears(self, p):
        """The ratio entries of ``p`` (with profiles: each profile's mean, a scale)."""
        par = self.unpack(p)
        return [par["hip_ratio"]] if self.dof == 1 else [par["hip_ratio"], par["knee_ratio"]]

    def ratios(self, angles, p):
        """Each joint's ratio at ``angles`` (columns of angles: a row per joint): the
        ratio entries, or the profiles' ratios there."""
        if not self.knots:
            return self.gears(p)
        model_p = Parameters(p).model
        if isinstance(angles, np.ndarray):
            columns = angles.reshape(self.dof, -1)
            ratio = np.asarray(self.model.ratio.map(columns.shape[1])(columns, model_p))
            return [ratio[j] for j in range(self.dof)]
        ratio = self.model.ratio(angles, model_p)
        return [ratio[j] for j in range(self.dof)]

    def start_state(self, p):
        par = self.unpack(p)
        angles = [par["start_thigh"]] if self.dof == 1 else [par["start_thigh"], par["start_shank"]]
        return ca.vertcat(*angles, *([0] * self.dof))

    def loss_values(self, p) -> dict:
        """``{key: [value per joint]}`` of the gearbox losses in parameter vector ``p``."""
        par = self.unpack(p)
        joints = ("hip", "knee")[: self.dof]
        return {key: [par[f"{joint}_{key}"] for joint in joints] for key in LOSS_KEYS}

    def joint_torque(self, x, u, p):
        """The torque the joints receive [N*m, joint side] from the program's torque ``u``
        (the ideal reflected motor torque ``g*tau_m``) at state ``x``: ``u`` itself for an
        ideal gearbox, else through the smoothed losses (:mod:`actuopt.model.gearbox`)."""
        if self.lossless:
            return u
        par, losses = self.unpack(p), self.loss_values(p)
        speeds = self.model.joint_speed(x)
        return ca.vertcat(*[
            smooth_joint_torque(u[j], speeds[j], losses["efficiency"][j],
                                losses["backdrive_efficiency"][j], losses["coulomb_friction"][j],
                                losses["viscous_friction"][j], par["friction_smoothing"],
                                par["power_smoothing"])
            for j in range(self.dof)])

    def motor_slacks(self, x, u, p):
        """Envelope slacks (>= 0 when feasible) for joint torques ``u`` at state ``x``."""
        par = self.unpack(p)
        speeds = self.model.joint_speed(x)
        gears = self.ratios(x[: self.dof], p)
        slacks = []
        for j, (gear, sides) in enumerate(zip(gears, self.line_sides)):
            slacks += envelope_slack(u[j], speeds[j], gear, par["saturation_torque"],
                                     par["free_speed"], par["line_intercept"],
                                     par["line_slope"], self.envelope, sides)
        if any(self.power_limits):
            slacks += self.power_slacks(u, speeds, p, gears)
        return ca.vertcat(*slacks)

    def power_slacks(self, u, speeds, p, gears=None) -> list:
        """Electrical power limits of each motor, relative to the limit (>= 0 when met):
        ``P = tau_m·w_m + R·(tau_m/Kt)²`` with ``tau_m = u/g`` and ``w_m = g·w`` (motor
        side; the mechanical power is the joint's, ``u·w``); ``gears``: the ratios at the
        state (default: the ratio entries)."""
        par = self.unpack(p)
        motoring, regenerating = self.power_limits
        slacks = []
        for j, gear in enumerate(self.gears(p) if gears is None else gears):
            current = u[j] / (gear * par["torque_constant"])
            power = u[j] * speeds[j] + par["phase_resistance"] * current**2
            if motoring:
                slacks.append(1 - power / par["max_power"])
            if regenerating:
                slacks.append(1 + power / par["max_regen_power"])
        return slacks

    def state_slacks(self, x, p):
        """Joint limits, knee above the ground, hip at least ``hip_clearance`` above it
        (the body's underside), optional no-countermovement."""
        par = self.unpack(p)
        angles = x[: self.dof]
        knee_hip = self.model.heights(angles, Parameters(p).model)
        slacks = [angles[0] - par["thigh_min"], par["thigh_max"] - angles[0]]
        if self.dof == 2:
            slacks += [angles[1] - par["shank_min"], par["shank_max"] - angles[1]]
        knee_limits = self.config.leg.knee_angle_limits_deg
        if knee_limits is not None and self.dof == 2:  # a URDF's knee joint limit
            lo, hi = np.radians(knee_limits)
            slacks += [angles[1] - angles[0] - lo, hi - angles[1] + angles[0]]
        slacks += [knee_hip[0], knee_hip[1] - par["hip_clearance"]]
        if self.config.task.countermovement is False:
            start_hip = self.model.heights(self.start_state(p)[: self.dof],
                                           Parameters(p).model)[1]
            slacks.append(knee_hip[1] - start_hip)
        return ca.vertcat(*slacks)

    def terminal_slacks(self, x_final, p):
        """Takeoff upwards: needed when ``vz**2`` alone is maximized."""
        slacks = []
        if self.config.task.objective == "foot_clearance":
            slacks.append(self.takeoff_velocity(x_final, p))
        if self.minimizes_energy:  # the height at least min_height
            slacks.append(self.objective(x_final, p) - self.unpack(p)["min_height"])
        if self.constrains_landing:
            slacks.append(self.landing_slacks(x_final, p))
        return ca.vertcat(*slacks) if slacks else ca.DM.zeros(0, 1)

    def landing_slacks(self, x_final, p):
        """The gearbox survives the touchdown (Katz's estimate of the input-gear torque,
        a smooth function of the takeoff pose and speed, within ``impact_torque_share``
        of the failure torque), and the takeoff speed stays within ``max_takeoff_speed``
        (the touchdown speed is the takeoff speed)."""
        par, landing = self.unpack(p), self.config.landing
        pose = landing.touchdown_pose
        angles = x_final[: self.dof] if pose == "takeoff" else ca.DM(np.radians(pose[: self.dof]))
        speed = self.takeoff_velocity(x_final, p)
        failure = [par["impact_torque_share"] * v for v in self._failure_symbols(p)]
        surviving = katz_slacks(self.model, angles, speed, Parameters(p).model,
                                par["rotor_inertia"], self.gears(p), landing.pad_omega, failure)
        return ca.vertcat(surviving, par["max_takeoff_speed"] - speed)

    def _failure_symbols(self, p):
        gearbox_map = self.gearbox_map
        if gearbox_map is not None and gearbox_map.has("failure_torque_nm"):
            return [gearbox_map.value("failure_torque_nm", g) for g in self.gears(p)]
        return self.config.gearbox.values("failure_torque", self.dof)

    def takeoff_velocity(self, x, p):
        return self.model.com(x, Parameters(p).model)[3]

    def objective(self, x_final, p):
        """Quantity maximized at the final stance state."""
        com = self.model.com(x_final, Parameters(p).model)
        rise = com[3] ** 2 / (2 * GRAVITY)
        if self.config.task.objective == "com_apex":
            return com[1] + rise
        return rise

    def height(self, x_final, p) -> float:
        """Reported jump height: foot clearance at the apex, ``vz**2/(2g)`` for ``vz >= 0``."""
        vz = float(self.takeoff_velocity(np.asarray(x_final, float), p))
        return max(vz, 0.0) ** 2 / (2 * GRAVITY)
