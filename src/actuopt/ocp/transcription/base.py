"""What every transcription shares: building the program once, solving it many times."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from actuopt.errors import raise_if_interrupted
from actuopt.model import GRAVITY
from actuopt.ocp.energy import stance_power
from actuopt.ocp.task import JumpTask


@dataclass
class Guess:
    """Initial values of the decision variables, already on the transcription's grid."""

    states: np.ndarray  # (n_state, N+1)
    controls: np.ndarray  # (n_joints, n_controls)
    stance_time: float
    name: str
    multipliers: np.ndarray | None = None  # constraint multipliers, for warm starts
    extra: dict = field(default_factory=dict)  # values of transcription-specific variables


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
    # What the program minimized: minus the objective, plus the prices on the stance time
    # and the torque rate (solutions compare by it, not by their height alone).
    cost: float = float("nan")

    @property
    def usable(self) -> bool:
        """Whether the run counts as solved: converged, with finite states."""
        return self.success and bool(np.all(np.isfinite(self.states)))

    def as_guess(self, name: str = "continuation") -> Guess:
        return Guess(self.states, self.controls, self.stance_time, name, self.multipliers,
                     dict(self.extra))


def solve_in_turn(attempts, x0, p, lbg, ubg):
    """Each ``(solver, initial multipliers)`` in turn until one succeeds: ``(output of the
    last solve that ran, its stats or {} if the last attempt crashed, iterations of all,
    the last crash's message)``. A solver may be given as a function that builds it: it
    is built only where its turn comes."""
    out, stats, iterations, status = None, {}, 0, ""
    for solver, multipliers in attempts:
        if not isinstance(solver, ca.Function):
            solver = solver()
        try:
            out = solver(x0=x0, p=p, lbg=lbg, ubg=ubg, lam_g0=multipliers)
        except RuntimeError as exc:  # solver crashed outright (e.g. NaN in evaluation)
            raise_if_interrupted()
            status = str(exc).splitlines()[-1][:200]
            stats = {}
            continue
        raise_if_interrupted()  # an interrupt that CasADi turned into a stopped solve
        stats = solver.stats()
        iterations += int(stats.get("iter_count", 0))
        if stats.get("success", False):
            break
    return out, stats, iterations, status


# The derivative functions an Ipopt instance generates from its NLP, by option name.
DERIVATIVES = (("hess_lag", "nlp_hess_l"), ("jac_g", "nlp_jac_g"), ("grad_f", "nlp_grad_f"))


# Each program structure's built program, once per process: every number (gear ratios,
# masses, motor data, limits) is a parameter, so configurations that differ only in
# numbers share one program, whoever asks for it (a design's problem, or the takeoff of
# both feet that a staggered takeoff starts from).
PROGRAMS: dict[tuple, "Transcription"] = {}


def built_once(task, build) -> "Transcription":
    """The program of ``task``'s structure (``task.structure()``), ``build()`` the first
    time it is asked for."""
    key = task.structure()
    if key not in PROGRAMS:
        PROGRAMS[key] = build()
    return PROGRAMS[key]


class SolverPair:
    """The cold and the warm Ipopt instance of one NLP, each built where its turn first
    comes (a program that only starts cold never builds the warm one).

    The second built takes the first's derivative functions (the Lagrangian's Hessian,
    the constraints' Jacobian, the objective's gradient) instead of generating them
    again: they are the same functions, so the iterates are the same, and generating
    them was most of a build (4.3 s of the half-robot's 6.8 s per instance;
    bench/HISTORY.md). ``warm`` None: warm starts off, the warm instance is the cold one.
    """

    def __init__(self, name: str, nlp: dict, plugin: dict, cold: dict, warm: dict | None):
        self._name, self._nlp, self._plugin = name, nlp, plugin
        self._options = {"cold": cold, "warm": warm if warm is not None else cold}
        self.warm_starts = warm is not None
        self._built = {}

    def get(self, kind: str) -> ca.Function:
        """The ``"cold"`` or ``"warm"`` instance, built on first use."""
        kind = kind if self.warm_starts else "cold"
        if kind not in self._built:
            options = dict(self._plugin, ipopt=self._options[kind])
            for other in self._built.values():
                generated = other.get_function()
                options.update({option: other.get_function(name)
                                for option, name in DERIVATIVES if name in generated})
            self._built[kind] = ca.nlpsol(f"{self._name}{kind}", "ipopt", self._nlp, options)
        return self._built[kind]


class Transcription(ABC):
    """A direct transcription of a :class:`JumpTask` into one parametric NLP.

    Subclasses say where controls live (:attr:`control_fractions`), how the dynamics
    tie the nodes together (:meth:`add_dynamics`) and how the torque is interpolated
    between them (:meth:`control_at`).
    """

    name: str = ""
    # Ipopt options beyond the defaults (a program may need its own): of every solve, and
    # of cold starts only.
    ipopt_options: dict = {}
    cold_options: dict = {}

    def __init__(self, task: JumpTask, intervals: int):
        self.task = task
        self.intervals = intervals
        model = task.model
        opti = ca.Opti()
        self.opti = opti
        # A gearbox map prices entries by the ratio entries (ocp/pricing.py); without one
        # the program's parameters are the vector itself.
        self.p_symbol = opti.parameter(task.n_parameters)
        self.p = task.priced(self.p_symbol)
        par = task.unpack(self.p)
        self.model_p = task.unpack(self.p).model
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
        # Price on stance time (free-time problems only).
        cost = self.energy_cost() if task.minimizes_energy else -self.objective
        if task.free_time:
            cost = cost + par["time_penalty"] * self.stance_time
        if task.prices_torque_rate:  # else no terms in the Hessian at all
            cost = cost + par["torque_smoothing"] * self.torque_rate_integral()
        opti.minimize(cost)
        self._build_solvers()

    # ------------------------------------------------------------ subclass hooks
    @abstractmethod
    def control_fractions(self) -> np.ndarray:
        """Where the control values sit, as fractions of the stance time."""

    @abstractmethod
    def add_dynamics(self):
        """Add dynamics and path constraints; return the ground force expressions (row)."""

    def control_at(self, t, controls: np.ndarray, stance_time: float) -> np.ndarray:
        """Joint torques at time ``t`` as the transcription defines them between nodes:
        linear between node values (a transcription with its own rule overrides this)."""
        grid = self.node_fractions() * stance_time
        t = np.atleast_1d(np.asarray(t, float))
        return np.vstack([np.interp(t, grid, row) for row in controls])

    def force_fractions(self) -> np.ndarray:
        """Where the ground force expressions sit, as fractions of the stance time."""
        return self.control_fractions()

    # ------------------------------------------------------------ shared helpers
    def energy_cost(self):
        """The energy per jump (``ocp.energy.stance_power`` integrated over the stance by the
        trapezoidal rule on the nodes, or on the steps where the controls sit between
        them) in units of the leg's weight times one metre, so that it weighs like a
        height against the prices on the stance time and the torque rate."""
        xs, us, ps = self._symbols()
        power = ca.Function("energy_power", [xs, us, ps], [stance_power(self.task, xs, us, ps)])
        if self.controls.shape[1] == self.intervals + 1:
            values = power.map(self.intervals + 1)(self.states, self.controls, self.p)
            energy = ca.sum2(self.steps * 0.5 * (values[:, :-1] + values[:, 1:]))
        else:
            values = power.map(self.intervals)(self.states[:, 1:], self.controls, self.p)
            energy = ca.sum2(self.steps * values)
        par = self.task.unpack(self.p)
        weight = (par["body_mass"] + par["thigh_mass"] + par["shank_mass"]) * GRAVITY
        return energy / weight

    def torque_rate_integral(self):
        """Integral over the stance of the squared torque rate, each joint's torque
        relative to its saturation torque (1/s): the price ``task.torque_smoothing``
        puts on it keeps the optimizer from chattering between torque limits where
        the mesh cannot resolve an arc that holds a joint on its stop. With ratio
        profiles the saturation torque is the joint's at each step's first node.
        """
        par = self.task.unpack(self.p)
        steps = self.controls.shape[1] - 1
        if self.task.knots:  # control k sits at node k in every transcription
            xs, _, ps = self._symbols()
            ratio = ca.Function("ratio", [xs, ps], [ca.vertcat(*self.task.ratios(
                xs[: self.task.dof], ps))]).map(steps)(self.states[:, :steps], self.p)
            peak = ratio * par["saturation_torque"]
        else:
            peak = ca.repmat(ca.vertcat(*self.task.gears(self.p)) * par["saturation_torque"],
                             1, steps)
        change = (self.controls[:, 1:] - self.controls[:, :-1]) / peak
        spacing = self.stance_time * ca.DM(np.diff(self.control_fractions())).T
        return ca.sum2(ca.sum1(change**2) / spacing)

    def node_fractions(self) -> np.ndarray:
        """Node times as fractions of the stance, graded toward takeoff."""
        ratio = self.task.config.task.mesh_grading
        widths = np.linspace(ratio, 1.0, self.intervals)
        return np.concatenate([[0.0], np.cumsum(widths) / widths.sum()])

    def torque_profile(self, raw: RawSolution):
        """``(edges, u_start, u_end)``: the interval ends [s] and the torque just inside
        them (every transcription's torque is constant or linear within an interval; a
        zero-order hold keeps its own value), for replays that rebuild it."""
        stance = raw.stance_time
        edges = self.node_fractions() * stance
        inset = 1e-9 * np.diff(edges)
        u_start = self.control_at(edges[:-1] + inset, raw.controls, stance)
        u_end = self.control_at(edges[1:] - inset, raw.controls, stance)
        return edges, u_start, u_end

    def interval_of(self, t, stance_time) -> np.ndarray:
        """Index of the mesh interval holding each time in ``t``."""
        edges = self.node_fractions() * stance_time
        k = np.searchsorted(edges, np.atleast_1d(np.asarray(t, float)), side="right") - 1
        return np.clip(k, 0, self.intervals - 1)

    def stance_dynamics(self, x, u):
        """``(x', ground force)`` at the columns of ``x`` and ``u``, from one evaluation
        (both need the same mass-matrix solve)."""
        n = self.task.dof
        accel, force = self.task.model.stance.map(x.shape[1])(x, self.joint_torques(x, u),
                                                              self.model_p)
        return ca.vertcat(x[n:, :], accel), force

    def joint_torques(self, x, u):
        """The torques the joints receive from the program's torques ``u`` at the columns
        of ``x``: ``u`` itself for an ideal gearbox (the program is then built as without
        one), else through the smoothed losses (``JumpTask.joint_torque``)."""
        if self.task.lossless:
            return u
        xs, us, ps = self._symbols()
        delivered = ca.Function("joint_torque", [xs, us, ps],
                                [self.task.joint_torque(xs, us, ps)])
        return delivered.map(x.shape[1])(x, u, self.p)

    def _symbols(self):
        model = self.task.model
        return (ca.MX.sym("x", model.n_state), ca.MX.sym("u", model.n_joints),
                ca.MX.sym("p", self.task.n_parameters))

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

    # ------------------------------------------------------------ solving
    def decision_variables(self) -> list:
        """The program's variables in declaration order (subclasses may add their own)."""
        return [self.states, self.controls] + ([self.stance_time] if self.task.free_time else [])

    def extra_outputs(self) -> dict:
        """Transcription-specific variables kept in a solution (for exact warm starts)."""
        return {}

    def initial_values(self, guess: Guess, parameters: np.ndarray) -> list:
        """Initial values for :meth:`decision_variables` from a guess on the node grid."""
        return [guess.states, guess.controls] + ([guess.stance_time] if self.task.free_time else [])

    def _build_solvers(self):
        """Two Ipopt instances over the same functions (:class:`SolverPair`): cold
        starts, and warm starts.

        A warm start (a neighbour's solution and multipliers) begins near the optimum,
        so it starts with a small barrier parameter (``solver.warm_start_barrier``) and
        pushes the point only a little off its active bounds; a cold start takes Ipopt's
        default path.
        """
        opti = self.opti
        nlp = {"x": opti.x, "p": opti.p, "f": opti.f, "g": opti.g}
        options = self.task.config.solver
        # expand: evaluate in CasADi's scalar (SX) virtual machine, several times faster
        # than the matrix (MX) graph on these small dense node functions.
        # detect_simple_bounds: constraints on one variable (torque, speed and angle
        # limits) become Ipopt bounds instead of rows with slacks: cheaper iterations to
        # the same optima. (The measurements, and why compiling to C was not kept:
        # bench/HISTORY.md.)
        plugin = {"expand": True, "print_time": False, "error_on_fail": False,
                  "detect_simple_bounds": True}
        ipopt = {"print_level": 0, "sb": "yes", "max_iter": options.max_iter, "tol": options.tol,
                 **self.ipopt_options}
        # Pushes of 1e-5 (variables, slacks and multipliers off their bounds): a
        # neighbour's point sits on bounds that the new design moves (a gear's speed
        # limit), and a point pushed too little stalls at tiny steps; 1e-5 takes fewer
        # iterations than 1e-7 to the same heights (bench/HISTORY.md).
        warm = dict(ipopt, warm_start_init_point="yes", mu_init=options.warm_start_barrier,
                    warm_start_bound_push=1e-5, warm_start_slack_bound_push=1e-5,
                    warm_start_mult_bound_push=1e-5)
        self._solvers = SolverPair("", nlp, plugin, {**ipopt, **self.cold_options},
                                   warm if options.warm_start else None)
        variables = self.decision_variables()
        self._pack = ca.Function("pack", variables, [opti.x])
        self._bounds = ca.Function("bounds", [opti.p], [opti.lbg, opti.ubg])
        outputs = [self.states, self.controls, self.stance_time, self.objective, self.ground_force]
        self._extra_names = list(self.extra_outputs())
        outputs += list(self.extra_outputs().values())
        self._unpack = ca.Function("unpack", [opti.x, opti.p], outputs)
        self.ng = opti.ng

    def solve(self, parameters: np.ndarray, guess: Guess) -> RawSolution:
        """Solve one design from ``guess``; with multipliers, as a warm start.

        A warm start that fails is retried once from the same point as a cold start.
        """
        p = np.asarray(parameters, float)
        lbg, ubg = (np.asarray(b).ravel() for b in self._bounds(p))
        x0 = np.asarray(self._pack(*self.initial_values(guess, p))).ravel()
        started = time.perf_counter()
        warm = guess.multipliers is not None and self._solvers.warm_starts
        attempts = [(lambda: self._solvers.get("warm"), guess.multipliers)] if warm else []
        attempts.append((lambda: self._solvers.get("cold"), np.zeros(self.ng)))
        out, stats, iterations, status = solve_in_turn(attempts, x0, p, lbg, ubg)
        elapsed = time.perf_counter() - started
        if not stats:
            return self._failed(guess, status, elapsed)
        states, controls, stance_time, objective, force, *extra = self._unpack(out["x"], p)
        return RawSolution(
            success=bool(stats.get("success", False)),
            status=str(stats.get("return_status", "unknown")),
            iterations=iterations,
            solve_time=elapsed,
            objective=float(objective),
            states=np.asarray(states).reshape(self.states.shape),
            controls=np.asarray(controls).reshape(self.controls.shape),
            stance_time=float(stance_time),
            ground_force=np.asarray(force).ravel(),
            multipliers=np.asarray(out["lam_g"]).ravel(),
            start=guess.name,
            extra={name: np.asarray(v) for name, v in zip(self._extra_names, extra)},
            cost=float(out["f"]),
        )

    def _failed(self, guess, status, elapsed):
        nan = np.full
        return RawSolution(False, status, -1, elapsed, float("nan"),
                           nan(self.states.shape, np.nan), nan(self.controls.shape, np.nan),
                           float("nan"), nan(len(self.force_fractions()), np.nan),
                           np.zeros(self.ng), guess.name)
