"""The planar base's speed (issue 24): one design of the monoped and of the sagittal
half-robot, and `optimize` on the monoped, measured in one run.

    .venv/bin/python bench/planar_bench.py [--repeat 3] [--skip-optimize]

Targets: a monoped design (`mini-cheetah-planar`, every configured start, the check) in
at most 5 s; a sagittal design (`mini-cheetah-sagittal`) in at most 20 s; `optimize` on
the monoped (hip and knee 3..15, 2 workers) in at most 3 min. Each design is timed in
this process after a warm-up that builds its program (a one-off per structure; the
models come from the disk cache), the best of ``--repeat``, with the CPU time of this
process beside the wall time (other jobs on the shared machine stretch the wall time
more). `task.landing = "none"`: the landing is not part of the targets. Prints the
figures and the answers (height, check).
"""

from __future__ import annotations

import argparse
import os
import time

from actuopt import JumpProblem, load_config
from actuopt.optimize import optimize

BASE = ['task.landing="none"']
DESIGN = (5.0, 5.0)


def _design(preset: str, repeat: int) -> None:
    problem = JumpProblem(load_config(preset, overrides=BASE))
    problem.solve(*DESIGN)  # warm-up: the program built
    wall = cpu = float("inf")
    for _ in range(repeat):
        started, started_cpu = time.perf_counter(), time.process_time()
        result = problem.solve(*DESIGN)
        wall = min(wall, time.perf_counter() - started)
        cpu = min(cpu, time.process_time() - started_cpu)
    target = 5.0 if problem.config.leg.legs == 1 else 20.0
    print(f"{preset} at {DESIGN}: {wall:.2f} s wall, {cpu:.2f} s CPU (target <= {target:g} s); "
          f"{result.height_m:.4f} m, {result.starts} starts, {result.iterations} iterations, "
          f"check {result.check.passed_by or 'failed'} ({result.check.check_error:.2e})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--skip-optimize", action="store_true")
    args = parser.parse_args()
    print(f"load {os.getloadavg()[0]:.2f}")
    for preset in ("mini-cheetah-planar", "mini-cheetah-sagittal"):
        _design(preset, args.repeat)
    if not args.skip_optimize:
        config = load_config("mini-cheetah-planar", overrides=BASE)
        started = time.perf_counter()
        optimum = optimize(config, (3.0, 15.0), (3.0, 15.0), workers=2)
        seconds = time.perf_counter() - started
        print(f"optimize mini-cheetah-planar --hip 3:15 --knee 3:15, 2 workers: {seconds:.1f} s "
              f"(target <= 180 s); ({optimum.ratios[0]:.3f}, {optimum.ratios[1]:.3f}) at "
              f"{optimum.height_m:.4f} m, check {optimum.result.check.passed_by or 'failed'}")
    print(f"load {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
