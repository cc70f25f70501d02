"""Initial guesses: the paper's all-zero guess and two physically shaped ones.

The problem is non-convex, so a sweep starts every design from several guesses: a
straight extension (hold the start pose, then extend) and a countermovement (crouch
first, then extend), plus ``zero``, the all-zero guess of the paper's code.
"""

from __future__ import annotations

import numpy as np

from actuopt.ocp.parameters import TASK_PARAMETERS
from actuopt.ocp.transcription.base import Guess, Transcription

FREE_TIME_GUESS = 0.3  # s: a typical push-off, used when the stance time is free
PUSH_TIME = 0.3  # s: how long the guessed push lasts when the stance time is fixed
# The countermovement guess crouches this share of the way from the start pose toward
# the joint limits (thigh down, shank up) before it extends.
CROUCH_DEPTH = 0.6


def _smoothstep(s):
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3 - 2 * s), 6 * s * (1 - s)


def initial_guess(kind: str, transcription: Transcription, parameters: np.ndarray) -> Guess:
    if hasattr(transcription, "initial_guess"):  # a program with guesses of its own
        return transcription.initial_guess(kind, parameters)
    task = transcription.task
    par = dict(zip(TASK_PARAMETERS, parameters))
    stance = FREE_TIME_GUESS if task.free_time else par["stance_time"]
    n = task.dof
    node_t = transcription.node_fractions() * stance
    control_t = transcription.control_fractions() * stance
    if kind == "zero":
        return Guess(np.zeros((2 * n, len(node_t))), np.zeros((n, len(control_t))),
                     stance, kind)

    start = np.array([par["start_thigh"], par["start_shank"]][:n])
    lo = np.array([par["thigh_min"], par["shank_min"]][:n])
    hi = np.array([par["thigh_max"], par["shank_max"]][:n])
    straight = np.clip(np.array([np.pi / 2, np.pi / 2][:n]), lo, hi)
    if n == 1:
        straight = hi.copy()
    if kind == "extension":
        waypoints = [start, straight]
    elif kind == "countermovement":
        crouch = start.copy()
        crouch[0] = start[0] - CROUCH_DEPTH * (start[0] - lo[0])
        if n == 2:
            crouch[1] = start[1] + CROUCH_DEPTH * (min(hi[1], np.pi) - start[1])
        waypoints = [start, crouch, straight]
    else:
        raise ValueError(f"unknown initial guess {kind!r}")

    push = min(stance, PUSH_TIME)
    begin = stance - push
    legs = len(waypoints) - 1

    def trajectory(t):
        s = np.clip((t - begin) / push, 0.0, 1.0) * legs
        leg = np.minimum(s.astype(int), legs - 1)
        local = s - leg
        shape, dshape = _smoothstep(local)
        a = np.array([waypoints[i] for i in leg]).T
        b = np.array([waypoints[i + 1] for i in leg]).T
        moving = (t >= begin)
        angles = a + (b - a) * shape
        rates = (b - a) * dshape * legs / push * moving
        return angles, rates

    angles, rates = trajectory(node_t)
    states = np.vstack([angles, rates])
    _, control_rates = trajectory(control_t)
    x_ctrl = np.vstack([trajectory(control_t)[0], control_rates])
    speeds = np.array(task.model.joint_speed(x_ctrl)).reshape(n, -1)
    gears = np.array([par["hip_ratio"], par["knee_ratio"]][:n])[:, None]
    controls = 0.5 * gears * par["saturation_torque"] * np.sign(speeds)
    return Guess(states, controls, stance, kind)
