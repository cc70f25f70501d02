"""A solved design's stance as series on its transcription's grids."""

from __future__ import annotations

import numpy as np

from actuopt.ocp.parameters import Parameters
from actuopt.ocp.transcription import RawSolution, Transcription
from actuopt.result import Trajectory


def trajectory(tr: Transcription, raw: RawSolution, p) -> Trajectory:
    """The stance of ``raw`` at its nodes (torques and forces at their own grid too)."""
    if getattr(tr.task, "planar", False):
        from actuopt.problem.planar import planar_trajectory

        return planar_trajectory(tr, raw, p)
    task, model = tr.task, tr.task.model
    n = task.dof
    mp = Parameters(p).model
    t = tr.node_fractions() * raw.stance_time
    states = raw.states
    torque = tr.control_at(t, raw.controls, raw.stance_time)
    joint_speed = np.array(model.joint_speed(states)).reshape(n, -1)
    # Each joint's ratio at the nodes (a profile's at the joint angle).
    gears = np.broadcast_to(np.array(task.ratios(states[:n], p), float).reshape(n, -1),
                            joint_speed.shape)
    nodes = states.shape[1]
    points = np.array(model.points.map(nodes)(states[:n], np.zeros((1, nodes)), mp))  # 2 x 3*nodes
    com = np.array(model.com.map(nodes)(states, mp))
    control_t = tr.control_fractions() * raw.stance_time
    control_states = np.vstack([np.interp(control_t, t, row) for row in states])
    return Trajectory(
        t=t, angles=states[:n], rates=states[n:], torque=torque, joint_speed=joint_speed,
        motor_speed=joint_speed * gears, motor_torque=torque / gears,
        ground_force_t=tr.force_fractions() * raw.stance_time, ground_force=raw.ground_force,
        control_t=control_t, controls=raw.controls,
        control_joint_speed=np.array(model.joint_speed(control_states)).reshape(n, -1),
        hip_height=points[1, 0::3], knee_x=points[0, 1::3], knee_height=points[1, 1::3],
        foot_x=points[0, 2::3], com_height=com[1], com_velocity=com[3],
        joint_torque=_joint_torque(task, states, torque, p), hip_ratio_at_node=gears[0].copy(),
        knee_ratio_at_node=gears[1].copy() if n == 2 else None)


def _joint_torque(task, states, torque, p) -> np.ndarray:
    """The torques the joints receive at the nodes (the program's own loss model)."""
    if task.lossless:
        return torque
    return np.column_stack([np.asarray(task.joint_torque(states[:, k], torque[:, k], p)).ravel()
                            for k in range(states.shape[1])])
