"""A sweep with gearbox losses against the same sweep without, measured in one run.

The target of issue 14: a sweep with losses at most 1.5x slower than the lossless one.
Both sweeps run the same grid with the same workers, one after the other in this
process, each with a program built afresh; the figures and their ratio are printed.

    .venv/bin/python bench/loss_bench.py [--preset mini-cheetah-1dof] [--hip 4:20:2]
                                         [--knee RANGE] [--workers 1]
"""

from __future__ import annotations

import argparse
import time

from actuopt.ocp.transcription import base as transcription_base
from actuopt.config import load_config
from actuopt.config import parse_range
from actuopt.sweep import run_sweep

# The Mini Cheetah's losses (the mini-cheetah-*-losses presets).
LOSSES = ["gearbox.efficiency=0.9", "gearbox.backdrive_efficiency=0.85",
          "gearbox.coulomb_friction=0.2", "gearbox.viscous_friction=0.01"]


def timed_sweep(preset, overrides, hips, knees, workers) -> dict:
    transcription_base.PROGRAMS.clear()  # each sweep builds its own program, as in a fresh process
    config = load_config(preset, overrides=overrides)
    started, cpu_started = time.perf_counter(), time.process_time()
    result = run_sweep(config, hips, knees, workers=workers)
    elapsed = time.perf_counter() - started
    best = result.best
    return {"seconds": elapsed, "cpu_seconds": time.process_time() - cpu_started,
            "iterations": sum(r.iterations for r in result.results.values()),
            "best": None if best is None else (best.hip_ratio, best.knee_ratio, best.height_m)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="mini-cheetah-1dof")
    parser.add_argument("--hip", default="4:20:2")
    parser.add_argument("--knee", default=None)
    parser.add_argument("--workers", type=int, default=1)
    args = parser.parse_args()
    hips = parse_range(args.hip)
    knees = parse_range(args.knee) if args.knee else None
    lossless = timed_sweep(args.preset, [], hips, knees, args.workers)
    lossy = timed_sweep(args.preset, LOSSES, hips, knees, args.workers)
    ratio = lossy["seconds"] / lossless["seconds"]
    designs = len(hips) * (len(knees) if knees is not None else 1)
    print(f"{args.preset}, {designs} designs, {args.workers} worker(s)")
    for name, run in (("lossless sweep:   ", lossless), ("sweep with losses:", lossy)):
        print(f"{name} {run['seconds']:.1f} s, {run['cpu_seconds']:.1f} s of this process's "
              f"CPU, {run['iterations']} iterations")
    print(f"ratio: {ratio:.2f} (target <= 1.5)")
    if args.workers == 1:  # one process does all the work: its CPU time, less load-bound
        print(f"CPU ratio: {lossy['cpu_seconds'] / lossless['cpu_seconds']:.2f}")
    print(f"best (hip, knee, height): lossless {lossless['best']}, with losses {lossy['best']}")


if __name__ == "__main__":
    main()
