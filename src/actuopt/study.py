"""Studies: a sweep written to disk, and the default study of ``actuopt run``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from actuopt.config import Config, load_config
from actuopt.output import solution_record, staged_output, sweep_summary, write_json
from actuopt.sweep import SweepResult, parse_range, run_sweep


def write_sweep(result: SweepResult, folder: Path, figures=True):
    result.table.drop(columns=["success"]).to_csv(folder / "results.csv", index=False)
    write_json(folder / "summary.json", sweep_summary(result))
    best = result.best
    if best is not None:
        write_json(folder / "best_solution.json", solution_record(best, result.config))
    # The report (always written: it is one file and quick) reads only the folder.
    from actuopt.report import sweep_series, write_series, write_sweep_report
    write_series(sweep_series(result), folder)
    write_sweep_report(folder)
    if figures:
        from actuopt.plots import sweep_figures
        sweep_figures(result, folder / "figures")


def run_and_write_sweep(config: Config, hips, knees, out: Path, figures=True, progress=None,
                        workers=None) -> SweepResult:
    result = run_sweep(config, hips, knees, progress, workers)
    with staged_output(out) as stage:
        write_sweep(result, stage, figures)
    return result


# The paper's studies (Sec. IV): 1DoF 1:40 step 0.5 (Fig. 10; the paper's text says
# 0 to 40 step 1, its code sweeps 0.5 steps); 2DoF coarse 1:30:2 then fine 7:15:0.5.
# A fine grid given as "around:NAME" is centred (+-4, step 0.5) on the best checked
# design of study NAME, as the paper centred its fine grid on its coarse optimum.
STUDIES = [
    ("seed-1dof", "seed-1dof", [], "1:40:0.5", None),
    ("seed-1dof-payload", "seed-1dof", ["leg.body_mass=1.315"], "1:40:0.5", None),
    # The same continuous problem as seed-1dof, transcribed accurately.
    ("seed-1dof-accurate", "seed-1dof", ['task.transcription="hermite_simpson"',
                                         "task.intervals=100"], "1:40:0.5", None),
    ("seed-2dof-coarse", "seed-2dof", [], "1:30:2", "1:30:2"),
    ("seed-2dof-fine", "seed-2dof", [], "7:15:0.5", "7:15:0.5"),
    ("mini-cheetah-1dof", "mini-cheetah-1dof", [], "1:40:0.5", None),
    ("mini-cheetah-2dof-coarse", "mini-cheetah-2dof", [], "1:30:2", "1:30:2"),
    ("mini-cheetah-2dof-fine", "mini-cheetah-2dof", [], "around:mini-cheetah-2dof-coarse",
     "around:mini-cheetah-2dof-coarse"),
]


def _ratio(result) -> str:
    if np.isnan(result["knee_ratio"]):
        return f"{result['hip_ratio']:g}"
    return f"{result['hip_ratio']:g}/{result['knee_ratio']:g}"


def _best_text(sweep: SweepResult) -> str:
    best, checked = sweep.best, sweep.best_checked
    if best is None:
        return "no design solved"
    text = (f"best {_ratio(best):>9s} {best['height_m']:.3f} m "
            f"(re-simulated {best['resim_height_m']:.3f} m, {100 * best['resim_error']:.1f}% off)")
    n = int(sweep.table["checked_height_m"].notna().sum())
    if checked is None:
        return text + f"; no design passed the {100 * sweep.config.solver.accuracy:g}% check"
    return text + (f"; best checked {_ratio(checked)} {checked['checked_height_m']:.3f} m "
                   f"({n}/{len(sweep.table)} designs checked)")


def run_default_study(out: Path, figures=True, progress=None, studies=STUDIES) -> str:
    """Run the paper's studies under both conventions; return the text summary."""
    lines = ["actuopt default study: best gear ratios (hip/knee) and heights", ""]
    with staged_output(out) as stage:
        found = {}
        for name, preset, overrides, hip, knee in studies:
            config = load_config(preset, overrides=overrides)
            config = config.model_copy(update={"name": name})
            hips, knees = (_grid(text, found, joint) if text else None
                           for text, joint in ((hip, "hip_ratio"), (knee, "knee_ratio")))
            result = run_sweep(config, hips, knees, progress)
            folder = stage / name
            folder.mkdir()
            write_sweep(result, folder, figures)
            found[name] = result
            lines.append(f"{name:26s} {_best_text(result)}")
        lines += ["", *_comparison(found)]
        (stage / "summary.txt").write_text("\n".join(lines) + "\n")
        from actuopt.report import write_study_report
        write_study_report(stage, COMPARISONS, with_studies=False)
    return "\n".join(lines)


def _grid(text: str, found: dict, joint: str):
    if not text.startswith("around:"):
        return parse_range(text)
    centre = found[text.removeprefix("around:")]
    best = centre.best_checked or centre.best
    middle = best[joint]
    low = max(0.5, middle - 4.0)
    return parse_range(f"{low:g}:{low + 8.0:g}:0.5")


# Pairs of studies set side by side: (seed formulation, the one compared with it).
COMPARISONS = (("seed-1dof", "mini-cheetah-1dof"),
               ("seed-1dof", "seed-1dof-accurate"),
               ("seed-2dof-fine", "mini-cheetah-2dof-fine"))


def _comparison(found: dict) -> list[str]:
    """Seed vs physical, stated from the numbers."""
    lines = []
    for seed, physical in COMPARISONS:
        if seed not in found or physical not in found:
            continue
        a = found[seed].best
        b = found[physical].best_checked or found[physical].best
        if a is None or b is None:
            continue
        height_b = b["checked_height_m"] if b["checked_height_m"] == b["checked_height_m"] else b["height_m"]
        change = "the same" if _ratio(a) == _ratio(b) else f"{_ratio(b)} instead of {_ratio(a)}"
        lines.append(f"{physical} vs {seed}: best ratio {change}; height "
                     f"{height_b:.3f} m vs {a['height_m']:.3f} m "
                     f"({100 * (height_b / a['height_m'] - 1):+.0f}%)")
    return lines
