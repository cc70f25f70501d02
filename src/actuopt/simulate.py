"""Checks by simulation: re-simulating a solution, and the bang-bang oracle."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from actuopt.model import GRAVITY, PARAMETERS
from actuopt.motor import max_torque_at_speed
from actuopt.task import TASK_PARAMETERS, JumpTask

RTOL, ATOL = 1e-10, 1e-10


def _stance_rhs(task: JumpTask, parameters, torque_of_t):
    model, mp = task.model, parameters[: len(PARAMETERS)]
    n = task.dof

    def rhs(t, x):
        u = torque_of_t(t)
        accel = np.asarray(model.acceleration(x, u, mp)).ravel()
        return np.concatenate([x[n:], accel])

    return rhs


def resimulate(task: JumpTask, transcription, raw, parameters) -> dict:
    """Integrate the stance dynamics under the solution's own torque profile.

    The integration restarts at every mesh interval, where the interpolated torque may
    have a kink or jump. Returns the re-simulated height, the relative error of the
    optimizer's height against it, and the smallest ground force met (negative means
    the foot would have left the ground early).
    """
    stance = raw.stance_time
    model, mp = task.model, parameters[: len(PARAMETERS)]
    edges = transcription.node_fractions() * stance
    x = np.asarray(raw.states[:, 0], float)
    min_force = np.inf
    for t0, t1 in zip(edges[:-1], edges[1:]):
        # Keep torque look-ups inside this interval, so that a zero-order hold uses its
        # own value even where the integrator evaluates at the interval's end.
        inset = 1e-9 * (t1 - t0)

        def torque(t, lo=t0 + inset, hi=t1 - inset):
            return transcription.control_at(min(max(t, lo), hi), raw.controls, stance)[:, 0]

        rhs = _stance_rhs(task, parameters, torque)
        sol = solve_ivp(rhs, (t0, t1), x, method="DOP853", rtol=RTOL, atol=ATOL,
                        first_step=t1 - t0, t_eval=[t0, 0.5 * (t0 + t1), t1])
        if not sol.success:
            return {"resim_height": float("nan"), "resim_error": float("nan"),
                    "resim_min_ground_force": float("nan"), "resim_status": sol.message}
        for i, ti in enumerate(sol.t):
            force = float(model.ground_force(sol.y[:, i], torque(ti), mp))
            min_force = min(min_force, force)
        x = sol.y[:, -1]
    height = task.height(x, parameters)
    planned = task.height(raw.states[:, -1], parameters)
    error = abs(planned - height) / height if height > 0 else (0.0 if planned == 0 else np.inf)
    return {"resim_height": height, "resim_error": float(error),
            "resim_min_ground_force": float(min_force), "resim_status": "ok",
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
