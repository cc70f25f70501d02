"""A planar design's outline (the body's corners, then each leg's hip, knee and foot)
through the stance and the flight, as the program models the flight
(:mod:`actuopt.model.planar_touchdown`): the legs held in their takeoff pose, the centre
of mass on its parabola until it is back at its takeoff height, the whole turning about it
at the takeoff angular momentum over the pose's pitch inertia. The figures and the
report's animation draw these poses."""

from __future__ import annotations

import numpy as np

from actuopt.model.planar_touchdown import flight_duration, held_flight


def _task_and_parameters(result, config):
    from actuopt.ocp.planar.task import PlanarTask

    task = PlanarTask(config)
    knee = result.knee_ratio if task.dof == 2 else None
    return task, task.model_parameters(task.parameters(result.hip_ratio, knee))


def _ordered(points: np.ndarray, legs: int) -> np.ndarray:
    """The model's points (hip, knee, foot per leg, then the body's corners) in the
    trajectory's outline order: the corners first."""
    corners = list(range(3 * legs, 3 * legs + 4))
    return points[:, corners + list(range(3 * legs))]


def _takeoff(result):
    t = result.trajectory
    q = np.concatenate([[t.body_x[-1], t.body_z[-1], t.pitch[-1]],
                        np.atleast_2d(t.angles)[:, -1]])
    qd = np.concatenate([[t.body_vx[-1], t.body_vz[-1], t.pitch_rate[-1]],
                         np.atleast_2d(t.rates)[:, -1]])
    return q, qd


def _held_flight(result, config):
    """The flight's model, its parameters and takeoff state, and its duration."""
    task, mp = _task_and_parameters(result, config)
    q, qd = _takeoff(result)
    return task, mp, q, qd, flight_duration(task.model, q, qd, mp)


def _flight_outlines(flight, times) -> list[np.ndarray]:
    task, mp, q, qd, _ = flight
    return [_ordered(np.asarray(task.model.points(held_flight(task.model, q, qd, mp, s)[0],
                                                   mp)), task.legs) for s in times]


def flight_poses(result, config, times) -> tuple[list[np.ndarray], float]:
    """The outline (2 x points, as ``trajectory.outline_x/z``) at each flight time in
    ``times`` [s after takeoff], and the flight's duration (the CoM back at its takeoff
    height; 0 without an upward takeoff)."""
    flight = _held_flight(result, config)
    return _flight_outlines(flight, times), flight[-1]


def jump_poses(result, config, times_to) -> tuple[np.ndarray, list[np.ndarray]]:
    """The outline from the start to the touchdown: at the times ``times_to(end)`` [s from
    the start] gives for the jump's end ``end`` (the stance's and the flight's time
    together), the plan's stance (interpolated between its nodes) up to its takeoff,
    then the flight. Returns those times and the outlines."""
    t = result.trajectory
    nodes = np.asarray(t.t)
    flight = _held_flight(result, config)
    times = np.asarray(times_to(float(nodes[-1]) + flight[-1]), float)
    stance = times <= nodes[-1]
    xs, zs = np.atleast_2d(t.outline_x), np.atleast_2d(t.outline_z)
    poses = [np.vstack([[np.interp(s, nodes, row) for row in xs],
                        [np.interp(s, nodes, row) for row in zs]]) for s in times[stance]]
    return times, poses + _flight_outlines(flight, times[~stance] - nodes[-1])
