"""What every transcription shares: building the program once, solving it many times."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from actuopt.task import TASK_PARAMETERS, JumpTask


@dataclass
class Guess:
    """Initial values of the decision variables, already on the transcription's grid."""

    states: np.ndarray  # (n_state, N+1)
    controls: np.ndarray  # (n_joints, n_controls)
    stance_time: float
    name: str
    multipliers: np.ndarray | None = None  # constraint multipliers, for warm starts


@dataclass
class RawSolution:
    """What the solver returned, on the transcription's own grid."""

    success: bool
    status: str
    iterations: int
    solve_time: float
    objective: float
    states: np.ndarray
    controls: np.ndarray
    stance_time: float
    ground_force: np.ndarray  # on the force grid of the transcription
    multipliers: np.ndarray
    start: str
    extra: dict = field(default_factory=dict)

    def as_guess(self, name: str = "continuation") -> Guess:
        return Guess(self.states, self.controls, self.stance_time, name, self.multipliers)


class Transcription(ABC):
    """A direct transcription of a :class:`JumpTask` into one parametric NLP.

    Subclasses say where controls live (:attr:`control_fractions`), how the dynamics
    tie the nodes together (:meth:`add_dynamics`) and how the torque is interpolated
    between them (:meth:`control_at`).
    """

    name: str = ""

    def __init__(self, task: JumpTask, intervals: int):
        self.task = task
        self.intervals = intervals
        model = task.model
        opti = ca.Opti()
        self.opti = opti
        self.p = opti.parameter(len(TASK_PARAMETERS))
        par = task.unpack(self.p)
        self.model_p = task.model_parameters(self.p)
        self.states = opti.variable(model.n_state, intervals + 1)
        self.controls = opti.variable(model.n_joints, len(self.control_fractions()))
        if task.free_time:
            self.stance_time = opti.variable()
            opti.subject_to(opti.bounded(par["min_stance_time"], self.stance_time,
                                         par["max_stance_time"]))
        else:
            self.stance_time = par["stance_time"]
        self.steps = self.stance_time * ca.DM(np.diff(self.node_fractions())).T  # 1 x N

        opti.subject_to(self.states[:, 0] == task.start_state(self.p))
        self.ground_force = self.add_dynamics()
        opti.subject_to(self.ground_force >= 0)
        terminal = task.terminal_slacks(self.states[:, -1], self.p)
        if terminal.numel():
            opti.subject_to(terminal >= 0)
        self.objective = task.objective(self.states[:, -1], self.p)
        # Price on stance time (free-time problems only); a parameter, so that a solve can
        # search with a large price and then polish with the configured one.
        self.time_penalty = opti.parameter()
        cost = -self.objective
        if task.free_time:
            cost = cost + self.time_penalty * self.stance_time
        opti.minimize(cost)
        solver = task.config.solver
        opti.solver(
            "ipopt",
            {"expand": True, "print_time": False, "error_on_fail": False},
            {"print_level": 0, "sb": "yes", "max_iter": solver.max_iter, "tol": solver.tol},
        )

    # ------------------------------------------------------------ subclass hooks
    @abstractmethod
    def control_fractions(self) -> np.ndarray:
        """Where the control values sit, as fractions of the stance time."""

    @abstractmethod
    def add_dynamics(self):
        """Add dynamics and path constraints; return the ground force expressions (row)."""

    @abstractmethod
    def control_at(self, t, controls: np.ndarray, stance_time: float) -> np.ndarray:
        """Joint torques at time ``t`` as the transcription defines them between nodes."""

    def force_fractions(self) -> np.ndarray:
        """Where the ground force expressions sit, as fractions of the stance time."""
        return self.control_fractions()

    # ------------------------------------------------------------ shared helpers
    def node_fractions(self) -> np.ndarray:
        """Node times as fractions of the stance, graded toward takeoff."""
        ratio = self.task.config.task.mesh_grading
        widths = np.linspace(ratio, 1.0, self.intervals)
        return np.concatenate([[0.0], np.cumsum(widths) / widths.sum()])

    def interval_of(self, t, stance_time) -> np.ndarray:
        """Index of the mesh interval holding each time in ``t``."""
        edges = self.node_fractions() * stance_time
        k = np.searchsorted(edges, np.atleast_1d(np.asarray(t, float)), side="right") - 1
        return np.clip(k, 0, self.intervals - 1)

    def vector_field(self, x, u):
        """Stance ODE ``x' = f(x, u)``, vectorized over columns."""
        n = self.task.dof
        accel = self.task.model.acceleration.map(x.shape[1])(x, u, self.model_p)
        return ca.vertcat(x[n:, :], accel)

    def _symbols(self):
        model = self.task.model
        return (ca.MX.sym("x", model.n_state), ca.MX.sym("u", model.n_joints),
                ca.MX.sym("p", len(TASK_PARAMETERS)))

    def add_motor_constraints(self, x, u):
        """Motor envelopes at the columns of ``x`` (states) and ``u`` (torques)."""
        xs, us, ps = self._symbols()
        slack = ca.Function("motor", [xs, us, ps], [self.task.motor_slacks(xs, us, ps)])
        self.opti.subject_to(ca.vec(slack.map(x.shape[1])(x, u, self.p)) >= 0)

    def add_state_constraints(self, x):
        """Joint limits and ground clearance at the columns of ``x``."""
        xs, _, ps = self._symbols()
        slack = ca.Function("state", [xs, ps], [self.task.state_slacks(xs, ps)])
        self.opti.subject_to(ca.vec(slack.map(x.shape[1])(x, self.p)) >= 0)

    def force_at_columns(self, x, u):
        return self.task.model.ground_force.map(x.shape[1])(x, u, self.model_p)

    # ------------------------------------------------------------ solving
    def solve(self, parameters: np.ndarray, guess: Guess,
              time_penalty: float | None = None) -> RawSolution:
        opti = self.opti
        opti.set_value(self.p, parameters)
        if time_penalty is None:
            time_penalty = self.task.config.task.time_penalty
        opti.set_value(self.time_penalty, time_penalty)
        opti.set_initial(self.states, guess.states)
        opti.set_initial(self.controls, guess.controls)
        if self.task.free_time:
            opti.set_initial(self.stance_time, guess.stance_time)
        if guess.multipliers is not None:
            opti.set_initial(opti.lam_g, guess.multipliers)
        else:
            opti.set_initial(opti.lam_g, np.zeros(opti.ng))
        started = time.perf_counter()
        try:
            sol = opti.solve()
            value = sol.value
        except RuntimeError as exc:  # solver crashed outright (e.g. NaN in evaluation)
            return self._failed(guess, str(exc).splitlines()[-1][:200],
                                time.perf_counter() - started)
        elapsed = time.perf_counter() - started
        stats = opti.stats()
        return RawSolution(
            success=bool(stats.get("success", False)),
            status=str(stats.get("return_status", "unknown")),
            iterations=int(stats.get("iter_count", -1)),
            solve_time=elapsed,
            objective=float(value(self.objective)),
            states=np.atleast_2d(value(self.states)).reshape(self.states.shape),
            controls=np.atleast_2d(value(self.controls)).reshape(self.controls.shape),
            stance_time=float(value(self.stance_time)),
            ground_force=np.atleast_1d(value(self.ground_force)).ravel(),
            multipliers=np.atleast_1d(value(opti.lam_g)).ravel(),
            start=guess.name,
        )

    def _failed(self, guess, status, elapsed):
        nan = np.full
        return RawSolution(False, status, -1, elapsed, float("nan"),
                           nan(self.states.shape, np.nan), nan(self.controls.shape, np.nan),
                           float("nan"), nan(len(self.force_fractions()), np.nan),
                           np.zeros(self.opti.ng), guess.name)
