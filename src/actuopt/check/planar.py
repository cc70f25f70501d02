"""The planar plan checked by simulation: every stance phase integrated under the plan's
torque with the sticking feet held by their constraint forces (open loop, and held on
the plan by a stiff feedback on the joints), then the flight (``check/planar_flight.py``).

What the rail's check measures (the height's error, the ground pull, the torque beyond
the envelope, the feedback's work) is measured here the same way, over all feet; and
besides: the feet's friction (the largest ``|Fx|/Fz`` and how far any sample leaves the
cone, over the weight), how far any point of the body or a knee goes below the ground,
and the energy audit (the motors' work against the mechanical energy gained: the held
feet and locked coordinates do no work).
"""

from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from actuopt.check.planar_flight import flight_replay, planar_rule
from actuopt.check.resimulate import CVODES_OPTIONS, _gave_up, _relative_error
from actuopt.model.planar import constrained_dynamics, planar_parameters
from actuopt.motor import envelope_scales, envelope_slack
from actuopt.ocp.planar.task import planar_model

# A foot's friction ratio |Fx|/Fz counts where it carries at least this share of the weight.
LOADED_SHARE = 0.01


def phase_feet(phase, sequence) -> tuple[int, ...]:
    """The feet that stick in ``phase`` (the switching phase's by the plan's sequence)."""
    if not phase.switching:
        return phase.feet
    return (0,) if sequence >= 0.5 else (1,)


@functools.lru_cache(maxsize=32)
def _vector_field(legs, feet, frictionless, free):
    """(x, u, mp) -> (x', foot forces) of a stance phase."""
    model = planar_model(legs)
    n = model.n_coordinates
    x, u = ca.SX.sym("x", 2 * n), ca.SX.sym("u", 2 * legs)
    mp = ca.SX.sym("mp", len(planar_parameters(legs)))
    accel, force = constrained_dynamics(model, x[:n], x[n:], u, mp, feet, frictionless, free)
    return ca.Function("field", [x, u, mp], [ca.vertcat(x[n:], accel), force])


def _plan_cubic(s, h, start, end, n):
    """The planned joint angles and rates inside an interval: the cubic Hermite curve
    through its ends' coordinates and rates (``start``, ``end``: full states)."""
    q0, v0, q1, v1 = start[:n], start[n:], end[:n], end[n:]
    angle = ((2 * s**3 - 3 * s**2 + 1) * q0 + (s**3 - 2 * s**2 + s) * h * v0
             + (3 * s**2 - 2 * s**3) * q1 + (s**3 - s**2) * h * v1)
    rate = ((6 * s**2 - 6 * s) * (q0 - q1) / h + (3 * s**2 - 4 * s + 1) * v0
            + (3 * s**2 - 2 * s) * v1)
    return angle, rate


@functools.lru_cache(maxsize=32)
def _phase_integrator(legs, feet, frictionless, free, intervals, tracked):
    """All intervals of a phase in one call: (x0, per-interval parameters) -> (end states,
    middle states, quadratures). Open loop the torque is linear in each interval; tracked,
    a feedback critically damped at ``bandwidth`` in the joints' own inertia holds the
    joint angles on the plan. Quadratures: the feedback's net work, the planned torques'
    gross work, and the motors' work (plan and feedback)."""
    model = planar_model(legs)
    n, nj = model.n_coordinates, 2 * legs
    field = _vector_field(legs, feet, frictionless, free)
    x, s, h = ca.SX.sym("x", 2 * n), ca.SX.sym("s"), ca.SX.sym("h")
    u0, u1 = ca.SX.sym("u0", nj), ca.SX.sym("u1", nj)
    mp = ca.SX.sym("mp", len(planar_parameters(legs)))
    planned = u0 + s * (u1 - u0)
    speed = model.joint_speed(x[n:])
    inputs = [u0, u1, h, mp]
    torque, feedback = planned, ca.SX.zeros(nj)
    if tracked:
        start, end, bandwidth = ca.SX.sym("a", 2 * n), ca.SX.sym("b", 2 * n), ca.SX.sym("w")
        angle, rate = _plan_cubic(s, h, start, end, n)
        joints = list(range(3, n))
        inertia = model.mass_matrix(x[:n], mp)[joints, joints]
        push = ca.mtimes(inertia, bandwidth**2 * (angle[3:] - x[3:n])
                         + 2 * bandwidth * (rate[3:] - x[n + 3:]))
        actuation = ca.jacobian(model.actuation(u0)[3:], u0)
        feedback = ca.solve(actuation, push)
        torque = planned + feedback
        inputs = [u0, u1, h, start, end, bandwidth, mp]
    rate_of = h * field(x, torque, mp)[0]
    quad = h * ca.vertcat(ca.dot(feedback, speed), ca.sum1(ca.fabs(planned * speed)),
                          ca.dot(torque, speed))
    dae = {"x": x, "t": s, "p": ca.vertcat(*inputs), "ode": rate_of, "quad": quad}
    step = ca.integrator("planar_interval", "cvodes", dae, 0.0, [0.5, 1.0], CVODES_OPTIONS)
    x0, p = ca.MX.sym("x0", 2 * n), ca.MX.sym("p", step.size1_in("p"))
    out = step(x0=x0, p=p)
    torque_fn = ca.Function("torque", [x, s, ca.vertcat(*inputs)], [torque])
    one = ca.Function("step", [x0, p], [out["xf"][:, 1], out["xf"][:, 0], out["qf"][:, 1]])
    return one.mapaccum("phase", intervals), torque_fn


def _profile(tr, raw):
    """Per phase: its interval lengths and node indices (the torque is linear between nodes)."""
    durations = np.ravel(raw.extra["durations"])
    out = []
    for k, count in enumerate(tr.phase_intervals):
        first, _ = tr.phase_span(k)
        h = np.diff(tr.fractions(k)) * durations[k]
        out.append((first, count, h))
    return out


def _replay(tr, raw, p, tracked: bool, bandwidth: float) -> dict:
    """One replay through every phase: states at the interval ends and middles, the
    torque there, the feet's forces, and the quadratures."""
    task = tr.task
    mp = np.asarray(task.model_parameters(p), float)
    sequence = float(np.ravel(raw.extra.get("sequence", [1.0]))[0])
    x = np.asarray(raw.states[:, 0], float)
    samples = {"ends": [], "middles": [], "torque_ends": [], "torque_middles": [],
               "forces_ends": [], "forces_middles": [], "steps": []}
    work = np.zeros(3)
    for k, (first, count, h) in enumerate(_profile(tr, raw)):
        feet = phase_feet(tr.phase_list[k], sequence)
        key = (task.legs, feet, task.frictionless, task.free_coordinates, count)
        integrate, torque_fn = _phase_integrator(*key, tracked)
        u = np.asarray(raw.controls[:, first:first + count + 1], float)
        columns = [u[:, :-1], u[:, 1:], h[None, :]]
        if tracked:
            plan = np.asarray(raw.states[:, first:first + count + 1], float)
            columns += [plan[:, :-1], plan[:, 1:], np.full((1, count), bandwidth)]
        columns.append(np.repeat(mp[:, None], count, axis=1))
        inputs = np.vstack(columns)
        ends, middles, quad = (np.asarray(v) for v in integrate(x, inputs))
        field = _vector_field(task.legs, feet, task.frictionless, task.free_coordinates)
        for name, states, s in (("ends", ends, 1.0), ("middles", middles, 0.5)):
            torque = np.asarray(torque_fn.map(count)(states, s, inputs))
            forces = np.asarray(field.map(count)(states, torque, np.repeat(
                mp[:, None], count, axis=1))[1])
            samples[name].append(states)
            samples[f"torque_{name}"].append(torque)
            samples[f"forces_{name}"].append(_by_foot(forces, feet, task))
        samples["steps"].append(h)
        work += quad.sum(axis=1)
        x = ends[:, -1]
    out = {key: np.hstack(value) for key, value in samples.items()}
    out["work"], out["final"] = work, x
    return out


def _by_foot(forces, feet, task) -> np.ndarray:
    """Forces (rows of the sticking feet) laid out as (Fx, Fz) for every leg."""
    rows = 1 if task.frictionless else 2
    out = np.zeros((2 * task.legs, forces.shape[1]))
    for j, i in enumerate(feet):
        if rows == 1:
            out[2 * i + 1] = forces[j]
        else:
            out[2 * i: 2 * i + 2] = forces[2 * j: 2 * j + 2]
    return out


def force_figures(forces, steps, mu: float, weight: float) -> dict:
    """From each leg's (Fx, Fz) samples (standing for ``steps`` s each): the ground pull
    (negative over positive normal impulse), the smallest normal force, the largest
    ``|Fx|/Fz`` where a foot carries at least ``LOADED_SHARE`` of the weight, and the
    largest cone excess ``|Fx| - mu Fz`` over the weight (0 inside every cone)."""
    fx, fz = forces[0::2], forces[1::2]
    pushed = float(np.sum(np.maximum(fz, 0) * steps))
    pulled = float(np.sum(np.maximum(-fz, 0) * steps))
    loaded = fz > LOADED_SHARE * weight
    ratio = float(np.max(np.abs(fx[loaded]) / fz[loaded])) if loaded.any() else 0.0
    excess = max(0.0, float(np.max(np.abs(fx) - mu * fz)) / weight)
    return {"ground_pull": pulled / pushed if pushed > 0 else math.inf,
            "min_ground_force": float(fz.min()), "friction_ratio": ratio,
            "cone_excess": excess, "normal_deficit": max(0.0, float(-fz.min()) / weight)}


def lowest_point(task, states, p) -> float:
    """The lowest of the body's corners and the knees over ``states`` [m]."""
    model, n = task.model, task.model.n_coordinates
    points = np.asarray(model.points.map(states.shape[1])(
        states[:n], np.asarray(task.model_parameters(p), float)))
    per = 3 * task.legs + 4
    rows = [3 * i + 1 for i in range(task.legs)] + [3 * task.legs + c for c in range(4)]
    return float(min(points[1, r::per].min() for r in rows))


def envelope_excess(task, states, torque, p, steps) -> tuple[float, float]:
    """The largest relative envelope violation of each real motor (its share ``1/pair``
    of the joint torque) and the torque impulse beyond the torque limits and the line over
    the whole (the rail's :func:`actuopt.check.rule.envelope_excess`, per motor)."""
    motor, n = task.motor, task.model.n_coordinates
    pair = float(task.unpack(p)["pair"])
    speeds = np.asarray(task.model.joint_speed.map(states.shape[1])(states[n:]))
    worst, beyond, total = 0.0, 0.0, 0.0
    for j, gear in enumerate(task.gears(p)):
        gear = float(gear)
        slacks = [np.asarray(s, float).ravel() for s in envelope_slack(
            torque[j] / pair, speeds[j], gear, motor.saturation_torque, motor.free_speed,
            motor.line_intercept, motor.line_slope, task.envelope)]
        scales = envelope_scales(gear, motor, len(slacks))
        worst = max(worst, max(float(np.max(-s / c)) for s, c in zip(slacks, scales)))
        torque_slacks = np.vstack(slacks[:2] + slacks[4:])
        beyond += float(np.sum(np.maximum(-torque_slacks.min(axis=0), 0) * steps))
        total += float(np.sum(np.abs(torque[j] / pair) * steps))
    return worst, beyond / total if total > 0 else math.inf


def _figures(task, replay, p, prefix, planned, with_middles=True) -> dict:
    mu, weight = task.config.ground.friction, task.weight(p)
    steps = replay["steps"]
    if with_middles:
        forces = np.hstack([replay["forces_ends"], replay["forces_middles"]])
        steps = np.tile(steps / 2, 2)
        states = np.hstack([replay["ends"], replay["middles"]])
    else:
        forces, states = replay["forces_ends"], replay["ends"]
    figures = force_figures(forces, steps, mu, weight)
    height = task.height(replay["final"], p)
    out = {f"{prefix}_{key}": value for key, value in figures.items()}
    out.update({f"{prefix}_height": height, f"{prefix}_error": _relative_error(planned, height),
                f"{prefix}_lowest_point": lowest_point(task, states, p),
                f"{prefix}_final_state": replay["final"]})
    return out


def resimulate_planar(task, tr, raw, p, bandwidth: float | None = None) -> dict:
    """Both replays of a planar plan, the flight, and the verdict: the keys of the rail's
    :func:`actuopt.check.resimulate.resimulate` and the floating base's own."""
    if bandwidth is None:
        bandwidth = task.config.solver.tracking_bandwidth
    planned = task.height(raw.states[:, -1], p)
    nan = math.nan
    out = {"resim_status": "ok", "tracked_status": "ok", "feedback_energy": nan,
           "feedback_envelope_excess": nan, "torque_outside_envelope": nan}
    for prefix in ("resim", "tracked"):
        for key in ("height", "error", "min_ground_force", "ground_pull", "friction_ratio",
                    "cone_excess", "normal_deficit", "lowest_point"):
            out[f"{prefix}_{key}"] = nan
    replays = {}
    for prefix, tracked in (("resim", False), ("tracked", True)):
        try:
            replay = _replay(tr, raw, p, tracked, bandwidth)
        except RuntimeError as exc:
            out[f"{prefix}_status"] = _gave_up(exc)
            continue
        if not np.all(np.isfinite(replay["final"])):
            out[f"{prefix}_status"] = "non-finite state"
            continue
        replays[prefix] = replay
        out.update(_figures(task, replay, p, prefix, planned, with_middles=not tracked))
    if "tracked" in replays:
        replay = replays["tracked"]
        feedback, gross, motor = replay["work"]
        out["feedback_energy"] = abs(feedback) / gross if gross > 0 else math.inf
        out["feedback_envelope_excess"], out["torque_outside_envelope"] = envelope_excess(
            task, replay["ends"], replay["torque_ends"], p, replay["steps"])
        out["energy"] = _audit(task, raw, replay, p, motor)
    out.update(flight_replay(task, replays, p))
    out.update(planar_rule(task.config, out))
    out.setdefault("energy", _audit(task, raw, None, p, nan))
    return out


def _audit(task, raw, replay, p, work) -> dict:
    """The motors' work against the mechanical energy gained (no losses on this base)."""
    nan = math.nan
    out = {"motor_work_j": nan, "mechanical_energy_gain_j": nan, "gear_loss_j": 0.0,
           "friction_loss_j": 0.0, "loss_j": 0.0, "audit_error": nan}
    if replay is None:
        return out
    n, mp = task.model.n_coordinates, np.asarray(task.model_parameters(p), float)
    x0, x1 = np.asarray(raw.states[:, 0], float), replay["final"]
    gain = float(task.model.energy(x1[:n], x1[n:], mp) - task.model.energy(x0[:n], x0[n:], mp))
    out.update(motor_work_j=float(work), mechanical_energy_gain_j=gain,
               audit_error=abs(work - gain) / abs(work) if work else nan)
    return out
