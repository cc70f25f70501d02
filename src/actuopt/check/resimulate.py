"""The check by simulation: re-simulating a solution open loop and held on its plan."""

from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from actuopt.check.rule import admissible_errors, check_note, envelope_excess, ground_pull
from actuopt.model import PARAMETERS
from actuopt.model.gearbox import LOSS_KEYS, reflected_torque_for
from actuopt.model.gearbox import smooth_friction_torque, smooth_joint_torque
from actuopt.errors import raise_if_interrupted
from actuopt.check.exact_replay import energy_audit, exact_replay, loss_columns
from actuopt.ocp.task import JumpTask
from actuopt.ocp.task import leg_model
from actuopt.ocp.parameters import model_values

RTOL, ATOL = 1e-10, 1e-10
# CVODES with Adams steps and fixed-point iteration: these stance dynamics are not stiff
# (nor is the tracked replay's feedback over a mesh interval), and a replay is faster
# than with the default BDF and Newton steps, to the same digits.
CVODES_OPTIONS = {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 100000,
                  "linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional"}
LOSSY_CVODES_OPTIONS = {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 100000}
# The tracked replay's widths of the gearbox's switches: joint speed [rad/s], motor power [W].
TRACKED_SWITCH_WIDTHS = (1e-3, 1e-2)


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
                         CVODES_OPTIONS)


@functools.lru_cache(maxsize=16)
def _stance_integrator(dof: int, convention: str, intervals: int) -> ca.Function:
    """All intervals in sequence, in one call: (x0, per-interval parameters) -> states."""
    step = _interval_integrator(dof, convention)
    x0 = ca.MX.sym("x0", leg_model(dof, convention).n_state)
    p = ca.MX.sym("p", step.size1_in("p"))
    out = step(x0=x0, p=p)["xf"]
    end_middle = ca.Function("step", [x0, p], [out[:, 1], out[:, 0]])
    return end_middle.mapaccum("stance", intervals)


@functools.lru_cache(maxsize=16)
def _tracking_terms(dof: int, convention: str, lossy: bool = False) -> dict:
    """The tracked replay's symbols and expressions (see :func:`_tracking_integrator`).
    ``lossy``: the planned torques reach the joints through the gearbox losses (their
    values follow the model's parameters, ``LOSS_KEYS`` by joint), with the switches
    nearly exact (``TRACKED_SWITCH_WIDTHS``: with the exact ones a joint the feedback
    holds near rest chatters across ``w = 0`` and stalls the integrator; the open-loop
    replay is the exact one), and ``reflected`` is the reflected motor torque of the
    tracked joint torque."""
    model, n = leg_model(dof, convention), dof
    x = ca.SX.sym("x", model.n_state)
    s = ca.SX.sym("s")
    u_start, u_end = ca.SX.sym("u_start", n), ca.SX.sym("u_end", n)
    h = ca.SX.sym("h")
    plan_start, plan_end = ca.SX.sym("plan_start", 2 * n), ca.SX.sym("plan_end", 2 * n)
    bandwidth = ca.SX.sym("bandwidth")
    mp = ca.SX.sym("mp", len(PARAMETERS))
    q0, v0, q1, v1 = plan_start[:n], plan_start[n:], plan_end[:n], plan_end[n:]
    planned_angle = ((2 * s**3 - 3 * s**2 + 1) * q0 + (s**3 - 2 * s**2 + s) * h * v0
                     + (3 * s**2 - 2 * s**3) * q1 + (s**3 - s**2) * h * v1)
    planned_rate = ((6 * s**2 - 6 * s) * (q0 - q1) / h + (3 * s**2 - 4 * s + 1) * v0
                    + (3 * s**2 - 2 * s) * v1)
    angle_error, rate_error = planned_angle - x[:n], planned_rate - x[n:]
    inertia = model.mass_matrix(x[:n], mp)[0]
    u = ca.SX.sym("u", n)
    actuation = ca.jacobian(model.actuation(u), u)  # constant: generalized forces = A u
    feedback = ca.solve(actuation, ca.mtimes(inertia, bandwidth**2 * angle_error
                                             + 2 * bandwidth * rate_error))
    if not lossy:
        torque = u_start + s * (u_end - u_start) + feedback
        parameters = ca.vertcat(u_start, u_end, h, plan_start, plan_end, bandwidth, mp)
        powers = ca.vertcat(ca.dot(torque, model.joint_speed(x)), 0, 0)
        return {"model": model, "x": x, "s": s, "h": h, "p": parameters, "mp": mp,
                "torque": torque, "feedback": feedback, "reflected": torque, "powers": powers}
    losses = ca.SX.sym("losses", len(LOSS_KEYS) * n)
    values = [losses[k * n:(k + 1) * n] for k in range(len(LOSS_KEYS))]
    speed, planned = model.joint_speed(x), u_start + s * (u_end - u_start)
    joint = [[v[j] for v in values] for j in range(n)]
    torque = ca.vertcat(*[smooth_joint_torque(planned[j], speed[j], *joint[j],
                                              *TRACKED_SWITCH_WIDTHS)
                          for j in range(n)]) + feedback
    reflected = ca.vertcat(*[reflected_torque_for(torque[j], speed[j], *joint[j])
                             for j in range(n)])
    parameters = ca.vertcat(u_start, u_end, h, plan_start, plan_end, bandwidth, mp, losses)
    # The energy audit's powers: motor, gear loss, friction loss (see simulate_losses).
    friction = ca.vertcat(*[smooth_friction_torque(speed[j], joint[j][2], joint[j][3],
                                                   TRACKED_SWITCH_WIDTHS[0])
                            for j in range(n)])
    powers = ca.vertcat(ca.dot(reflected, speed), ca.dot(reflected - torque - friction, speed),
                        ca.dot(friction, speed))
    return {"model": model, "x": x, "s": s, "h": h, "p": parameters, "mp": mp,
            "torque": torque, "feedback": feedback, "reflected": reflected, "powers": powers}


@functools.lru_cache(maxsize=16)
def _tracking_integrator(dof: int, convention: str, intervals: int,
                         lossy: bool = False) -> ca.Function:
    """The stance under the solution's torque plus a feedback holding it on its plan.

    Within each interval the planned angles are the cubic Hermite polynomial through the
    node angles and rates (a Hermite-Simpson solution's own interpolant), and the feedback
    is critically damped at ``bandwidth`` rad/s in the leg's own inertia,
    ``A u_fb = M (bandwidth**2 e + 2 bandwidth e')``, so that one bandwidth suits every gear
    ratio. Two quadratures: the feedback's net work (what decides the energy at takeoff, and
    so the height), and the work of the planned torques counted gross, joint by joint
    (a weak leg may end its stance with less energy than it started with); then the
    energy audit's three (motor work, gear loss, friction loss).
    Returns (x0, per-interval parameters) -> (interval end states, work per interval).
    """
    terms = _tracking_terms(dof, convention, lossy)
    model, x, h, n = terms["model"], terms["x"], terms["h"], dof
    torque, feedback = terms["torque"], terms["feedback"]
    speed = model.joint_speed(x)
    dae = {"x": x, "t": terms["s"], "p": terms["p"],
           "ode": h * ca.vertcat(x[n:], model.acceleration(x, torque, terms["mp"])),
           "quad": h * ca.vertcat(ca.dot(feedback, speed),
                                  ca.sum1(ca.fabs((torque - feedback) * speed)),
                                  terms["powers"])}
    # With losses the narrow switches make the vector field stiff: implicit steps (BDF,
    # Newton) get through them where functional iteration stalls.
    step = ca.integrator("tracked_interval", "cvodes", dae, 0.0, 1.0,
                         LOSSY_CVODES_OPTIONS if lossy else CVODES_OPTIONS)
    x0 = ca.MX.sym("x0", model.n_state)
    p = ca.MX.sym("p", step.size1_in("p"))
    out = step(x0=x0, p=p)
    return ca.Function("step", [x0, p], [out["xf"], out["qf"]]).mapaccum("tracked", intervals)


@functools.lru_cache(maxsize=16)
def _tracked_torque(dof: int, convention: str, lossy: bool = False) -> ca.Function:
    """(state, interval fraction s, per-interval parameters) -> the tracked replay's joint
    torque and its reflected motor torque (the same without losses)."""
    terms = _tracking_terms(dof, convention, lossy)
    return ca.Function("tracked_torque", [terms["x"], terms["s"], terms["p"]],
                       [terms["torque"], terms["reflected"]])


def _torque_profile(transcription, raw):
    """Interval ends and the torque just inside them (every transcription's torque is
    constant or linear within an interval; a zero-order hold keeps its own value)."""
    stance = raw.stance_time
    edges = transcription.node_fractions() * stance
    inset = 1e-9 * np.diff(edges)
    u_start = transcription.control_at(edges[:-1] + inset, raw.controls, stance)
    u_end = transcription.control_at(edges[1:] - inset, raw.controls, stance)
    return edges, u_start, u_end


def _relative_error(planned: float, simulated: float) -> float:
    if simulated > 0:
        return float(abs(planned - simulated) / simulated)
    return 0.0 if planned == 0 else math.inf


def resimulate(task: JumpTask, transcription, raw, parameters,
               bandwidth: float | None = None) -> dict:
    """Check a solution by integrating the stance dynamics under its torque profile.

    Two replays, each with an adaptive integrator (CVODES, restarted at every mesh
    interval, where the interpolated torque may have a kink or jump):

    * open loop: the torque profile alone. Returns the re-simulated height, the relative
      error of the optimizer's height against it, and the smallest ground force met at
      the interval ends and middles (negative: the foot would have left early).
    * tracked: the torque profile plus a stiff feedback onto the planned trajectory
      (see :func:`_tracking_integrator`). Deep crouches are open-loop unstable: a
      deviation of 1e-6 grows a million-fold by takeoff, so an open-loop replay
      magnifies the mesh's small errors into large ones. With feedback the replay
      follows the plan, and what the check then measures is how much work the feedback
      had to add: a plan the true dynamics cannot follow (one that invents energy
      between the nodes) needs a lot; a consistent plan needs almost none.

    ``check_error`` is what the sweep's accuracy bound applies to: the smaller error of
    the replays that may pass a design (:func:`admissible_errors`; the tracked replay's
    error is the larger of its height error and the feedback's share of the work), NaN
    if neither may; ``passed_by`` names the replay that passed (the one of the smaller
    error), or is empty. ``bandwidth`` [rad/s] defaults to ``solver.tracking_bandwidth``.
    """
    if bandwidth is None:
        bandwidth = task.config.solver.tracking_bandwidth
    mp = model_values(parameters)
    edges, u_start, u_end = _torque_profile(transcription, raw)
    intervals = len(edges) - 1
    # Per-interval inputs both replays share: the torque at the ends, the length, the model.
    profile = [u_start, u_end, np.diff(edges)[None, :]]
    model_columns = np.repeat(mp[:, None], intervals, axis=1)
    x0 = np.asarray(raw.states[:, 0], float)
    planned = task.height(raw.states[:, -1], parameters)
    if task.lossless:
        out = _open_loop(task, x0, profile, model_columns, planned, parameters)
    else:  # the open-loop replay with the exact switches
        replay = exact_replay(task, x0, edges, u_start, u_end, parameters)
        out = _exact_open_loop(task, replay, profile, model_columns, planned, parameters)
        model_columns = np.vstack([model_columns, loss_columns(task, parameters, intervals)])
    plan = np.asarray(raw.states, float)
    out.update(_tracked(task, x0, profile + [plan[:, :-1], plan[:, 1:],
                                             np.full((1, intervals), float(bandwidth))],
                        model_columns, planned, parameters))
    errors = admissible_errors(task.config, out)
    out["check_error"] = min(errors.values()) if errors else math.nan
    passing = {name: e for name, e in errors.items() if e <= task.config.solver.accuracy}
    out["passed_by"] = min(passing, key=passing.get) if passing else ""
    out["check_note"] = check_note(task.config, out)
    out["energy"] = energy_audit(task, x0, out.pop("tracked_replay", {}), parameters)
    return out


def _exact_open_loop(task, replay, profile, model_columns, planned, parameters) -> dict:
    """The open-loop replay's figures from the exact replay of a design with losses."""
    out = {"resim_height": math.nan, "resim_error": math.nan,
           "resim_min_ground_force": math.nan, "resim_ground_pull": math.nan,
           "resim_status": replay["status"]}
    if replay["status"] != "ok":
        return out
    ends, middles = replay["ends"], replay["middles"]
    if not np.all(np.isfinite(ends[:, -1])):
        out["resim_status"] = "non-finite state"
        return out
    intervals = model_columns.shape[1]
    forces = np.asarray(task.model.ground_force.map(2 * intervals)(
        np.hstack([ends, middles]), np.hstack([replay["torque_ends"], replay["torque_middles"]]),
        model_columns[:, 0])).ravel()
    height = task.height(ends[:, -1], parameters)
    steps = np.tile(profile[2].ravel() / 2, 2)
    out.update(resim_height=height, resim_error=_relative_error(planned, height),
               resim_min_ground_force=float(forces.min()),
               resim_ground_pull=ground_pull(forces, steps), resim_final_state=ends[:, -1])
    return out


def _gave_up(exc: RuntimeError) -> str:
    """The integrator's reason for giving up (e.g. a diverging state), one short line
    (an interrupt is raised on, not recorded)."""
    raise_if_interrupted()
    return str(exc).splitlines()[-1][:200]


def _open_loop(task, x0, profile, model_columns, planned, parameters) -> dict:
    nan = math.nan
    out = {"resim_height": nan, "resim_error": nan, "resim_min_ground_force": nan,
           "resim_ground_pull": nan, "resim_status": "ok"}
    u_start, u_end, _ = profile
    intervals = model_columns.shape[1]
    integrate = _stance_integrator(task.dof, task.convention, intervals)
    try:
        ends, middles = (np.asarray(v) for v in integrate(x0, np.vstack(profile + [model_columns])))
    except RuntimeError as exc:
        out["resim_status"] = _gave_up(exc)
        return out
    if not np.all(np.isfinite(ends[:, -1])):
        out["resim_status"] = "non-finite state"
        return out
    force = task.model.ground_force.map(2 * intervals)
    forces = np.asarray(force(np.hstack([ends, middles]),
                              np.hstack([u_end, 0.5 * (u_start + u_end)]),
                              model_columns[:, 0])).ravel()
    height = task.height(ends[:, -1], parameters)
    steps = np.tile(profile[2].ravel() / 2, 2)  # each end and middle stands for half an interval
    out.update(resim_height=height, resim_error=_relative_error(planned, height),
               resim_min_ground_force=float(forces.min()),
               resim_ground_pull=ground_pull(forces, steps), resim_final_state=ends[:, -1])
    return out


def _tracked(task, x0, inputs, model_columns, planned, parameters) -> dict:
    nan = math.nan
    out = {"tracked_status": "ok", "tracked_height": nan, "tracked_error": nan,
           "feedback_energy": nan, "tracked_min_ground_force": nan, "tracked_ground_pull": nan,
           "feedback_envelope_excess": nan, "torque_outside_envelope": nan}
    intervals, lossy = model_columns.shape[1], not task.lossless
    integrate = _tracking_integrator(task.dof, task.convention, intervals, lossy)
    columns = np.vstack(inputs + [model_columns])  # with losses: their values last
    try:
        ends, work = integrate(x0, columns)
    except RuntimeError as exc:
        out["tracked_status"] = _gave_up(exc)
        return out
    ends, work = np.asarray(ends), np.asarray(work).sum(axis=1)
    if not (np.all(np.isfinite(ends[:, -1])) and np.all(np.isfinite(work))):
        out["tracked_status"] = "non-finite state"
        return out
    height = task.height(ends[:, -1], parameters)
    feedback_work, planned_work = work[:2]
    share = abs(feedback_work) / planned_work if planned_work > 0 else math.inf
    # What the held leg did at the interval ends: its torque (plan plus feedback), the
    # ground force under it, and how far that torque leaves the motor envelope.
    torque, reflected = (np.asarray(v) for v in _tracked_torque(
        task.dof, task.convention, lossy).map(intervals)(ends, np.ones((1, intervals)), columns))
    forces = np.asarray(task.model.ground_force.map(intervals)(
        ends, torque, model_values(parameters)))
    steps = np.asarray(inputs[2]).ravel()
    worst, outside = envelope_excess(task, ends, reflected, parameters, steps)
    out.update(tracked_height=height, tracked_error=_relative_error(planned, height),
               feedback_energy=float(share), tracked_min_ground_force=float(forces.min()),
               tracked_ground_pull=ground_pull(forces.ravel(), steps),
               feedback_envelope_excess=worst, torque_outside_envelope=outside)
    out["tracked_replay"] = {"status": "ok", "ends": ends, "motor_work": float(work[2]),
                             "gear_loss": float(work[3]), "friction_loss": float(work[4])}
    return out
