"""The optimal gear ratios directly: free ratios in the transcribed program, globalized
by a multistart lattice, checked like any design, with their sensitivity.

``optimize(config, (lo, hi), (lo, hi))`` returns an :class:`Optimum`;
``write_optimum(optimum, folder)`` writes ``folder/optimum.json``. How it works:
docs/guide/optimize.md.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

from actuopt.config import Config
from actuopt.errors import ActuoptError
from actuopt.optimize.record import OPTIMUM_KEYS, Optimum, write_optimum
from actuopt.config.gearbox_map import clip_to_map
from actuopt.config.ranges import check_constant_ratio, joint_bounds
from actuopt.optimize.priced import gearbox_at

__all__ = ["OPTIMUM_KEYS", "Optimum", "optimize", "write_optimum"]

# A polished optimum may sit this far (relative) above the best lattice design in what
# the program minimizes, or below it in height in the height search: the solver's
# tolerance.
COST_TOLERANCE = 1e-9
HEIGHT_TOLERANCE = 1e-6


def optimize(config: Config, hip_bounds, knee_bounds=None, *, from_dir=None, workers=None,
             design=(), observer=None, lattice_points: int | None = None,
             warm=None) -> Optimum:
    """The best design with gear ratios inside the bounds, checked, with its 1% region.

    A small lattice of designs is solved the robust way (every start, checked), the best
    basins are polished with the ratios free, and the optimum is re-solved at its
    ratios, checked and refined like any design (docs/guide/optimize.md).

    Parameters
    ----------
    config : Config
        The resolved configuration.
    hip_bounds, knee_bounds : (float, float)
        ``(lo, hi)`` of each ratio (``knee_bounds`` None for a 1DoF leg).
    from_dir : path, optional
        A sweep folder of the same configuration whose designs (inside the bounds) serve
        as the lattice.
    workers : int, optional
        Local processes for the lattice and the neighbours (default: the available cores).
    design : sequence of str, optional
        Further design variables freed with the ratios (``leg.thigh_length``, ...).
    observer : SweepObserver, optional
        Hears of the lattice's designs.
    lattice_points : int, optional
        Lattice points per axis.
    warm : Optimum or JumpResult, optional
        An earlier optimum of a configuration of the same structure (a parameter
        study's previous value): instead of the lattice, its design is solved here (every
        configured start plus a warm start from its solution) and polished.

    Returns
    -------
    Optimum
        The optimal ratios, ``height_m``, ``checked``, ``one_percent_region``,
        ``gradient``, ``hessian`` and the optimum's own ``result``.

    Examples
    --------
    >>> import actuopt
    >>> from actuopt.optimize import optimize
    >>> config = actuopt.load_config("mini-cheetah-1dof", overrides=[
    ...     "task.intervals=16", 'task.landing="none"', "simulator.replay=false"])
    >>> optimum = optimize(config, (8.0, 13.0), workers=1, lattice_points=2)
    >>> 10 < optimum.hip_ratio < 11, optimum.checked, optimum.one_percent_region["knee"]
    (True, True, None)
    """
    from actuopt.optimize.design import design_spec
    from actuopt.optimize.search import read_lattice, solve_lattice

    started = time.perf_counter()
    check_constant_ratio(config, "optimize (without a profile)")
    bounds, clipped = clip_to_map(config, joint_bounds(config.leg.dof, hip_bounds, knee_bounds))
    spec = design_spec(config, design)
    if warm is not None:
        lattice = _continued(config, getattr(warm, "result", warm))
    elif from_dir is not None:
        lattice = read_lattice(config, from_dir, bounds)
    else:
        lattice = solve_lattice(config, bounds, lattice_points, workers, observer)
    optimum = _from_lattice(config, bounds, lattice, spec, started, workers)
    return replace(optimum, gearbox=gearbox_at(config, optimum.ratios, clipped))


def _continued(config, previous):
    """A one-design lattice: ``previous``'s ratios solved in ``config``, warm from it."""
    from actuopt.problem import JumpProblem, diagnose_design
    from actuopt.result import design_key
    from actuopt.sweep import SweepResult
    from actuopt.sweep.table import results_table

    hip, knee = previous.ratios
    result = diagnose_design(config, JumpProblem(config).solve(hip, knee, warm=previous))
    return SweepResult(config, results_table([result]), {design_key(hip, knee): result})


def _from_lattice(config, bounds, lattice, spec, started, workers) -> Optimum:
    from actuopt.optimize.design import config_with
    from actuopt.optimize.search import basins, completed, lattice_config, polish
    from actuopt.optimize.sensitivity import Neighbours
    from actuopt.problem import JumpProblem

    # The designs on the way skip what adds columns but no height (the landing in
    # "check" mode, the MuJoCo replay), as the lattice's do; the answer gets them.
    problem = JumpProblem(lattice_config(config))
    starts = basins(lattice)
    if not starts:
        raise ActuoptError("no design of the lattice could be solved; widen the bounds")
    solves = int(sum(r.starts for r in lattice.results.values()))
    polished = polish(problem, starts, bounds, spec, workers)
    solves += len(starts)
    result, polished_used = _checked_optimum(problem, polished, starts[0], spec)
    solves += 1
    answer_config = config
    if polished_used is not None and not spec.empty:  # the optimal leg's own problem
        problem = JumpProblem(result.config)
        answer_config = config_with(config, spec.values(polished_used))
    ratios = tuple(r for r in result.ratios if r is not None)
    neighbours = Neighbours(problem, {_key(ratios): result.solution}, workers)
    for r in lattice.results.values():  # lattice designs: warm-start sources too
        if r.success and r.solution is not None:
            neighbours.solved.setdefault(_key([x for x in r.ratios if x is not None]),
                                         r.solution)
    if spec.empty:
        result, solved = _best_by_height(problem, result, neighbours, bounds)
        solves += solved
    result = completed(JumpProblem(answer_config), result)
    found = _sensitivity(problem, result, neighbours, bounds)
    return Optimum(
        **found, starts=len(lattice.results), polished=len(starts),
        solves=solves + neighbours.solves, lattice=lattice.table,
        design=spec.values(polished_used) if polished_used is not None else {},
        bounds={"hip": list(bounds[0]), "knee": list(bounds[1]) if len(bounds) == 2 else None},
        elapsed_s=time.perf_counter() - started)


def _best_by_height(problem, result, neighbours, bounds):
    """The answer is the highest design: every solve maximizes the height minus the prices
    on the stance time and the torque rate (or, in the paper's formulation, the centre of
    mass's apex), so the polished ratios need not give the most height. From them, Newton
    steps on the re-solved heights (and, where they stop short of a stationary point, a
    derivative-free search) find it; that design, re-solved warm and checked like any,
    is the optimum."""
    from types import SimpleNamespace

    import numpy as np

    from actuopt.optimize.design import design_spec
    from actuopt.optimize.height import (GRADIENT_TOLERANCE, best_ratios_by_height,
                                         maximizes_height, newton_height)

    ratios = [r for r in result.ratios if r is not None]
    if maximizes_height(problem.config):  # the prices move the optimum a little: Newton
        best, height, gradient = newton_height(neighbours, ratios, result.height_m, bounds)
        lo, hi = (np.array([b[i] for b in bounds]) for i in (0, 1))
        interior = (np.array(best) > lo) & (np.array(best) < hi)
        searching = np.any(interior & (np.abs(gradient) >= GRADIENT_TOLERANCE))
    else:  # another objective (the apex), its optimum farther away: a search
        best, height, searching = ratios, result.height_m, True
    if searching:
        searched, searched_height = best_ratios_by_height(neighbours, best, bounds)
        if searched_height > height:
            best, height = searched, searched_height
    if not height > result.height_m * (1 + HEIGHT_TOLERANCE):
        return result, 1
    found = SimpleNamespace(values=np.array(best), raw=neighbours.raw(best))
    chosen, _ = _checked_optimum(problem, [found], result, design_spec(problem.config, ()),
                                 by_height=True)
    return chosen, 2


def _key(ratios) -> tuple:
    return tuple(round(float(r), 10) for r in ratios)


def _checked_optimum(problem, polished, best_lattice, spec, by_height=False):
    """The optimum as a design: the best polished solution re-solved at its ratios by
    the fixed program (warm: it is that program's solution there), checked, flagged,
    refined where the check fails. Solutions compare by what the program minimizes (the
    polish and the lattice alike; ``by_height``: by the height, as the height search
    does): a polish no better than the lattice's best is not kept."""
    from actuopt.optimize.design import config_with
    from actuopt.problem import JumpProblem, settle

    config = problem.config

    def better(result) -> bool:
        if by_height:
            return result.height_m >= best_lattice.height_m * (1 - HEIGHT_TOLERANCE)
        return result.solution.cost <= best_lattice.solution.cost + COST_TOLERANCE * abs(
            best_lattice.solution.cost)

    chosen, used = best_lattice, None
    for solution in sorted(polished, key=lambda s: s.raw.cost):
        at = problem
        if not spec.empty:  # the design variables moved: the problem of that leg
            config = config_with(problem.config, spec.values(solution))
            at = JumpProblem(config)
        values = [float(v) for v in solution.values[: problem.task.dof]]
        args = (values[0], values[1]) if len(values) == 2 else (values[0], None)
        runs = at.attempts(*args, warm=(solution.raw.as_guess("polished"),), kinds=())
        result = at.assess(*args, runs)
        if result.success and better(result):
            chosen, used = result, solution
            break
        config = problem.config
    return settle(config, chosen), used


def _sensitivity(problem, result, neighbours, bounds) -> dict:
    """The optimum's gradient, Hessian and 1% region, as fields of :class:`Optimum`."""
    from actuopt.optimize.region import local_axes, local_map, region_contour
    from actuopt.optimize.sensitivity import (generalized_gradient, height_hessian,
                                              height_slopes, interval_end,
                                              objective_gradient, region_widths)

    ratios = [r for r in result.ratios if r is not None]
    height = result.height_m
    from_multipliers = objective_gradient(problem, result.solution, ratios)
    left, right = height_slopes(neighbours, ratios)
    gradient = generalized_gradient(left, right)
    _, hessian = height_hessian(neighbours, ratios, height)
    widths = region_widths(hessian, height, bounds)
    contour = region_map = curve = None
    if len(ratios) == 1:
        ends = [interval_end(neighbours, ratios[0], height, side, bounds[0][i], widths[0])
                for i, side in ((0, -1), (1, +1))]
        region = {"hip": ends, "knee": None}
        points = sorted((k[0], neighbours.height(list(k))) for k in neighbours.solved)
        curve = {"ratio": [p[0] for p in points], "height_m": [p[1] for p in points]}
    else:
        axes = local_axes(ratios, widths, bounds)
        heights = local_map(neighbours, axes, ratios)
        contour, region = region_contour(axes, heights, height)
        region_map = {"hip": axes[0].tolist(), "knee": axes[1].tolist(),
                      "height_m": heights.tolist()}
    check = result.check
    return dict(
        hip_ratio=float(ratios[0]), knee_ratio=float(ratios[1]) if len(ratios) == 2 else None,
        height_m=float(height), checked=bool(result.passed),
        check_error=float(check.check_error) if check is not None else math.nan,
        one_percent_region=region, gradient=gradient, hessian=hessian, result=result,
        region_contour=contour, region_map=region_map, objective_gradient=from_multipliers,
        height_slopes={"left": left, "right": right}, curve=curve)
