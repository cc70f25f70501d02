"""One configuration's jump as a reusable problem: solve designs, keep the best start,
check it by re-simulation.

``JumpProblem(config)`` is built once (its transcribed program is shared by every
configuration of the same structure, each number being a parameter);
``problem.solve(hip, knee, warm=previous)`` returns a :class:`~actuopt.result.JumpResult`.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from actuopt.model import GRAVITY

from actuopt.check.resimulate import resimulate
from actuopt.config import Config
from actuopt.ocp.planar import task_for
from actuopt.ocp.programs import transcription_for
from actuopt.ocp.transcription import Guess, RawSolution
from actuopt.ocp.transcription.guess import initial_guess
from actuopt.problem.flags import with_design_flags
from actuopt.problem.refine import (diagnose_design, refined_here, refinement_config,
                                    with_refinement)
from actuopt.problem.trajectory import trajectory
from actuopt.result import (Check, Electrical, Energy, Flag, JumpResult, Landing, Simulator,
                            StartOutcome)

# A design solved alone is also continued from designs this many times its ratios, each
# solved cold and stepped to it through the design half way: a design whose own cold
# starts are held in a poor basin (a push too short to crouch) gets the basin its
# neighbours reach, as a sweep's continuation gives it.
NEIGHBOUR_FACTORS = (0.8, 1.25)


def start_spread(heights: dict, height: float) -> float:
    """Relative spread of the best heights the starts reached (0: they agree)."""
    return float((max(heights.values()) - min(heights.values())) / max(height, 1e-12))


class JumpProblem:
    """The jump of one configuration: solves its designs with one built program.

    Parameters
    ----------
    config : Config
        The resolved configuration (:func:`actuopt.load_config`).

    Examples
    --------
    >>> import actuopt
    >>> config = actuopt.load_config("seed-1dof", overrides=["task.intervals=20"])
    >>> result = actuopt.JumpProblem(config).solve(10.0)
    >>> result.success, round(result.height_m, 2)
    (True, 0.52)
    """

    def __init__(self, config: Config):
        self.config = config
        self.transcription = transcription_for(config)
        self.task = task_for(config)  # this config's numbers; the program is shared

    def parameters(self, hip=None, knee=None) -> np.ndarray:
        return self.task.parameters(hip, knee)

    def solve(self, hip=None, knee=None, warm: JumpResult | None = None) -> JumpResult:
        """Solve design ``(hip, knee)`` from every configured start, keep the best, check it.

        Parameters
        ----------
        hip, knee : float
            The gear ratios (``knee`` None for a 1DoF leg); not read with a ratio profile
            (``[transmission]``), whose knots set the ratios.
        warm : JumpResult, optional
            A solved neighbouring design: its solution is one more start (continuation).

        Returns
        -------
        JumpResult
            The best start's design, checked by re-simulation (not yet refined or
            diagnosed: :func:`solve` does both).
        """
        started = time.perf_counter()
        guesses = () if warm is None or warm.solution is None else (warm.solution.as_guess(),)
        result = self.assess(hip, knee, self.attempts(hip, knee, guesses))
        return dataclasses.replace(result, solve_time_s=time.perf_counter() - started)

    def attempts(self, hip=None, knee=None, warm: tuple[Guess, ...] = (),
                 kinds: tuple[str, ...] | None = None) -> list[RawSolution]:
        """Cold solves from each start in ``kinds`` (default: the configured ones), then
        a warm solve from each guess in ``warm``."""
        p = self.parameters(hip, knee)
        tr = self.transcription
        kinds = self.config.solver.starts if kinds is None else kinds
        runs = [tr.solve(p, initial_guess(kind, tr, p)) for kind in kinds]
        runs += [tr.solve(p, guess) for guess in warm]
        return runs

    def continuation_runs(self, hip, knee=None) -> list[RawSolution]:
        """Runs at design ``(hip, knee)`` continued from the designs at
        ``NEIGHBOUR_FACTORS`` times its ratios (each solved cold, then stepped to it
        through the design half way), named by the factor."""
        runs = []
        for factor in NEIGHBOUR_FACTORS:
            scaled = [None if r is None else r * factor for r in (hip, knee)]
            halfway = [None if r is None else r * (1 + factor) / 2 for r in (hip, knee)]
            anchors = [r for r in self.attempts(*scaled) if r.usable]
            if not anchors:
                continue
            step = self.warm_solve(*halfway, max(anchors, key=lambda r: r.objective))
            if step.usable:
                runs.append(self.warm_solve(hip, knee, step, f"continuation from {factor:g}x"))
        return runs

    def warm_solve(self, hip, knee, source: RawSolution, name: str = "continuation"
                   ) -> RawSolution:
        """One solve of design ``(hip, knee)`` warm-started from ``source``."""
        return self.transcription.solve(self.parameters(hip, knee), source.as_guess(name))

    def outcome(self, hip, knee, run: RawSolution) -> StartOutcome:
        """What one run at design ``(hip, knee)`` reached."""
        ok = run.usable
        p = self.parameters(hip, knee)
        return StartOutcome(run.start, ok, self.task.height(run.states[:, -1], p) if ok else math.nan)

    def assess(self, hip, knee, runs: list[RawSolution], check: bool = True) -> JumpResult:
        """The best successful run of ``runs`` as a result, with the outcome of every run;
        checked unless ``check`` is False (a sweep checks each design once, when its
        solution is final)."""
        task = self.task
        if task.knots:  # a profile's ratios in its result: each profile's mean
            hip, knee = task.profile_ratios()
        p = task.parameters(hip, knee)
        good = [r for r in runs if r.usable]
        heights = {}
        for r in good:
            heights[r.start] = max(heights.get(r.start, -1.0), task.height(r.states[:, -1], p))
        counts = dict(starts=len(runs), iterations=int(sum(max(r.iterations, 0) for r in runs)),
                      start_heights=heights, config=self.config,
                      outcomes=[self.outcome(hip, knee, run) for run in runs])
        solve_time = float(sum(r.solve_time for r in runs))
        if not good:
            statuses = sorted({r.status for r in runs})
            return JumpResult.failed(hip, knee, "no start converged", solve_time, error=False,
                                     status="failed: " + ", ".join(statuses), **counts)
        # The best run: the highest, or for an energy goal the one of least cost.
        best = (min(good, key=lambda r: r.cost) if task.minimizes_energy
                else max(good, key=lambda r: r.objective))
        height = task.height(best.states[:, -1], p)
        series = trajectory(self.transcription, best, p)
        result = JumpResult(success=True, status=best.status, message="solved",
                            height_m=height,
                            takeoff_velocity_mps=float(task.takeoff_velocity(best.states[:, -1], p)),
                            stance_time_s=best.stance_time, best_start=best.start,
                            start_spread=float(start_spread(heights, height)),
                            hip_ratio=float(hip), knee_ratio=None if knee is None else float(knee),
                            solve_time_s=solve_time, trajectory=series, solution=best,
                            electrical=Electrical.of(series, self.config), **counts)
        result = with_design_flags(self.config, result)
        return self.check(result) if check else result

    def check(self, result: JumpResult) -> JumpResult:
        """``result`` re-simulated (both replays), then landed (``task.landing``),
        lowered to land where the landing constrains the jump, and replayed in MuJoCo
        (``simulator.replay``)."""
        result = self.landed(self.checked(result))
        if self.task.constrains_landing:
            from actuopt.problem.constrain import constrain_landing

            result = constrain_landing(self, result)
        return self.simulated(result)

    def simulated(self, result: JumpResult) -> JumpResult:
        """``result`` with its plan replayed in MuJoCo (the physical convention; the seed's
        says why it has none), flagged ``simulator_disagrees`` where it passed its check
        and MuJoCo's replay is more than ``solver.accuracy`` off."""
        from actuopt.result.simulator import PLANAR_STATUS, PROFILE_STATUS, SEED_STATUS

        if not result.success or result.solution is None:
            return result
        if self.config.leg.convention != "physical":
            return dataclasses.replace(result, simulator=Simulator(mujoco_status=SEED_STATUS))
        if not self.config.simulates:
            return result
        if self.config.transmission.varies:
            return dataclasses.replace(result, simulator=Simulator(mujoco_status=PROFILE_STATUS))
        if self.config.leg.base == "planar":
            return dataclasses.replace(result, simulator=Simulator(mujoco_status=PLANAR_STATUS))
        from actuopt.landing.assess import touchdown_pose
        from actuopt.simulator.replay import replay_design

        started = time.perf_counter()
        accuracy, flags = self.config.solver.accuracy, result.flags
        try:
            out = replay_design(self.task, self.transcription, result.solution,
                                self.task.parameters(*result.ratios), result.height_m,
                                result.check.passed_by, touchdown_pose(self.task, result),
                                math.sqrt(2 * GRAVITY * max(result.height_m, 0.0)))
            simulator = Simulator(**out)
        except (RuntimeError, ValueError, ArithmeticError) as exc:
            simulator = Simulator(mujoco_status=f"failed: {exc}"[:200])
        if result.check.passed(accuracy) and not simulator.mujoco_error <= accuracy:
            flags = flags | {Flag.SIMULATOR_DISAGREES}
        simulator = dataclasses.replace(simulator, mujoco_time_s=time.perf_counter() - started)
        return dataclasses.replace(result, simulator=simulator, flags=flags)

    def checked(self, result: JumpResult) -> JumpResult:
        """``result`` with its re-simulation check and energy audit."""
        if self.config.leg.base == "planar":
            from actuopt.problem.planar import planar_checked

            return planar_checked(self, result)
        out = resimulate(self.task, self.transcription, result.solution,
                         self.task.parameters(*result.ratios))
        return dataclasses.replace(result, check=Check.from_resimulation(out),
                                   energy=Energy.from_audit(out["energy"]))

    def landed(self, result: JumpResult) -> JumpResult:
        """``result`` with the touchdown after its own jump (where designs land; a landing
        that raises records why, and leaves the jump's answer as it is)."""
        if self.config.leg.base == "planar" and self.config.task.landing == "check":
            from actuopt.problem.planar import planar_landed

            return planar_landed(self, result)
        if not self.config.lands:
            return result
        from actuopt.landing.assess import assess_landing

        started = time.perf_counter()
        flags = result.flags
        try:
            landing = assess_landing(self.task, result)
        except (RuntimeError, ValueError, ArithmeticError) as exc:
            landing = Landing(landing_status=f"failed: {exc}"[:200])
        if landing.input_torque_margin_nm < 0:
            flags = flags | {Flag.GEARBOX_OVERLOAD}
        landing = dataclasses.replace(landing, landing_time_s=time.perf_counter() - started)
        return dataclasses.replace(result, landing=landing, flags=flags)


def solve(config: Config, hip: float | None = None, knee: float | None = None, *,
          continuation: bool = True) -> JumpResult:
    """Solve one design as robustly as a sweep would: every configured start and (with
    ``continuation``) continuation from designs around it (``NEIGHBOUR_FACTORS``), the
    best checked, re-solved on a finer mesh where ``solver.refine`` says so, diagnosed.
    Where the starts disagree, ``flags`` holds ``multimodal`` and the diagnosis names the
    starts that were trapped.

    Parameters
    ----------
    config : Config
        The resolved configuration.
    hip, knee : float
        The gear ratios (``knee`` None for a 1DoF leg); none with a ratio profile, whose
        design is its knots (it is not continued from neighbours: those would be other
        profiles).

    Returns
    -------
    JumpResult
        ``success``, ``height_m``, ``check``, ``diagnosis`` (``checked``: whether a
        height of the design passed its re-simulation check), ``flags``, ``trajectory``.

    Examples
    --------
    >>> import actuopt
    >>> config = actuopt.load_config("seed-1dof", overrides=["task.intervals=20"])
    >>> result = actuopt.solve(config, 10.5)
    >>> result.diagnosis.checked in (True, False)
    True
    """
    problem = JumpProblem(config)
    started = time.perf_counter()
    runs = problem.attempts(hip, knee)
    if continuation and not problem.task.knots:
        runs += problem.continuation_runs(hip, knee)
    result = problem.assess(hip, knee, runs)
    result = dataclasses.replace(result, solve_time_s=time.perf_counter() - started)
    return settle(config, result)


def refined_values(config: Config, hip, knee=None) -> tuple[float, float, float]:
    """``(height, check error, seconds)`` of design ``(hip, knee)`` re-solved on the
    finer mesh of :func:`refinement_config` (NaN height and error where that failed)."""
    started = time.perf_counter()
    refined = JumpProblem(refinement_config(config)).solve(hip, knee)
    ok = refined.success
    return (refined.height_m if ok else math.nan, refined.check.check_error if ok else math.nan,
            time.perf_counter() - started)


def settle(config: Config, result: JumpResult) -> JumpResult:
    """``result`` refined where ``solver.refine`` says so, then diagnosed."""
    if refined_here(config, result):
        result = with_refinement(result, *refined_values(config, *result.ratios))
    return diagnose_design(config, result)
