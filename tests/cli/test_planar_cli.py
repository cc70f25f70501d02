"""`actuopt solve` on the planar monoped, end to end: the check's verdict first, and a
solution.json from which the plan can be replayed."""

import json

import numpy as np
import pytest

from helpers import actuopt_in_process


@pytest.mark.slow
def test_solve_writes_a_checked_planar_monoped(capsys, tmp_path):
    out = tmp_path / "out"
    status, stdout, stderr = actuopt_in_process(
        capsys, "solve", "--preset", "mini-cheetah-planar", "--hip", "5", "--knee", "5",
        "--set", 'solver.starts=["countermovement"]', "--no-figures", "--require-check",
        "--out", str(out), cwd=tmp_path)
    assert status == 0, stderr
    assert stdout.splitlines()[0].startswith("passed the 1% check")
    record = json.loads((out / "solution.json").read_text())
    series = record["series"]
    assert record["goal"] == "height" and record["passed_by"]
    assert abs(record["touchdown_pitch_deg"]) <= 15 + 1e-6
    fx, fz = np.atleast_2d(series["foot_force_x"]), np.atleast_2d(series["foot_force_z"])
    weight = 9.81 * record["total_mass_kg"]
    assert np.all(np.abs(fx) <= 0.4 * fz + 0.01 * weight) and fz.min() >= -0.01 * weight
    # The CoM's takeoff speed gives the reported apex: z_takeoff - z_start + vz^2 / 2g.
    apex = series["com_z"][-1] - series["com_z"][0] + series["com_vz"][-1] ** 2 / (2 * 9.81)
    assert record["height_m"] == pytest.approx(apex, rel=1e-9)
