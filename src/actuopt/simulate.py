"""Checks by simulation: re-simulating a solution, and the bang-bang oracle."""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from actuopt.model import GRAVITY, PARAMETERS
from actuopt.motor import max_torque_at_speed
from actuopt.task import TASK_PARAMETERS, JumpTask
from actuopt.task.jump import leg_model

RTOL, ATOL = 1e-10, 1e-10


def _interval_integrator(dof: int, convention: str):
    """One mesh interval of the stance dynamics under a torque linear in time.

    Time is scaled to ``s`` in [0, 1] over the interval of length ``h``, the torque runs
    from ``u_start`` to ``u_end``. CVODES (adaptive, rtol = atol = 1e-10), reporting the
    state at the interval's middle and end.
    """
    model, n = leg_model(dof, convention), dof
    x = ca.SX.sym("x", model.n_state)
    s = ca.SX.sym("s")
    u_start, u_end = ca.SX.sym("u_start", n), ca.SX.sym("u_end", n)
    h = ca.SX.sym("h")
    mp = ca.SX.sym("mp", len(PARAMETERS))
    torque = u_start + s * (u_end - u_start)
    rate = h * ca.vertcat(x[n:], model.acceleration(x, torque, mp))
    dae = {"x": x, "t": s, "p": ca.vertcat(u_start, u_end, h, mp), "ode": rate}
    return ca.integrator("interval", "cvodes", dae, 0.0, [0.5, 1.0],
                         {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 100000})


@functools.lru_cache(maxsize=16)
def _stance_integrator(dof: int, convention: str, intervals: int) -> ca.Function:
    """All intervals in sequence, in one call: (x0, per-interval parameters) -> states."""
    step = _interval_integrator(dof, convention)
    x0 = ca.MX.sym("x0", leg_model(dof, convention).n_state)
    p = ca.MX.sym("p", step.size1_in("p"))
    out = step(x0=x0, p=p)["xf"]
    middle_end = ca.Function("step", [x0, p], [out[:, 1], out[:, 0]])
    return middle_end.mapaccum("stance", intervals)


def resimulate(task: JumpTask, transcription, raw, parameters) -> dict:
    """Integrate the stance dynamics under the solution's own torque profile.

    The integration restarts at every mesh interval, where the interpolated torque may
    have a kink or jump (every transcription's torque is constant or linear within an
    interval). Returns the re-simulated height, the relative error of the optimizer's
    height against it, and the smallest ground force met at the interval ends and
    middles (negative means the foot would have left the ground early).
    """
    stance = raw.stance_time
    model, mp = task.model, np.asarray(parameters[: len(PARAMETERS)], float)
    edges = transcription.node_fractions() * stance
    intervals = len(edges) - 1
    # Torque just inside each interval's ends: a zero-order hold keeps its own value.
    inset = 1e-9 * np.diff(edges)
    u_start = transcription.control_at(edges[:-1] + inset, raw.controls, stance)
    u_end = transcription.control_at(edges[1:] - inset, raw.controls, stance)
    per_interval = np.vstack([u_start, u_end, np.diff(edges)[None, :],
                              np.repeat(mp[:, None], intervals, axis=1)])
    x0 = np.asarray(raw.states[:, 0], float)
    try:
        ends, middles = _stance_integrator(task.dof, task.convention, intervals)(
            x0, per_interval)
    except RuntimeError as exc:  # the integrator gave up (e.g. a diverging state)
        return {"resim_height": float("nan"), "resim_error": float("nan"),
                "resim_min_ground_force": float("nan"),
                "resim_status": str(exc).splitlines()[-1][:200]}
    ends, middles = np.asarray(ends), np.asarray(middles)
    force = model.ground_force.map(2 * intervals)
    forces = np.asarray(force(np.hstack([ends, middles]),
                              np.hstack([u_end, 0.5 * (u_start + u_end)]), mp)).ravel()
    x = ends[:, -1]
    if not np.all(np.isfinite(x)):
        return {"resim_height": float("nan"), "resim_error": float("nan"),
                "resim_min_ground_force": float("nan"), "resim_status": "non-finite state"}
    height = task.height(x, parameters)
    planned = task.height(raw.states[:, -1], parameters)
    error = abs(planned - height) / height if height > 0 else (0.0 if planned == 0 else np.inf)
    return {"resim_height": height, "resim_error": float(error),
            "resim_min_ground_force": float(forces.min()), "resim_status": "ok",
            "resim_final_state": x}


def bang_bang_jump(task: JumpTask, hip: float, samples: int = 4000) -> dict:
    """Exact optimum of the 1DoF jump without countermovement.

    Pushing with the largest feasible torque at every instant gives the highest speed
    at every angle (phase-plane trajectories cannot cross), so the best jump is this
    push, taking off at the instant of greatest height before a joint limit, the
    stance-time limit, or the foot leaving the ground (``F <= 0``) ends it.
    """
    if task.dof != 1:
        raise ValueError("the bang-bang oracle is for the 1DoF leg")
    parameters = task.parameters(hip)
    par = dict(zip(TASK_PARAMETERS, parameters))
    motor, model, mp = task.motor, task.model, parameters[: len(PARAMETERS)]

    def best_torque(x):
        speed = float(np.asarray(model.joint_speed(x)).ravel()[0])
        return np.array([float(max_torque_at_speed(speed, hip, motor, task.envelope))])

    def rhs(t, x):
        return np.concatenate([x[1:], np.asarray(model.acceleration(x, best_torque(x), mp)).ravel()])

    def at_limit(t, x):
        return par["thigh_max"] - x[0]
    at_limit.terminal = True

    def lifts_off(t, x):
        return float(model.ground_force(x, best_torque(x), mp))
    lifts_off.terminal = True

    x0 = np.array([par["start_thigh"], 0.0])
    end = par["max_stance_time"]
    sol = solve_ivp(rhs, (0, end), x0, method="DOP853", rtol=RTOL, atol=ATOL,
                    events=[at_limit, lifts_off], dense_output=True)
    t = np.linspace(0, sol.t[-1], samples)
    states = sol.sol(t)
    vz = np.array([float(model.com(states[:, i], mp)[3]) for i in range(samples)])
    heights = np.maximum(vz, 0) ** 2 / (2 * GRAVITY)
    best = int(np.argmax(heights))
    # Refine the takeoff instant around the best sample.
    lo, hi = t[max(best - 1, 0)], t[min(best + 1, samples - 1)]
    fine = np.linspace(lo, hi, 201)
    vz_fine = np.array([float(model.com(sol.sol(ti), mp)[3]) for ti in fine])
    h_fine = np.maximum(vz_fine, 0) ** 2 / (2 * GRAVITY)
    i = int(np.argmax(h_fine))
    return {"height": float(h_fine[i]), "takeoff_time": float(fine[i]),
            "takeoff_velocity": float(vz_fine[i])}
