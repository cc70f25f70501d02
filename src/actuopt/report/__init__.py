"""The interactive HTML report: ``DIR/report.html``, one self-contained file.

A sweep folder (``results.csv``, ``summary.json``, ``series.npz``) gets a page with the
answer, the height curve or map, and the details of any design clicked. A folder of
``actuopt run`` (one sweep folder per study) gets a page setting the seed formulation
against the physical one (the pairs named in its ``run.json``), and each study its own
page.
"""

from __future__ import annotations

from pathlib import Path

from actuopt.errors import ActuoptError
from actuopt.report.content import read_sweep_folder, sweep_page_data
from actuopt.report.page import encode_series, render

REPORT_NAME = "report.html"


def write_sweep_report(folder: Path) -> Path:
    sweep = read_sweep_folder(folder)
    data = sweep_page_data(sweep)
    data["series"] = encode_series(sweep.series)
    data["touchdown_series"] = encode_series(sweep.series.touchdown if sweep.series else None)
    data["pose_series"] = encode_series(sweep.series.poses if sweep.series else None)
    path = Path(folder) / REPORT_NAME
    path.write_text(render(f"actuopt sweep: {data['facts']['preset']}", data), encoding="utf-8")
    return path


def write_study_report(folder: Path, comparisons=None, with_studies=True) -> Path:
    """The run folder's page (and, ``with_studies``, each study's own page first).

    ``comparisons`` (pairs of study names) default to those of ``FOLDER/run.json``.
    """
    from actuopt.report.study import read_run_comparisons, study_folders, study_page_data

    if comparisons is None:
        comparisons = read_run_comparisons(folder)
    if with_studies:
        for name in study_folders(folder):
            write_sweep_report(Path(folder) / name)
    data = study_page_data(folder, comparisons)
    path = Path(folder) / REPORT_NAME
    path.write_text(render("actuopt run: seed and physical formulations", data), encoding="utf-8")
    return path


def write_report(folder: Path) -> Path:
    """``actuopt report DIR``: a sweep folder's page, a parameter study's, or a run
    folder's (the default study's or the paper study's)."""
    from actuopt.report.answer_run import is_answer_run, write_answer_report

    folder = Path(folder)
    if (folder / "results.csv").is_file():
        return write_sweep_report(folder)
    if (folder / "study.csv").is_file():
        from actuopt.report.parameter_study import write_parameter_study_report
        return write_parameter_study_report(folder)
    if is_answer_run(folder):
        return write_answer_report(folder)
    if folder.is_dir() and any((sub / "results.csv").is_file() for sub in folder.iterdir()):
        return write_study_report(folder)
    raise ActuoptError(f"not a sweep folder: {folder} (no results.csv)")


__all__ = ["REPORT_NAME", "write_report",
           "write_study_report", "write_sweep_report"]
