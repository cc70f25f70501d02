"""Solve one design: several starts, keep the best, check it by re-simulation."""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import OptimizeResult

from actuopt.config import Config
from actuopt.model import PARAMETERS
from actuopt.motor import envelope_slack
from actuopt.task import TASK_PARAMETERS, JumpTask
from actuopt.transcription import TRANSCRIPTIONS, Guess, RawSolution, Transcription
from actuopt.transcription.guess import initial_guess
from actuopt.simulate import resimulate


class JumpResult(OptimizeResult):
    """One solved design: its height, its checks, its time series.

    A subclass of :class:`scipy.optimize.OptimizeResult`; fields are attributes.
    ``success`` is False for a failed solve, and then ``height_m`` is NaN: a failure
    is never reported as a height.
    """

    def sample(self, name: str, t) -> np.ndarray:
        """Interpolate a stored time series (``angles``, ``torque``, ...) at times ``t``."""
        series = np.atleast_2d(self[name])
        return np.vstack([np.interp(t, self.t, row) for row in series])

    def summary_row(self) -> dict:
        return {k: self[k] for k in ROW_KEYS}


ROW_KEYS = ("hip_ratio", "knee_ratio", "height_m", "takeoff_velocity_mps", "stance_time_s",
            "status", "flags", "resim_height_m", "resim_error", "starts", "iterations",
            "solve_time_s", "best_start", "start_spread", "bang_bang_fraction",
            "foot_travel_m", "resim_min_ground_force_n", "tracked_height_m", "tracked_error",
            "feedback_energy", "check_error", "artefact")


_PROGRAMS: dict[tuple, Transcription] = {}


def transcription_for(config: Config) -> Transcription:
    """The built program for this configuration's structure, built once per process.

    Every number (gear ratios, masses, motor data, limits) is a parameter, so configs
    that differ only in numbers share one program.
    """
    task = JumpTask(config)
    key = task.structure()
    if key not in _PROGRAMS:
        _PROGRAMS[key] = TRANSCRIPTIONS[config.task.transcription](task, config.task.intervals)
    return _PROGRAMS[key]


class DesignSolver:
    """Solves designs of one configuration, reusing its built program."""

    def __init__(self, config: Config):
        self.config = config
        self.transcription = transcription_for(config)
        self.task = JumpTask(config)  # this config's numbers; the program is shared

    def attempts(self, hip, knee=None, warm: tuple[Guess, ...] = (),
                 kinds: tuple[str, ...] | None = None) -> list[RawSolution]:
        """Cold solves from each start in ``kinds`` (default: the configured ones), then
        a warm solve from each guess in ``warm``."""
        p = self.task.parameters(hip, knee)
        tr = self.transcription
        kinds = self.config.solver.starts if kinds is None else kinds
        runs = [tr.solve(p, initial_guess(kind, tr, p)) for kind in kinds]
        runs += [tr.solve(p, guess) for guess in warm]
        return runs

    def solve(self, hip, knee=None, warm: tuple[Guess, ...] = ()) -> tuple[JumpResult, RawSolution | None]:
        started = time.perf_counter()
        runs = self.attempts(hip, knee, warm)
        result, best = self.assess(hip, knee, runs)
        result["solve_time_s"] = time.perf_counter() - started
        return result, best

    def assess(self, hip, knee, runs: list[RawSolution], check: bool = True
               ) -> tuple[JumpResult, RawSolution | None]:
        """Pick the best successful run and build its result, checked unless ``check``
        is False (a sweep checks each design once, when its solution is final)."""
        task = self.task
        knee_ratio = knee if task.dof == 2 else float("nan")
        p = task.parameters(hip, knee)
        good = [r for r in runs if usable(r)]
        heights = {}
        for r in good:
            heights[r.start] = max(heights.get(r.start, -1.0), task.height(r.states[:, -1], p))
        base = dict(hip_ratio=float(hip), knee_ratio=float(knee_ratio), starts=len(runs),
                    iterations=int(sum(max(r.iterations, 0) for r in runs)),
                    solve_time_s=float(sum(r.solve_time for r in runs)),
                    start_heights=heights, artefact="", **UNCHECKED)
        if not good:
            statuses = sorted({r.status for r in runs})
            return failed_design(status="failed: " + ", ".join(statuses),
                                 message="no start converged", **base), None
        best = max(good, key=lambda r: r.objective)
        height = task.height(best.states[:, -1], p)
        spread = start_spread(heights, height)
        result = JumpResult(success=True, status=best.status, message="solved",
                            height_m=height,
                            takeoff_velocity_mps=float(task.takeoff_velocity(best.states[:, -1], p)),
                            stance_time_s=best.stance_time, best_start=best.start,
                            start_spread=float(spread), **base)
        result.update(time_series(self.transcription, best, p))
        result.update(design_flags(self.config, result))
        if check:
            self.check(result, best)
        return result, best

    def check(self, result: JumpResult, raw: RawSolution) -> JumpResult:
        """Re-simulate a successful result's solution (both replays) and record the
        check's fields in ``result``."""
        check = resimulate(self.task, self.transcription, raw,
                           self.task.parameters(*design_ratios(result)))
        result.update({field: check[name] for field, name in CHECK_FIELDS.items()})
        return result


def design_ratios(result: JumpResult) -> tuple[float, float | None]:
    """A result's gear ratios as the solver takes them: ``(hip, knee)``, knee None for a
    1DoF leg (whose results carry a NaN knee ratio)."""
    knee = result["knee_ratio"]
    return result["hip_ratio"], None if math.isnan(knee) else knee


def failed_design(**fields) -> JumpResult:
    """A design without a solution: no height, and every field a solved design has
    (``fields`` gives its grid point, status, message and counts)."""
    nan = math.nan
    return JumpResult(success=False, height_m=nan, takeoff_velocity_mps=nan,
                      stance_time_s=nan, flags="failed", best_start="", start_spread=nan,
                      bang_bang_fraction=nan, foot_travel_m=nan, **fields)


def usable(run: RawSolution) -> bool:
    """Whether a run counts as solved: converged, with finite states."""
    return run.success and bool(np.all(np.isfinite(run.states)))


# Result field -> the key of simulate.resimulate's answer it comes from.
CHECK_FIELDS = {"resim_height_m": "resim_height", "resim_error": "resim_error",
                "resim_min_ground_force_n": "resim_min_ground_force",
                "tracked_height_m": "tracked_height", "tracked_error": "tracked_error",
                "feedback_energy": "feedback_energy", "check_error": "check_error"}
UNCHECKED = dict.fromkeys(CHECK_FIELDS, math.nan)


def start_spread(heights: dict, height: float) -> float:
    """Relative spread of the best heights the starts reached (0: they agree)."""
    return float((max(heights.values()) - min(heights.values())) / max(height, 1e-12))


def time_series(tr: Transcription, raw: RawSolution, p) -> dict:
    """Time series on the node grid (torques and forces at their own grid too)."""
    task, model = tr.task, tr.task.model
    n = task.dof
    mp = p[: len(PARAMETERS)]
    t = tr.node_fractions() * raw.stance_time
    states = raw.states
    torque = tr.control_at(t, raw.controls, raw.stance_time)
    joint_speed = np.array(model.joint_speed(states)).reshape(n, -1)
    gears = np.array(task.gears(p), float)[:, None]
    nodes = states.shape[1]
    points = np.array(model.points.map(nodes)(states[:n], np.zeros((1, nodes)), mp))  # 2 x 3*nodes
    com = np.array(model.com.map(nodes)(states, mp))
    control_t = tr.control_fractions() * raw.stance_time
    control_states = np.vstack([np.interp(control_t, t, row) for row in states])
    return {
        "t": t,
        "angles": states[:n],
        "rates": states[n:],
        "torque": torque,
        "joint_speed": joint_speed,
        "motor_speed": joint_speed * gears,
        "motor_torque": torque / gears,
        "ground_force_t": tr.force_fractions() * raw.stance_time,
        "ground_force": raw.ground_force,
        "control_t": control_t,
        "controls": raw.controls,
        "control_joint_speed": np.array(model.joint_speed(control_states)).reshape(n, -1),
        "hip_height": points[1, 0::3],
        "foot_x": points[0, 2::3],
        "com_height": com[1],
        "com_velocity": com[3],
    }


def envelope_margin(config: Config, torque, speed, gear, sides) -> np.ndarray:
    """Smallest relative slack of a joint's envelope at each sample (0 = on the boundary)."""
    motor = config.motor.motor()
    slacks = envelope_slack(torque, speed, gear, motor.saturation_torque, motor.free_speed,
                            motor.line_intercept, motor.line_slope, config.motor.envelope, sides)
    scales = [gear * motor.saturation_torque] * 2 + [motor.free_speed / gear] * 2
    scales += [gear * motor.line_intercept] * (len(slacks) - 4)
    return np.min([np.asarray(s) / sc for s, sc in zip(slacks, scales)], axis=0)


def design_flags(config: Config, result: JumpResult) -> dict:
    """Flags that one design's own solution shows (``no_jump`` needs neighbours)."""
    limits = config.flags
    task = JumpTask(config)
    force = np.asarray(result["ground_force"])
    peak = float(np.max(force)) if force.size else 0.0
    double_jump = False
    if peak > 0:
        low = force < limits.double_jump_force_n
        for i in np.flatnonzero(low):
            if 0 < i < force.size - 1 and force[:i].max() > 0.1 * peak \
                    and force[i + 1:].max() > 0.1 * peak:
                double_jump = True
                break
    travel = float(np.ptp(result["foot_x"]))
    # Bang-bang: share of the push (from first motion on) where every joint is on its envelope.
    gears = [result["hip_ratio"]] + ([result["knee_ratio"]] if task.dof == 2 else [])
    speeds = np.asarray(result["control_joint_speed"])
    controls = np.asarray(result["controls"])
    on_edge = np.ones(controls.shape[1], bool)
    for j, (gear, sides) in enumerate(zip(gears, task.line_sides)):
        margin = envelope_margin(config, controls[j], speeds[j], gear, sides)
        on_edge &= margin < limits.boundary_tol
    max_speed = np.abs(speeds).max() if speeds.size else 0.0
    moving = np.flatnonzero(np.abs(speeds).max(axis=0) > 0.01 * max_speed) if max_speed > 0 else []
    fraction = float(on_edge[moving[0]:].mean()) if len(moving) else 0.0
    flags = []
    if double_jump:
        flags.append("double_jump")
    if travel > limits.foot_slip_m:
        flags.append("foot_slip")
    if fraction >= 0.8:
        flags.append("bang_bang")
    if result["start_spread"] > config.solver.disagreement:
        flags.append("multimodal")
    return {"flags": ";".join(flags), "foot_travel_m": travel, "bang_bang_fraction": fraction}


def solve(config: Config, hip: float, knee: float | None = None) -> JumpResult:
    """Solve one design from every configured start and return the best, checked."""
    result, _ = DesignSolver(config).solve(hip, knee)
    return result
