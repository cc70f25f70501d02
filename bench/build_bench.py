"""How long a program's Ipopt instances take to build (``ocp.transcription.SolverPair``).

For each preset: the cold instance, then the warm one taking the cold one's derivative
functions (as the program builds it), then the warm one generating its own (as before
they were shared), and one cold solve of (5, 5) from each instance pair, to show that
both give the same answer.

    PYTHONPATH=src python bench/build_bench.py
"""

from __future__ import annotations

import time

import numpy as np

from actuopt import JumpProblem, load_config
from actuopt.ocp.transcription.base import SolverPair
from actuopt.problem.jump import initial_guess

PRESETS = ("mini-cheetah-1dof", "mini-cheetah-2dof", "mini-cheetah-planar", "mini-cheetah-sagittal")


def seconds(build) -> tuple[float, object]:
    started = time.perf_counter()
    built = build()
    return time.perf_counter() - started, built


def main():
    print(f"{'preset':24s} {'cold':>7s} {'warm, shared':>13s} {'warm, alone':>12s}  same answer")
    for preset in PRESETS:
        config = load_config(preset, overrides=['task.landing="none"'])
        problem = JumpProblem(config)
        tr = problem.transcription
        pair = tr._solvers
        cold, _ = seconds(lambda: pair.get("cold"))
        shared, _ = seconds(lambda: pair.get("warm"))
        alone_pair = SolverPair("alone_", pair._nlp, pair._plugin, pair._options["cold"],
                                pair._options["warm"])
        alone, _ = seconds(lambda: alone_pair.get("warm"))
        knee = 5.0 if config.leg.dof == 2 else None
        p = problem.parameters(5.0, knee)
        guess = initial_guess(config.solver.starts[0], tr, p)
        lbg, ubg = (np.asarray(b).ravel() for b in tr._bounds(p))
        x0 = np.asarray(tr._pack(*tr.initial_values(guess, p))).ravel()
        answers = [np.asarray(solver(x0=x0, p=p, lbg=lbg, ubg=ubg)["x"]).ravel()
                   for solver in (pair.get("warm"), alone_pair.get("warm"))]
        same = bool(np.array_equal(*answers))
        print(f"{preset:24s} {cold:6.2f}s {shared:12.2f}s {alone:11.2f}s  {same}")


if __name__ == "__main__":
    main()
