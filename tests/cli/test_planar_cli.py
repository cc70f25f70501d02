"""`actuopt solve` on the planar monoped, end to end: the check's verdict first, and a
solution.json from which the plan can be replayed."""

import json

import numpy as np
import pandas as pd
import pytest

from actuopt import load_config
from actuopt.output.series import read_series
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


@pytest.mark.slow
def test_solve_for_distance_says_distance_and_is_the_ballistic_range(capsys, tmp_path):
    """`task.goal = "distance"` (with `task.landing = "check"`: the touchdown's line):
    the answer names a distance, the CoM's travel from its
    start until it falls back to its takeoff height, x_takeoff - x_start + vx * 2 vz / g.
    (With the seed's joint limits the shank cannot point behind the knee, so the leg
    cannot push forward: millimetres; docs/findings.md.)"""
    out = tmp_path / "out"
    status, stdout, stderr = actuopt_in_process(
        capsys, "solve", "--preset", "mini-cheetah-planar", "--hip", "5", "--knee", "5",
        "--set", 'task.goal="distance"', "--set", 'solver.starts=["countermovement"]',
        "--set", 'task.landing="check"', "--no-figures", "--out", str(out), cwd=tmp_path)
    assert status == 0, stderr
    lines = stdout.splitlines()
    assert " check: distance " in lines[0] and lines[1].startswith("distance "), lines[:2]
    # The planar touchdown: the rigid impact of the sticking foot, in one line.
    assert any(line.startswith("landing (rigid impact; the pad and the landing stance are "
                               "not built for the free body): foot speed ") for line in lines)
    record = json.loads((out / "solution.json").read_text())
    series = record["series"]
    travel = (series["com_x"][-1] - series["com_x"][0]
              + series["com_vx"][-1] * 2 * series["com_vz"][-1] / 9.81)
    assert record["goal"] == "distance"
    assert record["distance_m"] == pytest.approx(travel, rel=1e-9)
    assert record["height_m"] == record["distance_m"]


@pytest.mark.slow
def test_a_planar_sweep_draws_the_body_and_its_cones(capsys, tmp_path):
    """The sweep's figures of a planar design are the body's (snapshots, animation) and
    its foot's friction cone, not the rail's leg, and the report embeds them and its
    own animation's outlines."""
    out = tmp_path / "out"
    status, _, stderr = actuopt_in_process(
        capsys, "sweep", "--preset", "mini-cheetah-planar", "--hip", "5:5:1", "--knee",
        "5:5:1", "--set", 'solver.starts=["countermovement"]', "--workers", "1", "--quiet",
        "--out", str(out), cwd=tmp_path)
    assert status == 0, stderr
    figures = {p.name for p in (out / "figures").iterdir()}
    assert {"jump.png", "friction_cone.png", "jump.gif"} <= figures
    page = (out / "report.html").read_text()
    assert '"planar":{"friction":0.4,"goal":"height","figures":[{"title":' in page
    assert page.count('"mime":"image/png"') >= 2 and '"mime":"image/gif"' in page
    assert '"pose_series":{' in page
    # The report's animation (series.npz's pose block): the outline from the start to the
    # touchdown, when the CoM is back at its takeoff height, 2 vz / g after the stance;
    # the body's box and each link keep their lengths in every frame, the flight's
    # included (within the 12-bit quantization, 1 mm here).
    config = load_config("mini-cheetah-planar")
    row = pd.read_csv(out / "results.csv").iloc[0]
    values = read_series(out).values(0)
    t = values["pose_t"]
    assert t[0] == 0.0
    flight = 2 * row["takeoff_velocity_mps"] / 9.81
    assert t[-1] == pytest.approx(row["stance_time_s"] + flight, rel=1e-3)
    point = [np.array([values[f"pose_x{k}"], values[f"pose_z{k}"]]) for k in range(7)]

    def length(a, b):
        return np.linalg.norm(point[a] - point[b], axis=0)

    leg, body = config.leg, config.body
    assert np.allclose(length(0, 1), body.length, atol=1e-3)  # the box's underside
    assert np.allclose(length(1, 2), 2 * leg.hip_clearance, atol=1e-3)  # its front
    assert np.allclose(length(4, 5), leg.thigh_length, atol=1e-3)  # hip to knee
    assert np.allclose(length(5, 6), leg.shank_length, atol=1e-3)  # knee to foot
    in_flight = t > row["stance_time_s"]
    assert in_flight.sum() > 10 and point[6][1][in_flight].min() > 0  # the foot off the ground
