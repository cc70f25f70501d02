"""Initial guesses of the planar program: the rail's shapes (hold, then extend; or
crouch, then extend) for every leg alike, the body carried so that the feet stay where
they stand, level, and the weight shared by the feet on the ground."""

from __future__ import annotations

import numpy as np

from actuopt.model import GRAVITY
from actuopt.ocp.transcription.base import Guess
from actuopt.ocp.transcription.guess import CROUCH_DEPTH, FREE_TIME_GUESS, PUSH_TIME, _smoothstep

# A later phase's guessed length [s]: short, so that the guess is nearly a takeoff of
# both feet at once, which either order allows.
LATER_PHASE_GUESS = 0.02


def _waypoints(kind: str, par) -> list[np.ndarray]:
    start = np.array([par["start_thigh"], par["start_shank"]])
    lo = np.array([par["thigh_min"], par["shank_min"]])
    hi = np.array([par["thigh_max"], par["shank_max"]])
    straight = np.clip(np.array([np.pi / 2, np.pi / 2]), lo, hi)
    if kind in ("extension", "zero"):
        return [start, straight] if kind == "extension" else [start, start]
    if kind == "countermovement":
        crouch = start.copy()
        crouch[0] = start[0] - CROUCH_DEPTH * (start[0] - lo[0])
        crouch[1] = start[1] + CROUCH_DEPTH * (min(hi[1], np.pi) - start[1])
        return [start, crouch, straight]
    raise ValueError(f"unknown initial guess {kind!r}")


def _angles(waypoints, t, begin, push):
    legs = len(waypoints) - 1
    s = np.clip((t - begin) / push, 0.0, 1.0) * legs
    index = np.minimum(s.astype(int), legs - 1)
    shape, dshape = _smoothstep(s - index)
    a = np.array([waypoints[i] for i in index]).T
    b = np.array([waypoints[i + 1] for i in index]).T
    return a + (b - a) * shape, (b - a) * dshape * legs / push * (t >= begin)


def planar_guess(kind: str, tr, parameters) -> Guess:
    """The guess ``kind`` on ``tr``'s mesh (states, controls, the phases' algebraic
    variables and durations)."""
    task = tr.task
    par, n, legs = task.unpack(parameters), tr.n, task.legs
    first = FREE_TIME_GUESS if task.free_time else par["stance_time"]
    durations = np.array([first] + [LATER_PHASE_GUESS] * (len(tr.phase_list) - 1))
    t = tr.node_times(durations)
    push = min(durations.sum(), PUSH_TIME)
    angles, _ = _angles(_waypoints(kind, par), t, durations.sum() - push, push)
    mp = task.model_parameters(parameters)
    q = np.zeros((n, len(t)))
    q[3:] = np.tile(angles, (legs, 1))
    relative = np.asarray(task.model.points.map(len(t))(q, mp))  # body at the origin, level
    foot = relative[:, 2::3 * legs + 4]  # leg 0's foot at every node
    q[0], q[1] = foot[0, 0] - foot[0], -foot[1]
    rates = np.gradient(q, t, axis=1) if len(t) > 1 else np.zeros_like(q)
    rates[:, 0] = 0.0
    accel = np.gradient(rates, t, axis=1)
    states = np.vstack([q, rates])
    gears = np.array(task.gears(parameters), float)[:, None]
    speeds = np.asarray(task.model.joint_speed.map(len(t))(rates))
    controls = 0.5 * gears * par["saturation_torque"] * par["pair"] * np.sign(speeds)
    extra = {"durations": durations, **_algebraic(tr, t, states, accel, parameters)}
    return Guess(states, controls, float(durations.sum()), kind, extra=extra)


def _algebraic(tr, t, states, accel, parameters) -> dict:
    """Midpoints (Hermite), and per phase the accelerations and forces at its points."""
    task, n = tr.task, tr.n
    par = task.unpack(parameters)
    weight = GRAVITY * (par["body_mass"] + task.legs * par["pair"]
                        * (par["thigh_mass"] + par["shank_mass"]))
    out, mids = {}, []
    for k, phase in enumerate(tr.phase_list):
        first, _ = tr.phase_span(k)
        count = tr.phase_intervals[k]
        nodes = slice(first, first + count + 1)
        x, a = states[:, nodes], accel[:, nodes]
        h = np.diff(t[nodes])
        slope = np.vstack([x[n:], a])
        middle = 0.5 * (x[:, :-1] + x[:, 1:]) + h / 8 * (slope[:, :-1] - slope[:, 1:])
        mids.append(middle)
        a_mid = 0.5 * (a[:, :-1] + a[:, 1:])
        free = list(task.free_coordinates)
        out[f"accelerations_{k}"] = np.hstack([a[free], a_mid[free]])
        down = [0] if phase.switching else list(phase.feet)
        force = np.zeros((tr.rows * task.legs, 2 * count + 1))
        for i in down:
            force[tr.rows * i + tr.rows - 1] = weight / len(down)
        out[f"forces_{k}"] = force
    out["midpoints"] = np.hstack(mids)
    return out


# The later phase's length [s] in a guess continued from a takeoff of both feet at once:
# short enough that the states hardly move through it.
CONTINUED_PHASE = 1e-3


def staggered_guess(tr, both, order: float, length: float = CONTINUED_PHASE) -> Guess:
    """A guess for ``tr``'s two stance phases from ``both``, a solution of the program in
    which both feet leave together on the same first mesh: its first phase as solved,
    then a later phase of ``length`` s in which the foot of ``order`` (1: the
    hind foot, 0: the front foot) keeps the force it had at takeoff and the other carries
    none, the states carried on at their takeoff accelerations."""
    n, k0, k1 = tr.n, tr.phase_intervals[0], tr.phase_intervals[1]
    free = list(tr.task.free_coordinates)
    takeoff = np.asarray(both.states, float)[:, -1]
    accel_0 = np.asarray(both.extra["accelerations_0"], float)
    last = np.zeros(n)
    last[free] = accel_0[:, k0]

    def carried(t):
        return np.concatenate([takeoff[:n] + takeoff[n:] * t + 0.5 * last * t**2,
                               takeoff[n:] + last * t])

    times = tr.fractions(1) * length
    states = np.hstack([both.states, np.column_stack([carried(t) for t in times[1:]])])
    midpoints = np.hstack([both.extra["midpoints"], np.column_stack(
        [carried(0.5 * (a + b)) for a, b in zip(times[:-1], times[1:])])])
    controls = np.hstack([both.controls, np.repeat(both.controls[:, -1:], k1, axis=1)])
    points = 2 * k1 + 1
    forces_0 = np.asarray(both.extra["forces_0"], float)
    kept = slice(tr.rows * (0 if order == 1.0 else 1), tr.rows * (1 if order == 1.0 else 2))
    forces_1 = np.zeros((forces_0.shape[0], points))
    forces_1[kept] = forces_0[kept, k0][:, None]
    first = float(np.ravel(both.extra["durations"])[0])
    extra = {"durations": np.array([first, length]), "midpoints": midpoints,
             "accelerations_0": accel_0, "accelerations_1": np.repeat(
                 last[free][:, None], points, axis=1),
             "forces_0": forces_0, "forces_1": forces_1, "sequence": np.array(order)}
    return Guess(states, controls, first + length, f"{both.start}, staggered",
                 extra=extra)
