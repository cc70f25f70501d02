"""Sweeps over gear-ratio grids, robust to local optima and checked for accuracy.

Each design is solved from every configured start plus continuation from its solved
neighbours (a forward pass from the left/upper neighbours, then a backward pass from
the right/lower ones), and the best is kept. Designs then get their cross-design
flags (``no_jump``) and artefact diagnosis:

* ``local_optimum``: some start converged to a worse solution of the same discrete
  problem than the one reported (the start names are listed in ``trapped_starts``);
* ``discretization``: the design's check error (``simulate.resimulate``: open-loop or
  tracked re-simulation) is above ``solver.accuracy``; the continuous-time answer
  differs from the discrete one.

Designs that fail the check (``solver.refine = "failed_checks"``) or are anomalous
(``no_jump``) are re-solved on a finer mesh (``refined_height_m``, with its own check).
``checked_height_m`` is the height that passed its check, if any: the sweep's answer
(:attr:`SweepResult.best_checked`) is chosen among those.
"""

from __future__ import annotations

import functools
import math
import re
import time
from dataclasses import dataclass, field
from typing import Callable, NamedTuple

import numpy as np
import pandas as pd

from actuopt.config import Config
from actuopt.errors import ConfigError
from actuopt.execution import Backend, LocalBackend, Task, TaskDone
from actuopt.guard import DesignTimeout, deadline, failed_result, nonfinite_reason, one_line
from actuopt.solve import (ROW_KEYS, DesignSolver, JumpResult, design_flags, design_ratios,
                           start_spread, usable)
from actuopt.store import SweepStore, design_key

COLUMNS = list(ROW_KEYS) + ["trapped_starts", "refined_height_m", "refined_check_error",
                             "checked_height_m"]
# A batch (one task) is this many designs or more, in whole hip rows: seconds of work.
# The split depends on the grid only, so that results do not depend on the back end
# or on the number of workers, and a resumed sweep solves the same batches again.
BATCH_DESIGNS = 8
# Refinements (a few cold solves on a finer mesh each) go to the workers this many a task.
REFINE_DESIGNS = 2
MAX_RANGE_VALUES = 100_000  # per range: a typo, not a sweep, beyond this
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"


def parse_range(text: str, what: str = "range") -> np.ndarray:
    """``START:STOP:STEP`` (STOP included) or a single value, as gear ratios."""
    text = str(text).strip()
    if re.fullmatch(_NUMBER, text):
        values = np.array([float(text)])
        if not np.isfinite(values[0]):
            raise ConfigError(f"{what} {text!r}: not a finite number")
    else:
        match = re.fullmatch(rf"({_NUMBER}):({_NUMBER}):({_NUMBER})", text)
        if not match:
            raise ConfigError(f"malformed {what} {text!r}: expected START:STOP:STEP or a number")
        start, stop, step = (float(g) for g in match.groups())
        if not all(map(math.isfinite, (start, stop, step))):
            raise ConfigError(f"{what} {text!r}: START, STOP and STEP must be finite numbers")
        if step <= 0:
            raise ConfigError(f"{what} {text!r}: STEP must be positive")
        if stop < start:
            raise ConfigError(f"{what} {text!r}: STOP is below START")
        steps = (stop - start) / step
        if not steps < MAX_RANGE_VALUES:  # also an infinite count (a tiny STEP)
            raise ConfigError(f"{what} {text!r}: more than {MAX_RANGE_VALUES} values")
        count = int(math.floor(steps + 1e-9)) + 1
        values = np.round(start + step * np.arange(count), 10)
    if np.any(values <= 0):
        raise ConfigError(f"{what} {text!r}: gear ratios must be positive")
    return values


@dataclass
class SweepResult:
    """Table of designs plus the full solution of each (for figures and reports)."""

    config: Config
    table: pd.DataFrame
    results: dict = field(default_factory=dict)  # (hip, knee) -> JumpResult
    elapsed_s: float = 0.0

    @property
    def best(self) -> JumpResult | None:
        ok = self.table[self.table["success"]]
        if ok.empty:
            return None
        row = ok.loc[ok["height_m"].idxmax()]
        return self.results[_key(row["hip_ratio"], row["knee_ratio"])]

    @property
    def best_checked(self) -> JumpResult | None:
        """The best design among those whose height passed the re-simulation check."""
        checked = self.table[self.table["checked_height_m"].notna()]
        if checked.empty:
            return None
        row = checked.loc[checked["checked_height_m"].idxmax()]
        return self.results[_key(row["hip_ratio"], row["knee_ratio"])]


def _key(hip, knee):
    return (round(float(hip), 10), None if knee is None or math.isnan(knee) else round(float(knee), 10))


def _neighbours(i, j, n_hip, n_knee, direction):
    """Grid neighbours solved before (i, j) in a pass going ``direction`` (+1 or -1)."""
    for di, dj in ((0, -direction), (-direction, 0)):
        a, b = i + di, j + dj
        if 0 <= a < n_hip and 0 <= b < n_knee:
            yield a, b


def _solve_block(config: Config, hips, knee_values, first_row=0, progress=None, offset=0,
                 total=None, timeout=None):
    """Forward and backward continuation passes over one block of grid rows.

    ``solver.multistart = "chains"``: each configured start is a continuation chain.
    It is solved cold at the first design of every row (of the block, for a 1D grid),
    then warm-started (primal and
    dual) from its own solution at the previous design, so every start still tracks its
    own basin across the grid at the price of a warm solve. Chains that reach the same
    solution are merged: the solver is deterministic, so their futures are identical.
    A chain whose solve fails restarts cold. ``"every_design"`` solves every start
    cold at every design. ``"lattice"`` solves every start cold at the designs whose
    grid indices (hip row ``first_row + i``, knee column ``j``) are both multiples of
    ``solver.lattice_stride``, next to a design of this block whose starts disagreed
    by more than ``solver.disagreement`` (in either pass), and at a design with no
    solved neighbour to continue from or whose continuation starts all failed. All add
    continuation from the best neighbours, forward and
    then backward; the backward pass skips a neighbour whose best solution was
    continued from this design (its basin is known here already). Each design's final
    solution is then re-simulated, once.

    A design that raises, runs past ``timeout`` seconds (both passes and its check
    together) or returns non-finite numbers is recorded as failed with its reason.
    """
    solver = DesignSolver(config)
    shape = (len(hips), len(knee_values))
    results, raws, runs, chains = {}, {}, {}, {}
    # id of each warm-started run -> (the design whose solution it started from, the run);
    # holding the run keeps it alive, so that its id cannot pass to another object.
    parents: dict[int, tuple] = {}
    continuation = config.solver.continuation
    every_design = config.solver.multistart == "every_design"
    lattice = config.solver.multistart == "lattice"
    stride = config.solver.lattice_stride
    total = total or shape[0] * shape[1]

    def warm_solve(p, raw, origin, name="continuation"):
        run = solver.transcription.solve(p, raw.as_guess(name))
        parents[id(run)] = (origin, run)
        return run

    cold_started = set()

    def cold_solves(i, j):
        """Every configured start, cold, at design (i, j) (the lattice keeps count)."""
        cold_started.add((i, j))
        return solver.attempts(hips[i], knee_values[j])

    def next_to_multimodal(warm):
        """Whether a neighbour's own starts disagreed: a multimodal region, where the
        cold starts go on from design to design."""
        return any(results[key]["start_spread"] > config.solver.disagreement for key, _ in warm)

    def lattice_runs(i, j, p, warm):
        cold = not warm or ((first_row + i) % stride == 0 and j % stride == 0) \
            or next_to_multimodal(warm)
        attempt = cold_solves(i, j) if cold else []
        attempt += [warm_solve(p, raw, key) for key, raw in warm]
        if not any(usable(r) for r in attempt) and not cold:  # no continuation held: afresh
            attempt += cold_solves(i, j)
        return attempt

    def forward_runs(i, j, p, warm):
        if lattice:
            return lattice_runs(i, j, p, warm)
        # The chain runs along each row; a 1D grid is one row along the hip ratio.
        previous_key = (i, j - 1) if j > 0 else (i - 1, j) if shape[1] == 1 else None
        previous = chains.get(previous_key)
        kinds = config.solver.starts
        if every_design or previous is None:
            attempt = solver.attempts(hips[i], knee_values[j])
            assigned = dict(zip(kinds, attempt))
        else:
            attempt, solved, assigned = [], {}, {}
            for kind in kinds:
                source = previous.get(kind)
                if source is None:  # this chain failed before: restart it cold
                    run = solver.attempts(hips[i], knee_values[j], kinds=(kind,))[0]
                elif id(source) in solved:  # merged chain: same solution as another
                    run = solved[id(source)]
                else:
                    run = warm_solve(p, source, previous_key, kind)
                    solved[id(source)] = run
                assigned[kind] = run
                if all(run is not r for r in attempt):
                    attempt.append(run)
        chains[(i, j)] = _merge_chains(assigned)
        # Chains have continued the previous design's solutions already (a merged chain
        # keeps one of its equal solutions, not necessarily the one that is best there).
        sources = [] if every_design else list((previous or {}).values())
        return attempt + [warm_solve(p, raw, key) for key, raw in warm
                          if not any(raw is r or _same_solution(raw, r) for r in sources)]

    def solve_at(i, j, direction):
        hip, knee = hips[i], knee_values[j]
        p = solver.task.parameters(hip, knee)
        warm = [((a, b), raws[(a, b)]) for a, b in _neighbours(i, j, *shape, direction)
                if continuation and raws.get((a, b)) is not None]
        if direction > 0:
            attempt = forward_runs(i, j, p, warm)
        else:
            # Backward pass: continuation from the neighbours solved after this design,
            # added to the earlier runs. A neighbour whose best solution was itself
            # continued from this design lies in a basin already explored here, so
            # continuing back from it is skipped.
            attempt = [warm_solve(p, raw, key) for key, raw in warm
                       if not _descends_from(runs.get(key, []), raw, (i, j), parents)]
            if lattice and (i, j) not in cold_started and next_to_multimodal(warm):
                attempt += cold_solves(i, j)
        runs[(i, j)] = runs.get((i, j), []) + attempt
        t0 = time.perf_counter()
        # Checked once, below, when both passes are done: a check of a solution that a
        # later pass improves on would be thrown away.
        result, raw = solver.assess(hip, knee, runs[(i, j)], check=False)
        result["solve_time_s"] = sum(r.solve_time for r in runs[(i, j)]) + time.perf_counter() - t0
        results[(i, j)], raws[(i, j)] = result, raw

    def check_at(i, j):
        result = results[(i, j)]
        if result["success"]:
            t0 = time.perf_counter()
            solver.check(result, raws[(i, j)])
            result["solve_time_s"] += time.perf_counter() - t0

    spent = {}

    def guarded(step, i, j, *args):
        if (i, j) in spent and "error" in results[(i, j)]:
            return  # failed already: not worth another timeout
        started = time.perf_counter()
        try:
            with deadline(timeout and max(timeout - spent.get((i, j), 0.0), 1e-3)):
                step(i, j, *args)
            reason = nonfinite_reason(results[(i, j)])
        except (DesignTimeout, Exception) as exc:
            reason = _reason(exc)
        spent[(i, j)] = spent.get((i, j), 0.0) + time.perf_counter() - started
        if reason:
            results[(i, j)] = failed_result(hips[i], knee_values[j], reason, spent[(i, j)])
            raws[(i, j)] = None
            runs.setdefault((i, j), [])

    done = offset
    for i in range(shape[0]):
        for j in range(shape[1]):
            guarded(solve_at, i, j, +1)
            done += 1
            if progress:
                progress(done, total, results[(i, j)])
    if continuation and shape[0] * shape[1] > 1:
        for i in reversed(range(shape[0])):
            for j in reversed(range(shape[1])):
                guarded(solve_at, i, j, -1)
    for i in range(shape[0]):
        for j in range(shape[1]):
            guarded(check_at, i, j)
    outcomes = {(i, j): [_outcome(solver, solver.task.parameters(hips[i], knee_values[j]), r)
                         for r in attempt] for (i, j), attempt in runs.items()}
    _refine(config, results, [k for k, r in results.items() if _refined_here(config, r)],
            timeout)
    return results, raws, outcomes


def _refined_here(config: Config, result: JumpResult) -> bool:
    """Whether ``solver.refine`` re-solves this design as soon as its solution is final:
    every solved design (``"all"``), or those failing their check (``"failed_checks"``).
    ``no_jump`` anomalies wait for their neighbours (:func:`run_sweep`)."""
    mode = config.solver.refine
    return result["success"] and (mode == "all" or mode == "failed_checks"
                                  and not result["check_error"] <= config.solver.accuracy)


def _descends_from(runs_at_design, best, origin, parents: dict) -> bool:
    """Whether ``best``, the best solution at a design, was also reached by one of its
    runs that started from the solution at design ``origin``."""
    for run in runs_at_design:
        entry = parents.get(id(run))
        if entry is not None and entry[1] is run and entry[0] == origin \
                and run.success and _same_solution(run, best):
            return True
    return False


def _merge_chains(assigned: dict) -> dict:
    """Start kind -> its chain's solution at this design; equal solutions share one."""
    chains, distinct = {}, []
    for kind, run in assigned.items():
        if not usable(run):  # a failed chain restarts cold at the next design
            continue
        same = next((d for d in distinct if _same_solution(d, run)), None)
        if same is None:
            distinct.append(run)
        chains[kind] = same or run
    return chains


def _same_solution(a, b, tol=1e-6) -> bool:
    return abs(a.objective - b.objective) <= tol * max(1.0, abs(a.objective)) \
        and np.allclose(a.states, b.states, rtol=tol, atol=tol) \
        and abs(a.stance_time - b.stance_time) <= tol


def _reason(exc: BaseException) -> str:
    """Why a design failed: the timeout, or the exception in one line."""
    return str(exc) if isinstance(exc, DesignTimeout) else one_line(exc)


def _outcome(solver, p, run) -> tuple[str, bool, float]:
    """``(start, usable, height)`` of one run at the design of parameters ``p``."""
    ok = usable(run)
    return run.start, ok, solver.task.height(run.states[:, -1], p) if ok else math.nan


def grid_batches(n_hip: int, n_knee: int, batch_designs: int = BATCH_DESIGNS) -> list[np.ndarray]:
    """Contiguous blocks of hip rows, each at least ``batch_designs`` designs (but the last)."""
    rows = max(1, math.ceil(batch_designs / n_knee))
    return [np.arange(start, min(start + rows, n_hip)) for start in range(0, n_hip, rows)]


def _batch_id(rows) -> str:
    return f"rows {int(rows[0])}-{int(rows[-1])}"


def run_sweep(config: Config, hips, knees=None,
              progress: Callable[[int, int, JumpResult], None] | None = None,
              workers: int | None = None, *, backend: Backend | None = None,
              store: SweepStore | None = None, timeout: float | None = None,
              monitor=None, batch_designs: int = BATCH_DESIGNS) -> SweepResult:
    """Solve every design of the grid ``hips`` x ``knees`` and return the checked table.

    The hip rows are split into batches (:func:`grid_batches`) that ``backend`` runs
    (default: ``workers`` local processes). With a ``store``, designs found there are
    not solved again and each batch is stored as it completes. Designs on batch edges
    then get continuation starts from across the edge, and anomalies are refined (both
    as tasks for ``backend``); flags and diagnosis follow, in this process.

    ``progress(done, total, result)`` is called for each design as its batch completes;
    ``monitor`` (:class:`actuopt.progress.SweepMonitor`) gets the finer events.
    """
    started = time.perf_counter()
    dof = config.leg.dof
    hips = np.atleast_1d(np.asarray(hips, float))
    if dof == 2 and knees is None:
        raise ConfigError("a 2DoF sweep needs a knee range")
    if dof == 1 and knees is not None:
        raise ConfigError("a 1DoF leg has no knee gear ratio")
    knee_values = [None] if dof == 1 else list(np.atleast_1d(np.asarray(knees, float)))
    _check_ratios(hips, "hip")
    if dof == 2:
        _check_ratios(knee_values, "knee")
    shape = (len(hips), len(knee_values))
    blocks = grid_batches(*shape, batch_designs)
    keys = {(i, j): design_key(hips[i], knee_values[j]) for i in range(shape[0])
            for j in range(shape[1])}
    stored = store.load(keys.values()) if store else {}
    results, raws, outcomes = {}, {}, {}
    for index, key in keys.items():
        if key in stored:
            results[index], raws[index], outcomes[index] = stored[key]
    todo = [rows for rows in blocks
            if any((int(i), j) not in results for i in rows for j in range(shape[1]))]
    backend = backend or LocalBackend(workers)
    if monitor:
        monitor.started(total=len(keys), stored=len(results), batches=len(todo),
                        failed=sum(not r["success"] for r in results.values()),
                        backend=backend.description)
    tasks = [Task(_batch_id(rows), (config, hips[rows], knee_values, int(rows[0])))
             for rows in todo]
    rows_of = {task.id: rows for task, rows in zip(tasks, todo)}
    solve_batch = functools.partial(_solve_block, timeout=timeout)
    done = len(results)
    for finished in backend.run(solve_batch, tasks,
                                on_design=monitor.design if monitor else None,
                                on_retry=monitor.retry if monitor else None):
        rows = rows_of[finished.task.id]
        designs = _batch_designs(finished, rows, hips, knee_values, stored, keys)
        # A design's own failure is a result and is stored; a batch lost with its worker
        # (or failing as a whole) is not, so that a resumed sweep tries it again.
        if store and finished.error is None:
            store.add_batch(finished.task.id, finished.worker, designs.values())
        for index, (result, raw, outcome) in designs.items():
            results[index], raws[index], outcomes[index] = result, raw, outcome
        if monitor:
            monitor.batch(finished.task.id, [d[0] for d in designs.values()],
                          finished.worker, finished.error)
        for result, _, _ in designs.values():
            done += 1
            if progress:
                progress(done, len(keys), result)

    if len(blocks) > 1 and config.solver.continuation:
        _stitch_blocks(config, blocks, results, raws, outcomes, len(knee_values), timeout,
                       backend, monitor)
    _cross_design_flags(config, results, shape)
    if config.solver.refine in ("anomalies", "failed_checks"):
        _refine(config, results, [k for k, r in results.items()
                                  if "no_jump" in r["flags"] and "refined_height_m" not in r],
                timeout, backend, monitor)
    _diagnose(config, results, outcomes)

    table = pd.DataFrame([_row(results[(i, j)]) for i in range(shape[0])
                          for j in range(shape[1])], columns=COLUMNS + ["success"])
    by_key = {_key(r["hip_ratio"], r["knee_ratio"]): r for r in results.values()}
    elapsed = time.perf_counter() - started
    if monitor:
        monitor.finished(table, elapsed)
    return SweepResult(config, table, by_key, elapsed)


def _batch_designs(finished: TaskDone, rows, hips, knee_values, stored, keys) -> dict:
    """``{grid index: (result, raw, outcomes)}`` of the new designs of a finished batch.

    A failed task fails each of its designs with the task's reason. Designs already in
    the store (batch edges move when a store is extended by another grid) are left out:
    they keep their stored solution, so that this run and the store agree.
    """
    designs = {}
    for i, row in enumerate(rows):
        for j, knee in enumerate(knee_values):
            index = (int(row), j)
            if keys[index] in stored:
                continue
            if finished.error is not None:
                designs[index] = (failed_result(hips[row], knee, finished.error), None, [])
            else:
                res, raw, out = finished.value
                designs[index] = (res[(i, j)], raw[(i, j)], out.get((i, j), []))
    return designs


def _check_ratios(values, joint):
    for value in values:
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{joint} gear ratio must be positive, got {value}")


def _stitch_blocks(config, blocks, results, raws, outcomes, n_knee, timeout=None,
                   backend: Backend | None = None, monitor=None):
    """Continuation across block edges: each edge row starts from the row next to it.

    Edges run in rounds, each edge one task for ``backend`` (default: this process).
    The first round continues every edge row from the row across; a later round
    continues from the designs the round before improved, into their other
    neighbours across an edge, so an improvement travels on as far as it helps. A
    round starts from the solutions the round before left, so the result does not
    depend on the order in which tasks finish; a design improved from two sides keeps
    the better. A continuation start that raises or runs past ``timeout`` seconds is
    dropped; an edge task lost as a whole is reported to ``monitor``, and its designs
    keep their own solutions.
    """
    partners = {}  # design -> [(edge number, design across that edge)]
    for number, (left, right) in enumerate(zip(blocks[:-1], blocks[1:])):
        for i, neighbour in ((int(left[-1]), int(right[0])), (int(right[0]), int(left[-1]))):
            for j in range(n_knee):
                partners.setdefault((i, j), []).append((number, (neighbour, j)))
    pairs = [(number, target, source) for target, across in sorted(partners.items())
             for number, source in across]
    replaced, rounds = set(), 0
    if pairs:
        _prebuild(backend, config)
    while pairs:
        rounds += 1
        by_edge = {}
        for number, target, source in pairs:
            raw, result = raws.get(source), results[target]
            if raw is None or "error" in result:  # an outright failure stays failed
                continue
            by_edge.setdefault(number, []).append(
                (target, source, *design_ratios(result), raw, raws.get(target)))
        tasks = [Task(f"edge {number} round {rounds}", (config, jobs, timeout))
                 for number, jobs in sorted(by_edge.items())]
        found = {}  # design -> its EdgeStarts, in edge order
        finished = {done.task.id: done for done in _run_tasks(backend, _stitch_task, tasks)}
        for task in tasks:
            _report_lost(finished[task.id], monitor)
            for start in finished[task.id].value or []:
                found.setdefault(start.design, []).append(start)
        improved_from = {}
        for target, starts in sorted(found.items()):
            result = results[target]
            outcomes[target].extend(s.outcome for s in starts)
            # Every edge start counts among the design's starts, as a start made in its
            # block would (its best height per start name, as in DesignSolver.assess).
            heights = dict(result["start_heights"])
            for name, ok, height in (s.outcome for s in starts):
                if ok:
                    heights[name] = max(heights.get(name, -math.inf), height)
            better = [s for s in starts if s.improvement is not None]
            if better:
                best = max(better, key=lambda s: s.improvement[1].objective)
                new, new_raw = best.improvement
                new["solve_time_s"] = result["solve_time_s"]
                new["iterations"] = result["iterations"]
                results[target], raws[target] = new, new_raw
                replaced.add(target)
                improved_from[target] = best.source
                result = new
            result["solve_time_s"] += sum(s.seconds for s in starts)
            result["iterations"] += sum(s.iterations for s in starts)
            result["starts"] = len(outcomes[target])
            if result["success"]:
                # The starts' spread and the flags that depend on it, over all the starts
                # made at this design (an improving result knows only the edge's start).
                result["start_heights"] = heights
                result["start_spread"] = start_spread(heights, result["height_m"])
                result.update(design_flags(config, result))
        pairs = [(number, onward, target) for target, source in sorted(improved_from.items())
                 for number, onward in partners[target] if onward != source]
    _refine(config, results, [k for k in sorted(replaced) if _refined_here(config, results[k])],
            timeout, backend, monitor)


class EdgeStart(NamedTuple):
    """One continuation start into a design from across a block edge."""

    design: tuple  # grid index of the design started
    source: tuple  # grid index of the design whose solution it started from
    outcome: tuple  # (start, usable, height), as the blocks record their runs
    seconds: float
    iterations: int
    improvement: tuple | None  # (checked result, raw) where it beats the design's own


def _stitch_task(config, jobs, timeout=None, progress=None) -> list[EdgeStart]:
    """Warm solves of one edge, with a checked result only where the start beats the
    design's solution ``current``. A start that reaches that solution again (higher only
    by the solver's tolerance) improves nothing: the design keeps its result. A start
    that raises, or whose solve and check run past ``timeout`` seconds, is dropped."""
    solver = DesignSolver(config)
    out = []
    for target, source, hip, knee, raw, current in jobs:
        p = solver.task.parameters(hip, knee)
        try:
            with deadline(timeout):
                attempt = solver.transcription.solve(p, raw.as_guess())
                improved = None
                if usable(attempt) and (current is None or (
                        attempt.objective > current.objective + 1e-9
                        and not _same_solution(attempt, current))):
                    result, best = solver.assess(hip, knee, [attempt])
                    if result["success"] and nonfinite_reason(result) is None:
                        improved = (result, best)
        except (DesignTimeout, Exception):
            continue
        out.append(EdgeStart(target, source, _outcome(solver, p, attempt), attempt.solve_time,
                             max(attempt.iterations, 0), improved))
    return out


def _report_lost(done: TaskDone, monitor):
    """Tell ``monitor`` of a task that failed as a whole (its designs keep what they had)."""
    if done.error is not None and monitor:
        monitor.lost(done.task.id, done.error)


def _prebuild(backend: Backend | None, config: Config):
    """Build the program here before local worker processes fork, so that every pool
    of a later phase inherits it instead of building it again in each worker."""
    if isinstance(backend, LocalBackend) and backend.workers > 1:
        DesignSolver(config)


def _run_tasks(backend: Backend | None, func, tasks: list[Task]):
    """Run ``tasks`` through ``backend``, or in this process without one."""
    if not tasks:
        return iter(())
    return (backend or LocalBackend(1)).run(func, tasks)


def _row(result: JumpResult) -> dict:
    row = {k: result.get(k) for k in COLUMNS}
    row["success"] = bool(result["success"])
    return row


def _cross_design_flags(config: Config, results: dict, shape):
    ratio, min_drop = config.flags.no_jump_ratio, config.flags.no_jump_min_drop_m
    for (i, j), result in results.items():
        if not result["success"]:
            continue
        around = [results.get((i + di, j + dj)) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))]
        heights = [r["height_m"] for r in around if r is not None and r["success"]]
        if heights and result["height_m"] < ratio * max(heights) \
                and max(heights) - result["height_m"] > min_drop:
            result["flags"] = ";".join(filter(None, [result["flags"], "no_jump"]))


def _diagnose(config: Config, results: dict, outcomes: dict):
    """Artefact kinds, trapped starts, and the height that passed its check."""
    accuracy = config.solver.accuracy
    for key, result in results.items():
        result.setdefault("refined_height_m", math.nan)
        result.setdefault("refined_check_error", math.nan)
        result["trapped_starts"] = ""
        result["checked_height_m"] = math.nan
        if not result["success"]:
            continue
        best = result["height_m"]
        trapped = sorted({start for start, ok, height in outcomes[key]
                          if ok and height < best * (1 - config.solver.disagreement)})
        result["trapped_starts"] = ";".join(trapped)
        kinds = ["local_optimum"] if trapped else []
        if result["check_error"] <= accuracy:
            result["checked_height_m"] = best
        else:
            kinds.append("discretization")
            if result["refined_check_error"] <= accuracy:
                result["checked_height_m"] = result["refined_height_m"]
        result["artefact"] = ";".join(kinds)


def refinement_config(config: Config) -> Config:
    """The same continuous problem on a finer mesh.

    Collocation: twice the intervals. Backward Euler (the paper's): Hermite-Simpson,
    which is accurate at far fewer intervals.
    """
    task = config.task
    if task.transcription == "backward_euler":
        update = {"transcription": "hermite_simpson", "intervals": max(task.intervals // 2, 60)}
    else:
        update = {"intervals": 2 * task.intervals}
    return config.model_copy(update={"task": task.model_copy(update=update)})


def _refine(config: Config, results: dict, keys, timeout=None, backend: Backend | None = None,
            monitor=None):
    """Re-solve ``keys`` on the refined mesh; record the height and its check.

    With a ``backend``, the designs are spread over its workers (a few per task).
    A refinement that raises or runs past ``timeout`` seconds records no height; a task
    lost as a whole is reported to ``monitor``.
    """
    if not keys:
        return
    jobs = [(key, *design_ratios(results[key])) for key in sorted(keys)]
    size = REFINE_DESIGNS if backend is not None else len(jobs)
    _prebuild(backend, refinement_config(config))
    tasks = [Task(f"refine {n}", (config, jobs[n:n + size], timeout))
             for n in range(0, len(jobs), size)]
    for done in _run_tasks(backend, _refine_task, tasks):
        if done.value is None:  # the task was lost: these designs stay unrefined
            _report_lost(done, monitor)
            continue
        for key, height, error, seconds in done.value:
            result = results[key]
            result["refined_height_m"], result["refined_check_error"] = height, error
            result["solve_time_s"] += seconds


def _refine_task(config, jobs, timeout=None, progress=None) -> list:
    """``(design, refined height, its check error, solve seconds)`` each; NaN
    height and error for a refinement that failed."""
    solver = DesignSolver(refinement_config(config))
    out = []
    for key, hip, knee in jobs:
        started = time.perf_counter()
        try:
            with deadline(timeout):
                refined, _ = solver.solve(hip, knee)
        except (DesignTimeout, Exception) as exc:  # the coarse answer stands, unrefined
            refined = failed_result(hip, knee, _reason(exc), time.perf_counter() - started)
        ok = refined["success"]
        out.append((key, refined["height_m"] if ok else math.nan,
                    refined["check_error"] if ok else math.nan, refined["solve_time_s"]))
    return out
