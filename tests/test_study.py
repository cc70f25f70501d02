"""The default study's machinery, on small grids."""

from actuopt.study import _grid, run_default_study

SMALL = [
    ("seed-1dof", "seed-1dof", [], "10:11:0.5", None),
    ("mini-cheetah-1dof", "mini-cheetah-1dof", [], "9:11:1", None),
]


def test_default_study_writes_every_sweep_and_compares(tmp_path):
    out = tmp_path / "study"
    text = run_default_study(out, figures=False, studies=SMALL)
    assert (out / "summary.txt").read_text().strip() == text.strip()
    for name, *_ in SMALL:
        assert (out / name / "results.csv").exists()
        assert (out / name / "summary.json").exists()
        assert (out / name / "report.html").exists()
    assert "The best design" in (out / "report.html").read_text()  # the comparison in words
    assert "mini-cheetah-1dof vs seed-1dof: best ratio" in text
    assert "10.5 0.612 m" in text and "no design passed the 1% check" in text


class _Fake:
    def __init__(self, hip, knee):
        self.best_checked = {"hip_ratio": hip, "knee_ratio": knee}
        self.best = self.best_checked


def test_fine_grid_is_centred_on_the_coarse_optimum():
    found = {"coarse": _Fake(7.0, 3.0)}
    hips = _grid("around:coarse", found, "hip_ratio")
    knees = _grid("around:coarse", found, "knee_ratio")
    assert hips[0] == 3.0 and hips[-1] == 11.0 and len(hips) == 17
    assert knees[0] == 0.5 and knees[-1] == 8.5
