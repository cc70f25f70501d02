"""Where one design's solve spends its time, without and with gearbox losses.

For each start of the preset, the program's own Ipopt solve (same options) is rerun
with Ipopt's timing statistics written to a file: the iterations, this process's CPU
seconds, the search direction (the KKT factorizations) against the function
evaluations, how many iterations needed a Hessian regularization and how many ran in
the restoration phase, MUMPS memory reallocations, the Hessian's nonzeros and the
optimum. `--ipopt KEY=VALUE` adds an Ipopt option to the program with losses only.

    .venv/bin/python bench/loss_profile.py [--preset mini-cheetah-2dof] [--hip 3]
                                           [--knee 3] [--ipopt mu_strategy=adaptive]
"""

from __future__ import annotations

import argparse
import re
import tempfile
import time
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # bench/: the loss bench's losses
from loss_bench import LOSSES  # noqa: E402

from actuopt.ocp.transcription import base as transcription_base
from actuopt.config import load_config
from actuopt.problem.jump import JumpProblem
from actuopt.ocp.transcription.guess import initial_guess


def _option(text: str):
    key, value = text.split("=", 1)
    for kind in (int, float):
        try:
            return key, kind(value)
        except ValueError:
            pass
    return key, value


def _log_figures(log: str) -> str:
    rows = [line.split() for line in log.splitlines()
            if re.match(r"^\s*\d+r?\s+-?\d", line) and len(line.split()) >= 10]
    regularized = sum(row[6] != "-" for row in rows)
    restoration = sum(row[0].endswith("r") for row in rows)
    direction = re.search(r"ComputeSearchDirection\.*:\s+([\d.]+)", log)
    evaluations = re.search(r"Function Evaluations\.*:\s+([\d.]+)", log)
    hessian = re.search(r"Lagrangian Hessian\.*:\s+(\d+)", log)
    return (f"search direction {float(direction.group(1)):.2f} s, evaluations "
            f"{float(evaluations.group(1)):.2f} s, regularized {regularized}, restoration "
            f"{restoration}, MUMPS reallocations {log.count('reallocating')}, Hessian "
            f"nonzeros {hessian.group(1)}")


def profile(name, config, hip, knee, extra, folder):
    import casadi as ca
    import numpy as np

    transcription_base.PROGRAMS.clear()
    jump = JumpProblem(config)
    tr, p = jump.transcription, jump.parameters(hip, knee)
    nlp = {"x": tr.opti.x, "p": tr.opti.p, "f": tr.opti.f, "g": tr.opti.g}
    lbg, ubg = (np.asarray(b).ravel() for b in tr._bounds(p))
    for kind in config.solver.starts:
        x0 = np.asarray(tr._pack(*tr.initial_values(initial_guess(kind, tr, p), p))).ravel()
        log = Path(folder) / f"{name}_{kind}.txt"
        ipopt = {"print_level": 0, "sb": "yes", "file_print_level": 5, "output_file": str(log),
                 "print_timing_statistics": "yes", "max_iter": config.solver.max_iter,
                 "tol": config.solver.tol, **extra}
        solver = ca.nlpsol("profile", "ipopt", nlp, {
            "expand": True, "print_time": False, "detect_simple_bounds": True, "ipopt": ipopt})
        started = time.process_time()
        out = solver(x0=x0, p=p, lbg=lbg, ubg=ubg)
        cpu = time.process_time() - started
        iterations = solver.stats()["iter_count"]
        print(f"{name}, {kind}: {iterations} it, {cpu:.2f} s CPU "
              f"({1000 * cpu / max(iterations, 1):.1f} ms/it), objective {float(out['f']):.9f}, "
              f"{solver.stats()['return_status']}; {_log_figures(log.read_text())}", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="mini-cheetah-2dof")
    parser.add_argument("--hip", type=float, default=3.0)
    parser.add_argument("--knee", type=float, default=3.0)
    parser.add_argument("--ipopt", action="append", default=[], type=_option)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        for name, overrides, extra in (("lossless", [], {}), ("with losses", LOSSES,
                                                               dict(args.ipopt))):
            config = load_config(args.preset, overrides=overrides)
            knee = args.knee if config.leg.dof == 2 else None
            profile(name.replace(" ", "_"), config, args.hip, knee, extra, folder)


if __name__ == "__main__":
    main()
