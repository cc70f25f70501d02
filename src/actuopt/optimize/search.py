"""Globalization: a coarse lattice of designs solved by the engine's robust sweep (or a
sweep folder read back), then the ratios freed and the best few basins polished."""

from __future__ import annotations

import dataclasses
import functools
import json
import time
from pathlib import Path

import numpy as np

from actuopt.config import Config
from actuopt.errors import ActuoptError
from actuopt.optimize.program import FreeSolution, free_program
from actuopt.problem import JumpProblem
from actuopt.engine.progress import SweepObserver
from actuopt.result import JumpResult, design_key
from actuopt.engine.store import STORE_NAME, SweepStore
from actuopt.sweep import SweepResult
from actuopt.sweep.table import results_table

# Lattice points per axis, cell centres on a log scale: no point sits on a bound (where a
# ratio of 1 may not even hold the leg up), and the low ratios, where the height changes
# fastest and the physical 2DoF leg's deep-crouch optima live, get as many points as the
# high ones. Each point is a full robust solve (every configured start, the check), so
# the lattice is small; the polish does the rest.
LATTICE_POINTS = {1: 5, 2: 3}
# The lattice designs whose basins are polished: the best, and the best of another
# family if there is one (a solution's family: the start it came from, a deep crouch or
# a straight push), else the second best. Two: one round of two workers.
POLISHED_BASINS = 2


def lattice_values(bounds, points: int) -> np.ndarray:
    """``points`` cell centres of the interval on a log scale, rounded to 0.001."""
    lo, hi = bounds
    return np.round(lo * (hi / lo) ** ((np.arange(points) + 0.5) / points), 3)


def _lattice_design(config: Config, ratios) -> JumpResult:
    """A lattice design, solved from every configured start (the lattice is the multistart
    itself: no continuation from designs around it)."""
    from actuopt.problem.jump import solve

    return solve(config, *ratios, continuation=False)


def lattice_config(config: Config) -> Config:
    """The configuration the lattice's designs are solved in. The lattice only picks the
    basins to polish: its designs skip the landing assessment (in "check" mode it adds
    columns, not height) and the MuJoCo replay (columns and a warning flag, no height),
    which the optimum gets (:func:`completed`)."""
    update = {}
    if config.task.landing == "check":
        update["task"] = config.task.model_copy(update={"landing": "none"})
    if config.simulator.replay:
        update["simulator"] = config.simulator.model_copy(update={"replay": False})
    return config.model_copy(update=update) if update else config


def completed(problem: JumpProblem, result: JumpResult) -> JumpResult:
    """A lattice design, taken as the optimum, with what the lattice left out: its
    landing and its MuJoCo replay, in the optimum's own configuration."""
    solved_in, config = result.config, problem.config
    if solved_in is None or solved_in == config:
        return result
    result = dataclasses.replace(result, config=config)
    if solved_in.task.landing != config.task.landing:
        result = problem.landed(result)
    if solved_in.simulator.replay != config.simulator.replay:
        result = problem.simulated(result)
    return result


def solve_lattice(config: Config, bounds, points: int | None, workers,
                  observer: SweepObserver | None) -> SweepResult:
    """The coarse lattice: each design solved as :func:`actuopt.problem.jump.solve` does (every
    configured start, the best checked, refined where the check fails), in parallel.
    Continuation between lattice designs would start from too far away to help."""
    from actuopt.engine.pool import fork_map
    from actuopt.problem.jump import transcription_for

    started = time.perf_counter()
    observer = observer or SweepObserver()
    points = points or LATTICE_POINTS[config.leg.dof]
    axes = [lattice_values(b, points) for b in bounds]
    designs = [(float(h), float(k)) for h in axes[0] for k in axes[1]] if len(axes) == 2 \
        else [(float(h), None) for h in axes[0]]
    transcription_for(config)  # built before the workers fork: they inherit it
    observer.started(total=len(designs), stored=0, batches=1, failed=0,
                     backend=f"optimize lattice, {workers or 'default'} workers")
    solved_as = lattice_config(config)
    results = fork_map(functools.partial(_lattice_design, solved_as), designs, workers,
                           on_done=lambda r: observer.design("lattice", r.success))
    table = results_table(results)
    elapsed = time.perf_counter() - started
    observer.finished(table, elapsed)
    return SweepResult(config, table, {design_key(*r.ratios): r for r in results}, elapsed)


def read_lattice(config: Config, folder: Path, bounds) -> SweepResult:
    """The designs of sweep folder ``folder`` inside the bounds, refused (one line) when
    the folder holds no sweep or a sweep of another configuration."""
    folder = Path(folder)
    if not (folder / STORE_NAME).is_file():
        raise ActuoptError(f"--from {folder}: no sweep store there ({STORE_NAME})")
    store = SweepStore(folder)
    try:
        meta = store.meta()
        if meta.get("fingerprint") != config.fingerprint():
            raise ActuoptError(f"--from {folder} holds a sweep of another configuration "
                               f"(fingerprint {meta.get('fingerprint')}, this one "
                               f"{config.fingerprint()})")
        grid = json.loads(meta.get("grid", "null") or "null")
        if grid is None:
            raise ActuoptError(f"--from {folder}: the store records no grid")
        knees = grid["knee"] or [None]
        keys = [design_key(h, k) for h in grid["hip"] for k in knees]
        found = store.load(keys)
    finally:
        store.close()
    inside = {k: r for k, r in found.items() if _inside(k, bounds)}
    if not inside:
        raise ActuoptError(f"--from {folder}: no design of that sweep lies inside the bounds")
    ordered = [inside[k] for k in sorted(inside, key=lambda k: (k[0], k[1] or 0))]
    return SweepResult(config, results_table(ordered), inside)


def _inside(key, bounds) -> bool:
    values = [key[0]] if key[1] is None else list(key)
    return all(lo <= v <= hi for v, (lo, hi) in zip(values, bounds))


def basins(lattice: SweepResult, count: int = POLISHED_BASINS) -> list:
    """The lattice designs to polish (JumpResults): the best by height, then the best of
    each start family not yet chosen, then the next best, ``count`` in all."""
    solved = sorted((r for r in lattice.results.values() if r.success and r.solution is not None),
                    key=lambda r: -r.height_m)
    chosen, families = [], set()
    for result in solved:
        if len(chosen) < count and (not chosen or result.best_start not in families):
            chosen.append(result)
            families.add(result.best_start)
    chosen += [r for r in solved if all(r is not c for c in chosen)][: count - len(chosen)]
    return chosen


def _polish_one(config: Config, spec, bounds, start: JumpResult) -> FreeSolution:
    problem = JumpProblem(config)
    program = free_program(problem.transcription, spec.free, spec.total,
                           start_rows=not spec.empty)
    every = list(bounds) + list(spec.bounds)
    lo = np.array([b[0] for b in every], float)
    hi = np.array([b[1] for b in every], float)
    values = np.array([r for r in start.ratios if r is not None] + list(spec.initial), float)
    return program.solve(problem.parameters(*start.ratios), lo, hi, values,
                         start.solution.as_guess("lattice"))


def polish(problem: JumpProblem, starts: list, bounds, spec, workers=None) -> list[FreeSolution]:
    """Free the ratios (and ``spec``'s design variables) and solve from each start
    design's solution (warm), in parallel; the successful solves, best first."""
    from actuopt.engine.pool import fork_map

    free_program(problem.transcription, spec.free, spec.total, start_rows=not spec.empty)
    solutions = fork_map(functools.partial(_polish_one, problem.config, spec, bounds),
                             starts, workers)
    solutions = [s for s in solutions if s.raw.usable]
    return sorted(solutions, key=lambda s: -problem.task.height(s.raw.states[:, -1],
                                                                 s.parameters))
