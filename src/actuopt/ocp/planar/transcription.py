"""The planar jump as one parametric nonlinear program: Hermite-Simpson collocation
(separated form) over each stance phase, in the floating base's full coordinates.

The dynamics are written implicitly: at every node and midpoint of a phase the
accelerations and the feet's forces are variables tied by ``M a + h = B u + J' f`` and
each sticking foot's ``J a + dJ/dt qd = 0`` (the constrained dynamics, without forming
``M``'s inverse). A locked body coordinate has no acceleration and its row of the
equations is left out (the lock supplies that force). After both feet of the
half-robot, the phase in which one foot stays has a sequence variable ``s`` (1: the
hind foot stays, 0: the front foot): foot ``i``'s rows there read ``w (J a + dJ/dt qd)
+ (1 - w) f = 0`` with ``w = s`` or ``1 - s``, so that the lifted foot carries no force;
``s (1 - s) = 0`` keeps it at 0 or 1, the value each start gives it (a cold start is
solved once with each), or the configured sequence fixes it. The flight is ballistic
(``PlanarTask.objective``). States are continuous across phases; accelerations and forces
belong to their phase.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from actuopt.config.planar import LEG_NAMES
from actuopt.ocp.planar.task import Phase, PlanarTask
from actuopt.ocp.transcription.base import Guess, RawSolution, Transcription, built_once


# The rate [1/s] at which a sticking foot's drift from its place decays (critically
# damped): a few stance mesh intervals, slow enough for the mesh to resolve.
CONTACT_RATE = 20.0

# In a phase where a foot may be lifted, the constraints that only a lifted foot or only
# a sticking one needs are relaxed for the other by these margins [N, m]: a lifted foot's
# force is zero, so its cone (``Fz >= 0``, ``|Fx| <= mu Fz``) would hold only on its apex,
# and a sticking foot's height is zero, so ``z >= 0`` would hold only on its edge; either
# leaves the barrier method no interior. At a solution every weight is 0 or 1 and each
# foot keeps exactly its own constraints. Without them, the front-first takeoff of the
# half-robot took 2244 iterations at (5, 5) (bench/HISTORY.md).
LIFTED_CONE_MARGIN = 1.0
STICKING_HEIGHT_MARGIN = 0.01


def graded_fractions(intervals: int, ratio: float) -> np.ndarray:
    """Node fractions of a phase, its first interval ``ratio`` times its last."""
    widths = np.linspace(ratio, 1.0, intervals)
    return np.concatenate([[0.0], np.cumsum(widths) / widths.sum()])


def _with_sequence(guess: Guess, order: float) -> Guess:
    return Guess(guess.states, guess.controls, guess.stance_time, guess.name,
                 guess.multipliers, dict(guess.extra, sequence=np.array(order)))


class PlanarTranscription(Transcription):
    """A :class:`PlanarTask` transcribed: one program for every design of a structure."""

    name = "planar_hermite_simpson"
    # The goal is in metres (about 0.5) beside rows of newtons and newton-metres in the
    # hundreds: scaled by 100, the monoped's cold starts at (5, 5) take 94 and 100
    # iterations instead of 631 and 603 and reach the same height, where unscaled the
    # extension start stopped on a lower one (bench/HISTORY.md). Cold starts with
    # Ipopt's adaptive barrier update (its monotone default is the rail's).
    ipopt_options = {"obj_scaling_factor": 100.0}
    cold_options = {"mu_strategy": "adaptive"}

    def __init__(self, task: PlanarTask, intervals: int | None = None):
        self.task = task
        model = task.model
        self.n, self.nj = model.n_coordinates, model.n_joints
        self.phase_list = task.phases()
        self.phase_intervals = task.phase_intervals()
        self.intervals = sum(self.phase_intervals)
        self.parameter_names = task.parameter_names
        self.opti = opti = ca.Opti()
        self.p = opti.parameter(len(self.parameter_names))
        par = task.unpack(self.p)
        nodes = self.intervals + 1
        self.states = opti.variable(2 * self.n, nodes)
        self.midpoints = opti.variable(2 * self.n, self.intervals)
        self.controls = opti.variable(self.nj, nodes)
        self._durations(par)
        self.switching = any(phase.switching for phase in self.phase_list)
        if self.switching:
            self.sequence = opti.variable()
            if task.fixed_sequence:
                opti.subject_to(self.sequence == par["sequence"])
            else:
                opti.subject_to(self.sequence * (1 - self.sequence) == 0)
        self.rows = 1 if task.frictionless else 2
        opti.subject_to(self.states[:, 0] == task.start_state(self.p))
        self.accelerations, self.forces, totals = [], [], []
        for k, phase in enumerate(self.phase_list):
            totals.append(self._add_phase(k, phase))
        self.ground_force = ca.horzcat(*totals)
        final = self.states[:, -1]
        opti.subject_to(task.terminal_slacks(final, self.p) >= 0)
        self.objective = task.objective(final, self.p)
        cost = -self.objective + par["time_penalty"] * self.stance_time
        if task.prices_torque_rate:
            cost = cost + par["torque_smoothing"] * self.torque_rate_integral()
        opti.minimize(cost)
        self._build_solvers()

    # ------------------------------------------------------------ the mesh
    def _durations(self, par):
        opti, count = self.opti, len(self.phase_list)
        self.durations = opti.variable(count)
        if self.task.free_time:
            opti.subject_to(opti.bounded(par["min_stance_time"], self.durations[0],
                                         par["max_stance_time"]))
        else:
            opti.subject_to(self.durations[0] == par["stance_time"])
        for k in range(1, count):
            opti.subject_to(self.durations[k] >= 0)
        opti.subject_to(ca.sum1(self.durations) <= par["max_stance_time"]
                        + (0 if self.task.free_time else par["stance_time"]))
        self.stance_time = ca.sum1(self.durations)

    def phase_span(self, k: int) -> tuple[int, int]:
        """First node and first midpoint (interval) index of phase ``k``."""
        start = int(sum(self.phase_intervals[:k]))
        return start, start

    def fractions(self, k: int) -> np.ndarray:
        return graded_fractions(self.phase_intervals[k], self.task.config.task.mesh_grading)

    def steps(self, k: int, duration):
        return duration * ca.DM(np.diff(self.fractions(k))).T

    def node_times(self, durations) -> np.ndarray:
        """Every node's time for phase durations ``durations`` (numbers)."""
        times, offset = [0.0], 0.0
        for k, duration in enumerate(np.ravel(durations)):
            times += list(offset + self.fractions(k)[1:] * duration)
            offset += duration
        return np.array(times)

    def phase_of_node(self) -> np.ndarray:
        """The phase of each node (a boundary node counts with the phase it ends)."""
        return np.concatenate([[0]] + [[k] * n for k, n in enumerate(self.phase_intervals)])

    def force_times(self, durations) -> np.ndarray:
        """Times of ``ground_force``'s entries: per phase its nodes and midpoints in turn."""
        times, offset = [], 0.0
        for k, duration in enumerate(np.ravel(durations)):
            nodes = self.fractions(k) * duration
            both = np.empty(2 * len(nodes) - 1)
            both[0::2], both[1::2] = nodes, 0.5 * (nodes[:-1] + nodes[1:])
            times += list(offset + both)
            offset += duration
        return np.array(times)

    def force_fractions(self) -> np.ndarray:
        return np.linspace(0, 1, sum(2 * n + 1 for n in self.phase_intervals))

    def node_fractions(self) -> np.ndarray:
        return self.node_times(np.ones(len(self.phase_list))) / len(self.phase_list)

    def control_fractions(self) -> np.ndarray:
        return self.node_fractions()

    def add_dynamics(self):
        """The phases add their own dynamics (:meth:`_add_phase`)."""
        raise NotImplementedError

    # ------------------------------------------------------------ one phase
    def weights(self, phase: Phase) -> list:
        """How much each foot sticks in ``phase``: 1, 0, or the sequence variable's share."""
        if phase.switching:
            return [self.sequence, 1 - self.sequence]
        return [1 if i in phase.feet else 0 for i in range(self.task.legs)]

    def _point_functions(self, phase: Phase):
        """Per point: the residual of the constrained dynamics, and the lifted feet's heights."""
        task, model, n = self.task, self.task.model, self.n
        free = task.free_coordinates
        x, u = ca.SX.sym("x", 2 * n), ca.SX.sym("u", self.nj)
        a = ca.SX.sym("a", len(free))
        f = ca.SX.sym("f", self.rows * task.legs)
        w = ca.SX.sym("w", task.legs)
        p = ca.SX.sym("p", len(self.parameter_names))
        mp = task.model_parameters(p)
        q, qd = x[:n], x[n:]
        accel = ca.SX.zeros(n)
        for j, k in enumerate(free):
            accel[k] = a[j]
        jac = model.foot_jacobian(q, mp)
        drift = model.foot_bias(q, qd, mp)
        rows = list(range(1, 2 * task.legs, 2)) if task.frictionless else list(range(2 * task.legs))
        jac, drift = jac[rows, :], drift[rows]
        generalized = model.actuation(u) + ca.mtimes(jac.T, f)
        residual = ca.mtimes(model.mass_matrix(q, mp), accel) + model.bias(q, qd, mp) - generalized
        # Each sticking foot's place and speed enter its acceleration constraint
        # (Baumgarte's stabilization): on an exact trajectory both are zero and the
        # constraint is unchanged, but the collocation's error can no longer let a foot
        # drift from its place (held at the acceleration alone, it did: a frictionless
        # monoped with its body's x and pitch held rose 21 m on a 24-interval mesh).
        feet = [3 * i + 2 for i in range(task.legs)]
        start = model.points(task.start_state(p)[:n], mp)[:, feet]
        place = ca.reshape(model.points(q, mp)[:, feet] - start, 2 * task.legs, 1)
        speed = ca.mtimes(jac, qd)
        contact = []
        for i in range(task.legs):
            block = slice(self.rows * i, self.rows * (i + 1))
            error = (ca.mtimes(jac[block, :], accel) + drift[block]
                     + 2 * CONTACT_RATE * speed[block]
                     + CONTACT_RATE**2 * place[rows][block])
            contact.append(w[i] * error + (1 - w[i]) * f[block])
        dynamics = ca.Function("dynamics", [x, a, u, f, w, p],
                               [ca.vertcat(residual[list(free)], *contact)])
        feet = model.points(q, mp)[1, [3 * i + 2 for i in range(task.legs)]].T
        lifted = ca.Function("lifted", [x, w, p], [feet + STICKING_HEIGHT_MARGIN * w])
        return dynamics, lifted

    def _add_phase(self, k: int, phase: Phase):
        """Collocation, dynamics and path constraints of phase ``k``; its total normal force
        at its nodes and midpoints, interleaved in time."""
        opti, task, n = self.opti, self.task, self.n
        intervals = self.phase_intervals[k]
        first, mid = self.phase_span(k)
        x = self.states[:, first:first + intervals + 1]
        xm = self.midpoints[:, mid:mid + intervals]
        u = self.controls[:, first:first + intervals + 1]
        um = 0.5 * (u[:, :-1] + u[:, 1:])
        points = 2 * intervals + 1
        a = opti.variable(len(task.free_coordinates), points)  # nodes, then midpoints
        f = opti.variable(self.rows * task.legs, points)
        self.accelerations.append(a)
        self.forces.append(f)
        dynamics, lifted = self._point_functions(phase)
        w = ca.vertcat(*self.weights(phase))
        xs, us = ca.horzcat(x, xm), ca.horzcat(u, um)
        ws = ca.repmat(w, 1, points)
        opti.subject_to(ca.vec(dynamics.map(points)(xs, a, us, f, ws, self.p)) == 0)
        full = ca.MX.zeros(n, points)
        for j, c in enumerate(task.free_coordinates):
            full[c, :] = a[j, :]
        slope = ca.vertcat(xs[n:, :], full)
        s_nodes, s_mid = slope[:, : intervals + 1], slope[:, intervals + 1:]
        h = ca.repmat(self.steps(k, self.durations[k]), 2 * n, 1)
        interpolant = 0.5 * (x[:, :-1] + x[:, 1:]) + h / 8 * (s_nodes[:, :-1] - s_nodes[:, 1:])
        opti.subject_to(ca.vec(xm - interpolant) == 0)
        defect = x[:, 1:] - x[:, :-1] - h / 6 * (s_nodes[:, :-1] + 4 * s_mid + s_nodes[:, 1:])
        opti.subject_to(ca.vec(defect) == 0)
        inner = ca.horzcat(x[:, 1:], xm)
        # The envelope holds at the start's torque too (the first phase's first node; a
        # later phase's is the one before's last), the state limits where the state moves.
        if k == 0:
            self._add_map(task.motor_slacks, [ca.horzcat(x, xm), ca.horzcat(u, um)])
        else:
            self._add_map(task.motor_slacks, [inner, ca.horzcat(u[:, 1:], um)])
        self._add_map(lambda xx, _, pp: task.state_slacks(xx, pp), [inner, ca.horzcat(u[:, 1:], um)])
        cone = self._slacks(lambda xx, ff, pp: task.cone_slacks(ff, pp), [xs, f])
        if not self._all_sticking(phase):
            per_foot = (1 if task.frictionless else 3)
            margin = ca.vertcat(*[ca.repmat(LIFTED_CONE_MARGIN * (1 - wi), per_foot, 1)
                                  for wi in self.weights(phase)])
            cone = cone + ca.repmat(margin, 1, points)
        opti.subject_to(ca.vec(cone) >= 0)
        if not self._all_sticking(phase):
            opti.subject_to(ca.vec(lifted.map(2 * intervals)(
                inner, ca.repmat(w, 1, 2 * intervals), self.p)) >= 0)
        normal = f if task.frictionless else f[1::2, :]
        total = ca.sum1(normal)
        columns = []
        for i in range(intervals):
            columns += [total[:, i], total[:, intervals + 1 + i]]
        columns.append(total[:, intervals])
        return ca.horzcat(*columns)

    def _all_sticking(self, phase: Phase) -> bool:
        return all(isinstance(v, int) and v == 1 for v in self.weights(phase))

    def _slacks(self, build, columns):
        """``build(x, second, p)`` at each column of ``columns`` (x and a second input)."""
        xs = ca.SX.sym("x", columns[0].shape[0])
        other = ca.SX.sym("o", columns[1].shape[0])
        ps = ca.SX.sym("p", len(self.parameter_names))
        slack = ca.Function("slack", [xs, other, ps], [build(xs, other, ps)])
        return slack.map(columns[0].shape[1])(*columns, self.p)

    def _add_map(self, build, columns):
        """``build(x, second, p) >= 0`` at each column of ``columns`` (x and a second input)."""
        self.opti.subject_to(ca.vec(self._slacks(build, columns)) >= 0)

    def torque_rate_integral(self):
        """The squared torque rate relative to each joint's peak torque, over the stance."""
        par = self.task.unpack(self.p)
        peak = ca.vertcat(*self.task.gears(self.p)) * par["saturation_torque"] * par["pair"]
        change = (self.controls[:, 1:] - self.controls[:, :-1]) / ca.repmat(
            peak, 1, self.intervals)
        spacing = ca.horzcat(*[self.steps(k, self.durations[k])
                               for k in range(len(self.phase_list))])
        return ca.sum2(ca.sum1(change**2) / spacing)

    # ------------------------------------------------------------ solving
    def decision_variables(self) -> list:
        out = [self.states, self.controls, self.durations, self.midpoints]
        out += self.accelerations + self.forces
        return out + ([self.sequence] if self.switching else [])

    def extra_outputs(self) -> dict:
        out = {"durations": self.durations, "midpoints": self.midpoints}
        out.update({f"accelerations_{k}": a for k, a in enumerate(self.accelerations)})
        out.update({f"forces_{k}": f for k, f in enumerate(self.forces)})
        if self.switching:
            out["sequence"] = self.sequence
        return out

    def initial_values(self, guess: Guess, parameters) -> list:
        extra = guess.extra
        values = [guess.states, guess.controls, np.ravel(extra["durations"]), extra["midpoints"]]
        values += [extra[f"accelerations_{k}"] for k in range(len(self.phase_list))]
        values += [extra[f"forces_{k}"] for k in range(len(self.phase_list))]
        if self.switching:
            values.append(float(np.ravel(extra["sequence"])[0]))
        return values

    def solve(self, parameters: np.ndarray, guess: Guess) -> RawSolution:
        """Solve one design from ``guess``. A cold start of a staggered takeoff (a guess
        without a sequence) first solves the takeoff of both feet at once from the same
        start, then the configured order, or each order for ``contact_sequence = "auto"``,
        from that takeoff (:func:`~actuopt.ocp.planar.guess.staggered_guess`), and keeps
        the best. From the start's own guess, the hind-last order stopped at 0.6407 m, below
        the takeoff of both at once, and the front-last order had not converged in 5 min
        at (5, 5); from the takeoff it converged to a higher jump (docs/findings.md).
        Where no order converges but the takeoff did, the answer is that takeoff, its
        later phase of length zero (a foot that stays on gains nothing)."""
        if not self.switching or "sequence" in guess.extra:
            return super().solve(parameters, guess)
        from actuopt.ocp.planar.guess import staggered_guess

        orders = ((float(self.task.unpack(parameters)["sequence"]),)
                  if self.task.fixed_sequence else (1.0, 0.0))
        together = self.simultaneous()  # the start's own guess, on that program's mesh
        both = together.solve(parameters, together.initial_guess(guess.name, parameters))
        guesses = [staggered_guess(self, both, order) if both.usable
                   else _with_sequence(guess, order) for order in orders]
        runs = [Transcription.solve(self, parameters, g) for g in guesses]
        good = [r for r in runs if r.usable]
        if good:
            best = max(good, key=lambda r: r.objective)
        elif both.usable:  # no foot gains by staying: the takeoff of both at once
            best = self.embedded(both, parameters)
        else:
            best = runs[-1]
        best.iterations = sum(max(r.iterations, 0) for r in [both, *runs])
        best.solve_time = sum(r.solve_time for r in [both, *runs])
        return best

    def embedded(self, both: RawSolution, parameters) -> RawSolution:
        """``both`` (a takeoff of both feet at once) as a solution of this program: its
        later phase of length zero."""
        from actuopt.ocp.planar.guess import staggered_guess

        p = np.asarray(parameters, float)
        guess = staggered_guess(self, both, 1.0, length=0.0)
        states, controls, stance_time, objective, force, *extra = self._unpack(
            self._pack(*self.initial_values(guess, p)), p)
        return RawSolution(
            success=both.success, status=f"{both.status} (both feet at once)",
            iterations=both.iterations, solve_time=both.solve_time,
            objective=float(objective), states=np.asarray(states).reshape(self.states.shape),
            controls=np.asarray(controls).reshape(self.controls.shape),
            stance_time=float(stance_time), ground_force=np.asarray(force).ravel(),
            multipliers=None, start=both.start,
            extra={name: np.asarray(v) for name, v in zip(self._extra_names, extra)},
            cost=both.cost)

    def simultaneous(self) -> "PlanarTranscription":
        """The program of the same task with both feet leaving together (the process's own,
        :func:`~actuopt.ocp.transcription.base.built_once`)."""
        config = self.task.config
        names = tuple(LEG_NAMES[self.task.legs])
        task = config.task.model_copy(update={"contact_sequence": (names,)})
        both = PlanarTask(config.model_copy(update={"task": task}))
        return built_once(both, lambda: PlanarTranscription(both))

    def initial_guess(self, kind: str, parameters) -> Guess:
        from actuopt.ocp.planar.guess import planar_guess

        return planar_guess(kind, self, parameters)
