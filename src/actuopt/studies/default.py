"""The studies of ``actuopt run``: the answer-first default study, and the paper's grids.

``default`` answers in minutes: the optimal gear ratios of both conventions, 1DoF and
2DoF, by :func:`actuopt.optimize.optimize` (each with its 1% region and its check, and
the coarse lattice it solved as the map around it); the seed reproduction at the
paper's published points (single solves); one parameter study (the body mass of the
physical 1DoF leg); and sentences comparing the seed and physical answers. ``paper``
sweeps the paper's full grids (:func:`actuopt.studies.paper.run_paper_study`).

Folder: ``optima/NAME/`` (an ``actuopt optimize`` folder: optimum.json, lattice.csv,
solution.json, figures, report.html), ``points/points.csv``, ``body-mass/`` (a parameter
study folder), and ``summary.txt``, ``summary.json`` and ``report.html``, which open with
the answer.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass
from pathlib import Path

from actuopt.config.presets import ACCURATE_SEED, paper_bounds
from actuopt.errors import ActuoptError

STUDY_NAMES = ("default", "paper")


@dataclass(frozen=True)
class OptimumSpec:
    """One optimum of the default study: a preset (with overrides) optimized within the
    paper's ranges."""

    name: str
    preset: str
    overrides: tuple[str, ...] = ()

    def config(self):
        from actuopt.config import load_config

        return load_config(self.preset, overrides=self.overrides).model_copy(
            update={"name": self.name})

    def run(self, out: Path, figures: bool, optimize, observer):
        """Optimize within the paper's ranges into ``out/optima/NAME``: ``(key, record)``."""
        from actuopt.answers.run import optimum_record

        _tell(observer, f"optimum of {self.name}")
        config = self.config()
        hip_bounds, knee_bounds = paper_bounds(config.leg.dof)
        optimum = optimize(config, hip_bounds, knee_bounds, workers=1, observer=observer)
        _write_optimum(optimum, config, out / "optima" / self.name, figures)
        return ("optimum", self.name), optimum_record(self.name, config, optimum, hip_bounds,
                                                      knee_bounds)


@dataclass(frozen=True)
class PointSpec:
    """One of the paper's published designs, solved alone, with the paper's height."""

    name: str
    preset: str
    overrides: tuple[str, ...]
    hip: float
    knee: float | None = None
    paper_height_m: float | None = None


@dataclass(frozen=True)
class PointsSpec:
    """The paper's published designs, each solved alone, into ``out/points``."""

    points: tuple[PointSpec, ...]

    def run(self, out: Path, figures: bool, optimize, observer):
        return ("points", None), _run_points(self.points, out / "points")


@dataclass(frozen=True)
class StudySpec:
    """The parameter study: one key of a preset varied over ``values`` (a range)."""

    name: str
    preset: str
    key: str
    values: str

    def run(self, out: Path, figures: bool, optimize, observer):
        return ("study", None), _run_parameter_study(self, out, figures, optimize, observer)


OPTIMA = (
    OptimumSpec("mini-cheetah-1dof", "mini-cheetah-1dof"),
    OptimumSpec("mini-cheetah-2dof", "mini-cheetah-2dof"),
    OptimumSpec("seed-1dof", "seed-1dof"),
    # The paper's formulation solved accurately: the backward-Euler seed's counterpart.
    OptimumSpec("seed-1dof-accurate", "seed-1dof", ACCURATE_SEED),
    OptimumSpec("seed-2dof", "seed-2dof"),
)
# The paper's answers solved at its own designs (Sec. IV; the payload of Sec. IV.A is
# 1.75 kg in total, 0.875 kg on the one leg of its code).
POINTS = (
    PointSpec("seed-1dof", "seed-1dof", (), 10.5, None, 0.612),
    PointSpec("seed-1dof-payload", "seed-1dof", ("leg.body_mass=1.315",), 12.5, None, 0.511),
    PointSpec("seed-1dof-accurate", "seed-1dof", ACCURATE_SEED, 10.5),
    PointSpec("seed-2dof", "seed-2dof", (), 9.5, 9.5),
)
# The physical 1DoF leg's body mass, from the preset's 1.365 kg to 1.75 kg more through
# the paper's payload (0.875 kg more): its optimum went 10.5 -> 12.5.
BODY_MASS_STUDY = StudySpec("body-mass", "mini-cheetah-1dof", "leg.body_mass",
                            "1.365:3.115:0.4375")
# Pairs of optima set side by side: (seed, physical).
COMPARED = (("seed-1dof", "mini-cheetah-1dof"), ("seed-2dof", "mini-cheetah-2dof"))


def run_named_study(name: str, out: Path, figures=True, **options) -> str:
    """Run study ``name`` into folder ``out``; return its text summary."""
    if name not in STUDY_NAMES:
        raise ActuoptError(f"unknown study {name!r}; the studies are {', '.join(STUDY_NAMES)}")
    if name == "paper":
        from actuopt.studies.paper import run_paper_study

        return run_paper_study(out, figures, **options)
    return run_default_study(out, figures, **options)


def run_default_study(out: Path, figures=True, *, workers=None, scheduler=None, timeout=None,
                      force=False, observer=None, optima=OPTIMA, points=POINTS,
                      parameter_study=BODY_MASS_STUDY, optimize=None) -> str:
    """The answer-first default study into folder ``out``; return its text summary.

    Its parts (each optimum, the points, the parameter study) are independent: with
    ``workers`` > 1 (default: all cores) they run side by side in that many processes,
    each part on one core (an optimization is half serial: its polish and sensitivity).
    """
    from actuopt.answers.run import run_lines, summary_text
    from actuopt.output import atomic_file, write_json

    if scheduler is not None or timeout is not None:
        raise ActuoptError("the default study runs on local workers without timeouts; "
                           "--scheduler and --timeout are for --study paper")
    from actuopt.output import refuse_shared

    out = Path(out)
    refuse_shared(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    two = [spec for spec in optima if spec.config().leg.dof == 2]
    # The slowest first (2DoF optima, the parameter study), so that the pool ends even.
    parts = (two + ([parameter_study] if parameter_study else [])
             + [spec for spec in optima if spec not in two] + [PointsSpec(tuple(points))])
    run = functools.partial(_run_part, out=out, figures=figures, optimize=optimize,
                            observer=observer if workers == 1 else None)
    from actuopt.engine.pool import fork_map

    done = dict(fork_map(run, parts, workers))
    records = {spec.name: done[("optimum", spec.name)] for spec in optima}
    record = {"study": "default", "optima": records, "points": done[("points", None)],
              "parameter_study": done.get(("study", None)),
              "compared": [list(p) for p in COMPARED if p[0] in records and p[1] in records]}
    record["answer"] = run_lines(record)
    record["elapsed_s"] = time.perf_counter() - started
    text = summary_text(record)
    write_json(out / "summary.json", record)
    with atomic_file(out / "summary.txt") as scratch:
        scratch.write_text(text + "\n")
    from actuopt.report.answer_run import write_answer_report

    write_answer_report(out)
    return text


def _run_part(part, out: Path, figures, optimize, observer):
    """One part of the default study (a spec that runs itself), its folder written:
    ``((kind, name), record)``."""
    if optimize is None:
        from actuopt.optimize import optimize
    return part.run(out, figures, optimize, observer)


def _tell(observer, what: str):
    if observer is not None and hasattr(observer, "name"):
        observer.name = what


def _run_points(points, folder: Path) -> list[dict]:
    """The paper's points solved one by one, written to ``folder/points.csv``."""
    import pandas as pd

    from actuopt.answers.run import point_record
    from actuopt.config import load_config
    from actuopt.output import atomic_file
    from actuopt.problem import solve

    rows = []
    for point in points:
        config = load_config(point.preset, overrides=point.overrides).model_copy(
            update={"name": point.name})
        rows.append(point_record(point.name, config, solve(config, point.hip, point.knee),
                                 point.paper_height_m))
    folder.mkdir(parents=True, exist_ok=True)
    with atomic_file(folder / "points.csv") as scratch:
        pd.DataFrame(rows).to_csv(scratch, index=False)
    return rows


def _write_optimum(optimum, config, folder: Path, figures: bool):
    """``folder``: the products of ``actuopt optimize`` (optimum.json, solution.json,
    lattice.csv, figures, report.html), written whole."""
    from actuopt.output import staged_output
    from actuopt.studies.optimum import PRODUCTS, write_optimize_folder

    with staged_output(folder, PRODUCTS) as stage:
        write_optimize_folder(optimum, config, stage, figures)


def _run_parameter_study(spec: StudySpec, out: Path, figures, optimize, observer) -> dict:
    from actuopt.studies.parameter import (default_bounds, parse_vary, run_parameter_study,
                                           study_configs)

    _tell(observer, f"parameter study {spec.name}")
    configs = study_configs(spec.preset, None, [], [parse_vary(f"{spec.key}={spec.values}")])
    hip_bounds, knee_bounds = default_bounds(configs[0][1].leg.dof)
    study = run_parameter_study(configs, [spec.key], hip_bounds, knee_bounds, out / spec.name,
                                figures=figures, workers=1, optimize=optimize,
                                describe={"name": spec.name})
    return {"name": spec.name, "preset": spec.preset, "key": spec.key, "range": spec.values,
            "rows": study.table.to_dict(orient="records")}
