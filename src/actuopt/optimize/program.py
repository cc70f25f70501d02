"""The transcribed program with some of its parameters freed: gear ratios (and, for
``--design``, link lengths) as decision variables within bounds.

The fixed-ratio program of :func:`actuopt.problem.jump.transcription_for` is not touched:
its objective and constraints are wrapped as one function of (variables, parameters)
and called with a parameter vector whose free entries are new variables ``v``. So one
solve returns the best design inside the bounds together with its trajectory, and its
states, controls and multipliers are those of the fixed program at that design (it
warm-starts the fixed program there and back). The bounds ``lo <= v <= hi`` are the
program's first rows, so the multipliers of the fixed program follow them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from actuopt.errors import ActuoptError
from actuopt.ocp.transcription import Guess, RawSolution, Transcription
from actuopt.ocp.transcription.base import SolverPair, solve_in_turn


@dataclass
class FreeSolution:
    """A solve of the freed program: the raw solution (as the fixed program at the found
    design would give it), the free values and the parameter vector they make."""

    raw: RawSolution
    values: np.ndarray
    parameters: np.ndarray
    bound_multipliers: np.ndarray  # of the rows lo <= v <= hi (CasADi's sign)


class FreeProgram:
    """``transcription``'s program with parameter entries freed.

    ``free`` lists, per free variable, the names of the parameter entries it sets
    (``("hip_ratio",)``; a 1DoF leg's link length sets both ``thigh_length`` and
    ``shank_length``). ``total`` (indices of free variables) ties their sum to its value
    at the guess: a fixed total leg length. ``start_rows`` adds the joint limits and
    ground clearances at the start pose (the fixed program leaves them to the config's
    validation, which cannot see lengths that move). ``linear``: rows ``lo <= A v <= hi``
    as ``(A, lo, hi)`` (a ratio profile's bounds and slope between its knots).
    """

    def __init__(self, transcription: Transcription, free: tuple[tuple[str, ...], ...],
                 total: tuple[int, ...] = (), start_rows: bool = False, linear=None):
        self.transcription = tr = transcription
        self.free = free
        self.total = total
        self.linear = linear
        opti = tr.opti
        k = len(free)
        program = ca.Function("program", [opti.x, opti.p], [opti.f, opti.g])
        x, v = ca.MX.sym("x", opti.nx), ca.MX.sym("v", k)
        names = tr.task.parameter_names
        p = ca.MX.sym("p", len(names))
        self.entries = {names.index(name): i for i, names_i in enumerate(free)
                        for name in names_i}
        p_free = ca.vertcat(*[v[self.entries[i]] if i in self.entries else p[i]
                              for i in range(len(names))])
        f, g = program(x, p_free)
        rows = [v, g]
        if total:
            rows.append(sum(v[i] for i in total))
        if start_rows:
            task = tr.task
            rows.append(task.state_slacks(task.start_state(p_free), p_free))
        if linear is not None:
            rows.append(ca.mtimes(ca.DM(linear[0]), v))
        lo, hi = ca.MX.sym("lo", k), ca.MX.sym("hi", k)
        self.nlp = {"x": ca.vertcat(x, v), "p": ca.vertcat(p, lo, hi), "f": f,
                    "g": ca.vertcat(*rows)}
        self.k, self.nx, self.ng = k, opti.nx, opti.ng
        self.n_start = int(rows[-1 if linear is None else -2].numel()) if start_rows else 0
        self._p_free = ca.Function("p_free", [v, p], [p_free])
        self._build_solvers()

    def _build_solvers(self):
        options = self.transcription.task.config.solver
        self._plugin = {"expand": True, "print_time": False, "error_on_fail": False,
                        "detect_simple_bounds": True}
        self._ipopt = {"print_level": 0, "sb": "yes", "max_iter": options.max_iter,
                       "tol": options.tol, **self.transcription.ipopt_options}
        # The same warm-start settings as the fixed program (transcription.base).
        self._warm_options = dict(self._ipopt, warm_start_init_point="yes",
                                  mu_init=options.warm_start_barrier, warm_start_bound_push=1e-5,
                                  warm_start_slack_bound_push=1e-5,
                                  warm_start_mult_bound_push=1e-5)
        # Each built where its turn first comes (a cold start without multipliers, a warm
        # start that failed): building one expands the whole program.
        self._solvers = SolverPair("free_", self.nlp, self._plugin, self._ipopt,
                                   self._warm_options)

    def parameters_at(self, values, parameters) -> np.ndarray:
        """The fixed program's parameter vector with the free entries set to ``values``."""
        return np.asarray(self._p_free(values, parameters)).ravel()

    def solve(self, parameters: np.ndarray, lo, hi, values, guess: Guess) -> FreeSolution:
        """Solve from ``guess`` (a solution of the fixed program at ``values``): with its
        multipliers as a warm start, else cold; a failed warm start is retried cold."""
        tr = self.transcription
        parameters = np.asarray(parameters, float)
        values = np.clip(np.asarray(values, float), lo, hi)
        p0 = self.parameters_at(values, parameters)
        lbg, ubg = (np.asarray(b).ravel() for b in tr._bounds(p0))
        moved = self.parameters_at(values * 1.01, parameters)
        if not np.allclose(lbg, np.asarray(tr._bounds(moved)[0]).ravel()):
            raise ActuoptError("the program's constraint bounds depend on a freed parameter")
        extra_lo = [0.0] * (1 if self.total else 0) + [0.0] * self.n_start
        extra_hi = [0.0] * (1 if self.total else 0) + [np.inf] * self.n_start
        if self.total:  # the sum keeps its value at the guess
            extra_lo[0] = extra_hi[0] = float(sum(values[i] for i in self.total))
        if self.linear is not None:
            extra_lo += list(self.linear[1])
            extra_hi += list(self.linear[2])
        lbg = np.concatenate([lo, lbg, extra_lo])
        ubg = np.concatenate([hi, ubg, extra_hi])
        x0 = np.concatenate([np.asarray(tr._pack(*tr.initial_values(guess, p0))).ravel(), values])
        p = np.concatenate([parameters, lo, hi])
        n_extra = len(extra_lo)
        attempts = []
        if guess.multipliers is not None:
            attempts.append((lambda: self._solvers.get("warm"), np.concatenate(
                [np.zeros(self.k), guess.multipliers, np.zeros(n_extra)])))
        attempts.append((lambda: self._solvers.get("cold"), np.zeros(self.k + self.ng + n_extra)))
        started = time.perf_counter()
        out, stats, iterations, _ = solve_in_turn(attempts, x0, p, lbg, ubg)
        elapsed = time.perf_counter() - started
        if out is None:
            raw = tr._failed(guess, "free program crashed", elapsed)
            return FreeSolution(raw, values, p0, np.zeros(self.k))
        xv = np.asarray(out["x"]).ravel()
        found = xv[self.nx:]
        p_found = self.parameters_at(found, parameters)
        states, controls, stance, objective, force, *extra = tr._unpack(xv[: self.nx], p_found)
        lam = np.asarray(out["lam_g"]).ravel()
        raw = RawSolution(
            success=bool(stats.get("success", False)),
            status=str(stats.get("return_status", "unknown")), iterations=iterations,
            solve_time=elapsed, objective=float(objective),
            states=np.asarray(states).reshape(tr.states.shape),
            controls=np.asarray(controls).reshape(tr.controls.shape),
            stance_time=float(stance), ground_force=np.asarray(force).ravel(),
            multipliers=lam[self.k: self.k + self.ng], start=f"free from {guess.name}",
            extra={name: np.asarray(value) for name, value in zip(tr._extra_names, extra)},
            cost=float(out["f"]))
        return FreeSolution(raw, found, p_found, lam[: self.k])


_FREE: dict[tuple, FreeProgram] = {}


def free_program(transcription: Transcription, free, total=(), start_rows=False,
                 linear=None) -> FreeProgram:
    """The freed program of ``transcription``, built once per process and freeing."""
    rows = None if linear is None else tuple(np.asarray(m, float).tobytes() for m in linear)
    key = (id(transcription), tuple(free), tuple(total), start_rows, rows)
    if key not in _FREE:
        _FREE[key] = FreeProgram(transcription, tuple(free), tuple(total), start_rows, linear)
    return _FREE[key]


_GRADIENTS: dict[int, ca.Function] = {}


def parameter_gradient(transcription: Transcription, raw: RawSolution, parameters):
    """The gradient of the fixed program's optimal *cost* with respect to its parameter
    vector, by the envelope theorem: the partial derivative of the Lagrangian
    ``f + lam_g' g`` at the solution (the bounds of ``g`` do not depend on the
    parameters that are freed here; checked against finite differences of re-solved
    neighbours in tests/optimize/test_optimize.py)."""
    tr = transcription
    if id(tr) not in _GRADIENTS:
        opti = tr.opti
        lam = ca.MX.sym("lam", opti.ng)
        lagrangian = opti.f + ca.dot(lam, opti.g)
        _GRADIENTS[id(tr)] = ca.Function("dLdp", [opti.x, opti.p, lam],
                                         [ca.gradient(lagrangian, opti.p)])
    x = tr._pack(*tr.initial_values(raw.as_guess(), parameters))
    return np.asarray(_GRADIENTS[id(tr)](x, parameters, raw.multipliers)).ravel()
