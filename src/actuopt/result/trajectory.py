"""A design's stance as series on the transcription's grids, and its runs' outcomes."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from actuopt.result.fields import declared


# Trajectory series: name -> unit (also the units solution.json states).
@dataclass
class Trajectory:
    """A design's stance on the transcription's grids (torques and forces on their own)."""

    t: np.ndarray = declared(None, "s", "node times")
    angles: np.ndarray = declared(None, "rad from horizontal (thigh, shank)", "joint angles")
    rates: np.ndarray = declared(None, "rad/s", "angle rates")
    torque: np.ndarray = declared(None, "N*m at the joint", (
        "the program's torque at the nodes, g*tau_m (the reflected motor torque; through "
        "an ideal gearbox also the joint torque)"))
    joint_speed: np.ndarray = declared(None, "rad/s at the joint", "joint speed")
    motor_speed: np.ndarray = declared(None, "rad/s at the motor", "motor speed")
    motor_torque: np.ndarray = declared(None, "N*m at the motor", "motor torque")
    ground_force_t: np.ndarray = declared(None, "s", "times of the ground force values")
    ground_force: np.ndarray = declared(None, "N", "vertical ground force")
    control_t: np.ndarray = declared(None, "s", "times of the control values")
    controls: np.ndarray = declared(None, "N*m at the joint", "the program's torque values")
    control_joint_speed: np.ndarray = declared(None, "rad/s at the joint",
                                               "joint speed at the control times")
    hip_height: np.ndarray = declared(None, "m", "hip height")
    knee_x: np.ndarray = declared(None, "m from the rail", "knee position")
    knee_height: np.ndarray = declared(None, "m", "knee height")
    foot_x: np.ndarray = declared(None, "m from the rail", "foot position")
    com_height: np.ndarray = declared(None, "m", "centre of mass height")
    com_velocity: np.ndarray = declared(None, "m/s (vertical)", "centre of mass velocity")
    joint_torque: np.ndarray = declared(None, "N*m at the joint", (
        "the torque the joints receive at the nodes, through the gearbox losses as the "
        "program models them (equal to torque without losses)"))
    hip_ratio_at_node: np.ndarray = declared(None, "-", (
        "the hip's (1DoF: the leg's) gear ratio at the nodes: its profile g(theta) at the "
        "joint angle, or the constant ratio"))
    knee_ratio_at_node: np.ndarray | None = declared(None, "-", (
        "the knee's gear ratio at the nodes (empty for 1DoF)"))

    def sample(self, name: str, t) -> np.ndarray:
        """Interpolate series ``name`` (one row per joint) at times ``t``."""
        grid = {"controls": self.control_t, "ground_force": self.ground_force_t,
                "control_joint_speed": self.control_t}.get(name, self.t)
        series = np.atleast_2d(getattr(self, name))
        return np.vstack([np.interp(t, grid, row) for row in series])

    def units(self) -> dict[str, str]:
        return {f.name: f.metadata["unit"] for f in dataclasses.fields(self)}

    def series(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}


@dataclass
class StartOutcome:
    """One run made at a design: its start's name, whether it is usable, its height."""

    start: str
    usable: bool
    height: float


@dataclass
class PlanarTrajectory(Trajectory):
    """A planar design's stance (``leg.base = "planar"``): the rail's series (angles,
    rates, torques and speeds one row per joint, hip and knee of each leg; the leg
    points those of the first leg, in the world) and the floating base's own. Enough to
    replay the plan: the body's state, each foot's force, the phase of every node."""

    body_x: np.ndarray = declared(None, "m", "the body's centre of mass, forward")
    body_z: np.ndarray = declared(None, "m", "the body's centre of mass, up")
    pitch: np.ndarray = declared(None, "rad, nose up", "the body's pitch")
    body_vx: np.ndarray = declared(None, "m/s", "rate of body_x")
    body_vz: np.ndarray = declared(None, "m/s", "rate of body_z")
    pitch_rate: np.ndarray = declared(None, "rad/s", "rate of pitch")
    foot_force_t: np.ndarray = declared(None, "s", "times of the foot forces")
    foot_force_x: np.ndarray = declared(None, "N", (
        "each foot's horizontal ground force, one row per leg (forward positive)"))
    foot_force_z: np.ndarray = declared(None, "N", "each foot's normal ground force, one row per leg")
    com_x: np.ndarray = declared(None, "m", "centre of mass, forward")
    com_z: np.ndarray = declared(None, "m", "centre of mass, up")
    com_vx: np.ndarray = declared(None, "m/s", "centre of mass velocity, forward")
    com_vz: np.ndarray = declared(None, "m/s", "centre of mass velocity, up")
    phase: np.ndarray = declared(None, "-", (
        "the stance phase of each node, counted from 0 (a phase's last node is its own)"))
    feet_x: np.ndarray = declared(None, "m", "each foot's position, one row per leg")
    feet_z: np.ndarray = declared(None, "m", "each foot's height, one row per leg")
    outline_x: np.ndarray = declared(None, "m", (
        "the body's corners (rear bottom, front bottom, front top, rear top) and every "
        "leg's hip, knee and foot, one row each: the animation's points"))
    outline_z: np.ndarray = declared(None, "m", "the heights of outline_x's points")
    total_mass_kg: float = declared(None, "kg", "the robot's mass (every leg counted)")

    def sample(self, name: str, t) -> np.ndarray:
        if name in ("foot_force_x", "foot_force_z"):
            series = np.atleast_2d(getattr(self, name))
            return np.vstack([np.interp(t, self.foot_force_t, row) for row in series])
        return super().sample(name, t)
