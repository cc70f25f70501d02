"""How the optimal height moves around the optimum: the gradient from the multipliers,
the Hessian from re-solved neighbours, and the 1% region.

Every neighbour is a fixed-ratio solve of the same program, warm-started from the
nearest design solved so far (the optimum, a lattice design or another neighbour), so
each costs a fraction of a cold solve.
"""

from __future__ import annotations

import math

import numpy as np

from actuopt.optimize.program import parameter_gradient
from actuopt.problem import JumpProblem
from actuopt.ocp.transcription import RawSolution

REGION_DROP = 0.01  # the 1% region: designs within this share of the optimal height


def _solve_near(config, task):
    """One neighbour: warm from ``source``; if that fails, the configured cold starts."""
    ratios, source = task
    problem = JumpProblem(config)
    args = (ratios[0], ratios[1]) if len(ratios) == 2 else (ratios[0], None)
    run = problem.warm_solve(*args, source, "neighbour")
    solves = 1
    if not run.usable:  # a warm start that slid off
        runs = [r for r in problem.attempts(*args) if r.usable]
        solves += len(config.solver.starts)
        run = max(runs, key=lambda r: r.objective) if runs else None
    return ratios, run, solves


def _distance(a, b) -> float:
    return sum((x - y) ** 2 for x, y in zip(a, b))


def _nearest_of(solved: dict, ratios) -> RawSolution:
    return solved[min(solved, key=lambda k: _distance(k, ratios))]


def _solve_chain(config, task):
    """Points solved one after the other, each warm from the nearest of ``sources`` and
    of the points solved before it in the chain."""
    keys, sources = task
    solved, out = dict(sources), []
    for key in keys:
        _, run, solves = _solve_near(config, (key, _nearest_of(solved, key)))
        if run is not None:
            solved[key] = run
        out.append((key, run, solves))
    return out


class Neighbours:
    """Fixed-ratio solves around the optimum, each warm-started from the nearest design
    solved before it; :meth:`solve_many` spreads independent ones over processes."""

    def __init__(self, problem: JumpProblem, solved: dict[tuple, RawSolution], workers=None):
        self.problem = problem
        self.solved = {k: v for k, v in solved.items() if v.usable}  # ratios -> raw
        self.failed: set[tuple] = set()
        self.solves = 0
        self.workers = workers

    @staticmethod
    def key(ratios) -> tuple:
        return tuple(round(float(r), 10) for r in ratios)

    def _nearest(self, ratios) -> RawSolution:
        return _nearest_of(self.solved, ratios)

    def solve_many(self, points, origin=None):
        """Solve every point not solved yet, in parallel. Without ``origin`` each is
        warm-started from its nearest design solved before (independent solves); with
        it, the points are split into one chain per worker by the side of ``origin``
        they lie on along the first ratio, and each chain is solved outward from
        ``origin``, each point warm from its nearest design solved so far (a nearer
        start: fewer iterations)."""
        from functools import partial

        from actuopt.engine.pool import available_cores, fork_map

        todo = []
        for point in points:
            key = self.key(point)
            if key not in self.solved and key not in self.failed and key not in todo:
                todo.append(key)
        if origin is None:  # one task per point, with its nearest solved design
            tasks = []
            for key in todo:
                near = min(self.solved, key=lambda k: _distance(k, key))
                tasks.append(((key,), {near: self.solved[near]}))
        else:
            by_distance = sorted(todo, key=lambda k: _distance(k, origin))
            chains = [[k for k in by_distance if k[0] < origin[0]],
                      [k for k in by_distance if k[0] >= origin[0]]]
            if (self.workers or available_cores()) <= 1:
                chains = [by_distance]
            tasks = [(tuple(chain), self.solved) for chain in chains if chain]
        finished = fork_map(partial(_solve_chain, self.problem.config), tasks, self.workers)
        for key, run, solves in (item for chain in finished for item in chain):
            self.solves += solves
            if run is None:
                self.failed.add(key)
            else:
                self.solved[key] = run

    def raw(self, ratios) -> RawSolution | None:
        key = self.key(ratios)
        if key not in self.solved and key not in self.failed:
            _, run, solves = _solve_near(self.problem.config, (key, self._nearest(key)))
            self.solves += solves
            if run is None:
                self.failed.add(key)
            else:
                self.solved[key] = run
        return self.solved.get(key)

    def height(self, ratios) -> float:
        run = self.raw(ratios)
        if run is None:
            return math.nan
        key = self.key(ratios)
        args = (key[0], key[1]) if len(key) == 2 else (key[0], None)
        return float(self.problem.task.height(run.states[:, -1], self.problem.parameters(*args)))


def objective_gradient(problem: JumpProblem, raw: RawSolution, ratios) -> list[float]:
    """d(optimal objective)/d(ratio) per joint, from the multipliers (envelope theorem).

    The objective is what the program maximizes: the height minus the prices on the
    stance time and the torque rate (zero when those are off); the program minimizes its
    negative, hence the sign. A ratio that sets several entries (the half-robot's hind
    and front legs) moves them all: its derivative is their sum.
    """
    p = problem.parameters(*ratios) if len(ratios) == 2 else problem.parameters(ratios[0])
    grad = parameter_gradient(problem.transcription, raw, p)
    task = problem.task
    index = {name: i for i, name in enumerate(task.parameter_names)}  # the task's own order
    return [float(-sum(grad[index[name]] for name in entries))
            for entries in task.ratio_entries()[: len(ratios)]]


def step_for(ratio: float) -> float:
    """Finite-difference step of the Hessian in gear ratio: 1% of it, at least 0.02."""
    return max(0.02, 0.01 * ratio)


# The gradient's step: small, since the height is not quadratic at the Hessian's step.
# The height of the discrete problem is smooth only piecewise (each change of the mesh
# nodes' active constraints is a kink): its one-sided slopes are measured at this step.
GRADIENT_STEP_SHARE = 0.002


def height_slopes(neighbours: "Neighbours", ratios) -> tuple[list[float], list[float]]:
    """The height's one-sided slopes along each ratio, ``(left, right)`` [m per unit
    ratio], by re-solved neighbours at ``GRADIENT_STEP_SHARE`` of each ratio."""
    r = np.asarray(ratios, float)
    height = neighbours.height(list(r))
    points = []
    for i in range(len(r)):
        step = np.eye(len(r))[i] * max(1e-3, GRADIENT_STEP_SHARE * r[i])
        points.append((r - step, r + step, step[i]))
    neighbours.solve_many([p for down, up, _ in points for p in (down, up)])
    left = [(height - neighbours.height(list(down))) / width for down, _, width in points]
    right = [(neighbours.height(list(up)) - height) / width for _, up, width in points]
    return [float(v) for v in left], [float(v) for v in right]


def generalized_gradient(left, right) -> list[float]:
    """The gradient a maximum reports: zero along a ratio where the height falls to both
    sides (a smooth maximum to within the step, or a kink where an active set changes),
    else the central difference."""
    return [0.0 if lo >= 0 >= hi else (lo + hi) / 2 for lo, hi in zip(left, right)]


def height_hessian(neighbours: Neighbours, ratios, height: float):
    """Central differences of the re-solved optimal heights: (gradient, Hessian)."""
    r = np.asarray(ratios, float)
    n = len(r)
    steps = np.array([step_for(x) for x in r])
    unit = np.eye(n)
    axial = [(r + steps[i] * unit[i], r - steps[i] * unit[i]) for i in range(n)]
    diagonal = [r + np.array([a * steps[0], b * steps[1]])
                for a, b in ((1, 1), (1, -1), (-1, 1), (-1, -1))] if n == 2 else []
    neighbours.solve_many([p for pair in axial for p in pair] + diagonal)
    grad, hess = np.zeros(n), np.zeros((n, n))
    for i, (up_point, down_point) in enumerate(axial):
        up, down = neighbours.height(up_point), neighbours.height(down_point)
        grad[i] = (up - down) / (2 * steps[i])
        hess[i, i] = (up - 2 * height + down) / steps[i] ** 2
    if n == 2:
        corners = [neighbours.height(p) for p in diagonal]
        hess[0, 1] = hess[1, 0] = (corners[0] - corners[1] - corners[2] + corners[3]) / (
            4 * steps[0] * steps[1])
    return grad.tolist(), hess.tolist()


def region_widths(hessian, height: float, bounds) -> list[float]:
    """Half-widths of the quadratic model's 1% region (its bounding box), or a quarter of
    each bound's range where the model is not concave."""
    hess = np.asarray(hessian, float)
    ranges = [hi - lo for lo, hi in bounds]
    try:
        concave = bool(np.all(np.linalg.eigvalsh(hess) < 0))
    except np.linalg.LinAlgError:
        concave = False
    if not concave:
        return [0.25 * w for w in ranges]
    inverse = np.linalg.inv(-hess)
    return [float(min(max(math.sqrt(2 * REGION_DROP * height * inverse[i, i]), 0.05 * w), w))
            for i, w in enumerate(ranges)]


def interval_end(neighbours: Neighbours, ratio: float, height: float, side: int, bound: float,
                 width: float, xtol: float = 0.01) -> float:
    """Where the optimal height falls to 99% of ``height`` on one side of ``ratio``
    (``bound`` if it stays above): bracketed outward, then bisected (each point a
    warm-started re-solve)."""
    target = (1 - REGION_DROP) * height
    inner, step = ratio, width
    while True:
        outer = ratio + side * step
        if side * (outer - bound) >= 0:
            outer = bound
        h = neighbours.height([outer])
        if not h >= target:  # NaN (no solution) counts as below
            break
        if outer == bound:
            return float(bound)
        inner, step = outer, 1.6 * step
    # Regula falsi, safeguarded by bisection, on the warm-started heights.
    h_in, h_out = neighbours.height([inner]), h
    while abs(outer - inner) > xtol:
        if math.isfinite(h_out) and h_in != h_out:
            middle = inner + (target - h_in) * (outer - inner) / (h_out - h_in)
            middle = min(max(middle, min(inner, outer) + 0.1 * abs(outer - inner)),
                         max(inner, outer) - 0.1 * abs(outer - inner))
        else:
            middle = 0.5 * (inner + outer)
        h_mid = neighbours.height([middle])
        if h_mid >= target:
            inner, h_in = middle, h_mid
        else:
            outer, h_out = middle, h_mid
    return float(0.5 * (inner + outer))
