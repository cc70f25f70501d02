"""The default study's machinery, on small grids."""

import numpy as np
import pytest

import actuopt.study
from actuopt.result import JumpResult, design_key
from actuopt.study import run_default_study
from actuopt.sweep import SweepResult
from actuopt.sweep.table import results_table

SMALL = [
    ("seed-1dof", "seed-1dof", [], "10:11:0.5", None),
    ("mini-cheetah-1dof", "mini-cheetah-1dof", [], "9:11:1", None),
]


@pytest.mark.slow  # two sweeps of full presets, with their reports
def test_default_study_writes_every_sweep_and_compares(tmp_path):
    out = tmp_path / "study"
    text = run_default_study(out, figures=False, studies=SMALL)
    assert (out / "summary.txt").read_text().strip() == text.strip()
    for name, *_ in SMALL:
        assert (out / name / "results.csv").exists()
        assert (out / name / "summary.json").exists()
        assert (out / name / "report.html").exists()
    assert "The best design" in (out / "report.html").read_text()  # the comparison in words
    assert "mini-cheetah-1dof vs seed-1dof\n    The best design" in text
    assert "10.5 at 0.6119 m, unchecked" in text
    assert "No design passed the 1% re-simulation check" in text


class _FineGridSwept(Exception):
    pass


def test_fine_grid_is_centred_on_the_coarse_optimum(tmp_path, monkeypatch):
    """A study ``around:coarse`` sweeps the grid centred on the coarse study's best
    checked design (here hip 7, knee 3; the knee grid stops at the smallest step)."""
    grids = {}

    def coarse_best_at_7_3(config, hips, knees, out, figures=True, **options):
        grids[config.name] = (np.asarray(hips), np.asarray(knees))
        if config.name == "fine":
            raise _FineGridSwept
        best = JumpResult(hip_ratio=7.0, knee_ratio=3.0, success=True, height_m=0.5,
                          config=config)
        best.diagnosis.checked_height_m = 0.5
        return SweepResult(config, results_table([best]), {design_key(7.0, 3.0): best})

    monkeypatch.setattr(actuopt.study, "run_and_write_sweep", coarse_best_at_7_3)
    studies = [("coarse", "seed-2dof", [], "1:30:2", "1:30:2"),
               ("fine", "seed-2dof", [], "around:coarse", "around:coarse")]
    with pytest.raises(_FineGridSwept):
        run_default_study(tmp_path / "run", figures=False, studies=studies, workers=1)
    hips, knees = grids["fine"]
    assert hips[0] == 3.0 and hips[-1] == 11.0 and len(hips) == 17
    assert knees[0] == 0.5 and knees[-1] == 8.5
