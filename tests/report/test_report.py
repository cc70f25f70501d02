"""The HTML report: its contents, its size, and its behaviour in a real browser."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from actuopt.config import load_config
from actuopt.errors import ActuoptError
from actuopt.report import write_report
from actuopt.report.content import answer_sentences, copper_loss, read_sweep_folder
from actuopt.output.series import (SAMPLES, DesignSeries, quantize,
                                   read_series, write_series)
from actuopt.report.study import (RUN_MANIFEST, comparison_sentences, read_run_comparisons,
                                  study_page_data, write_run_manifest)
from actuopt.studies.sweep_folder import write_sweep
from actuopt.sweep import run_sweep
from actuopt.ocp.task import JumpTask
from actuopt.ocp.parameters import model_values
from helpers import Page, assert_one_line_exit_2

REPORT_BUDGET_BYTES = 20_000_000


@pytest.fixture(scope="module")
def sweep_1d(tmp_path_factory):
    """seed-1dof on a short fixed stance: three designs in about a second."""
    config = load_config("seed-1dof", overrides=["task.intervals=30", "task.stance_time=0.5",
                                                 "task.max_stance_time=0.5"])
    result = run_sweep(config, [8.0, 10.0, 12.0], workers=1)
    folder = tmp_path_factory.mktemp("seed-1dof")
    write_sweep(result, folder, figures=False)
    return folder, result


@pytest.fixture(scope="module")
def sweep_landing_1d(tmp_path_factory):
    """mini-cheetah-1dof with its landing check, three designs on a coarse mesh: seconds."""
    config = load_config("mini-cheetah-1dof", overrides=[
        "task.intervals=24", 'solver.refine="none"', 'solver.starts=["extension"]'])
    result = run_sweep(config, [6.0, 10.0, 30.0], workers=1)
    folder = tmp_path_factory.mktemp("mini-cheetah-1dof-landing")
    write_sweep(result, folder, figures=False)
    return folder, result


@pytest.fixture(scope="module")
def sweep_2d(tmp_path_factory):
    """A 2 x 3 grid of the physical 2DoF leg on a coarse mesh, one start: seconds.

    24 intervals, so that some designs pass the re-simulation check (on 12, none does).
    Without the landing check, which doubles its time (tests/landing/test_landing.py covers a
    landing sweep's report).
    """
    config = load_config("mini-cheetah-2dof", overrides=[
        "task.intervals=24", 'solver.refine="none"', 'solver.starts=["extension"]',
        'task.landing="none"'])
    result = run_sweep(config, [6.0, 12.0], [6.0, 9.0, 12.0], workers=1)
    folder = tmp_path_factory.mktemp("mini-cheetah-2dof")
    write_sweep(result, folder, figures=False)
    return folder, result


# ------------------------------------------------------------------ without a browser

def test_report_is_one_self_contained_file(sweep_1d):
    folder, _ = sweep_1d
    text = (folder / "report.html").read_text()
    assert not re.search(r"<(script|link|img|iframe)[^>]*\b(src|href)\s*=", text, re.I)
    assert "Plotly.newPlot" in text and len(text) > 1_000_000  # plotly.js is inlined


def test_series_file_holds_every_design_within_quantization(sweep_2d):
    folder, result = sweep_2d
    series = read_series(folder)
    assert series.codes.shape == (6, len(series.rows), SAMPLES)
    assert series.solved.sum() == result.table["success"].sum()
    best = result.best
    index = next(i for i, (h, k) in enumerate(zip(series.hip_ratio, series.knee_ratio))
                 if (h, k) == (best.hip_ratio, best.knee_ratio))
    values = series.values(index)
    assert values["t"][-1] == pytest.approx(best.stance_time_s, rel=1e-4)
    torque = np.asarray(best.trajectory.torque)
    assert np.abs(values["torque_hip"]).max() == pytest.approx(np.abs(torque[0]).max(), rel=1e-3)
    # The foot stays on the ground under the hip's rail geometry: hip above the foot.
    assert (values["hip_y"] > 0).all()


def test_answer_names_the_best_design_and_how_far_the_next_are(sweep_1d):
    folder, _ = sweep_1d
    sweep = read_sweep_folder(folder)
    table = sweep.table.sort_values("height_m", ascending=False)
    best, second = table.iloc[0], table.iloc[1]
    text = " ".join(answer_sentences(sweep))
    assert (f"The paper's answer (the optimizer's best, as the paper reports it): "
            f"{best['hip_ratio']:g} at {best['height_m']:.4f} m, unchecked") in text
    loss = 100 * (second["height_m"] / best["height_m"] - 1)
    assert f"{second['hip_ratio']:g} {second['height_m']:.3f} m ({loss:+.2f}%)" in text
    assert "No design passed the 1% re-simulation check" in text  # the seed's Euler step


@pytest.mark.parametrize("which, figures", [
    ("sweep_1d", ["height_vs_ratio.png"]),
    pytest.param("sweep_2d", ["height_contour.png", "height_surface.png"], marks=pytest.mark.slow),
])
def test_sweep_figures_of_a_curve_and_of_a_map(request, tmp_path, which, figures):
    """The sweep's PNG figures (the flagged and unchecked designs marked), and its best
    design's (the animation is left out here: the CLI tests make one)."""
    from actuopt.figures.design import sweep_figures

    _, result = request.getfixturevalue(which)
    sweep_figures(result, tmp_path, animate=False)
    for name in figures + ["torque_speed.png", "time_series.png"]:
        assert (tmp_path / name).stat().st_size > 1000, name


def test_copper_loss_from_electrical_data_or_from_the_line():
    electrical = load_config("mini-cheetah-1dof", overrides=['motor.catalog="mini-cheetah-electrical"'])
    loss = copper_loss(electrical)
    assert loss["coefficient"] == pytest.approx(0.173 / 0.075**2) and not loss["estimate"]
    line_only = copper_loss(load_config("mini-cheetah-1dof"))
    motor = load_config("mini-cheetah-1dof").motor.motor()
    assert line_only["coefficient"] == pytest.approx(1 / abs(motor.line_slope))
    assert line_only["estimate"] and "estimate" in line_only["how"]



def test_page_time_scales_are_the_figures_colormaps():
    """The report's colour scales are written out (no matplotlib in the report); they
    must stay the colormaps of the PNG figures."""
    import matplotlib

    from actuopt.figures.style import JOINT_MAPS, JOINT_TIME_SCALES

    for joint, name in JOINT_MAPS.items():
        cmap = matplotlib.colormaps[name]
        assert JOINT_TIME_SCALES[joint] == [[x, matplotlib.colors.to_hex(cmap(x))]
                                            for x, _ in JOINT_TIME_SCALES[joint]]
        assert [x for x, _ in JOINT_TIME_SCALES[joint]] == [k / 5 for k in range(6)]

def _synthetic_grid(folder: Path, template: Path, side: int = 100):
    """A side x side sweep folder built from one real design, without solving it."""
    real = read_sweep_folder(template)
    series = real.series
    hips, knees = np.meshgrid(np.linspace(1, 30, side), np.linspace(1, 30, side), indexing="ij")
    count = side * side
    rng = np.random.default_rng(0)
    row = real.table.iloc[0]
    table = pd.DataFrame([row] * count).reset_index(drop=True)
    table["hip_ratio"], table["knee_ratio"] = hips.ravel(), knees.ravel()
    table["height_m"] = 0.5 + 0.1 * np.sin(hips.ravel() / 5) * np.cos(knees.ravel() / 7)
    table["checked_height_m"] = table["height_m"]
    table.drop(columns=["success"]).to_csv(folder / "results.csv", index=False)
    shutil.copy(template / "summary.json", folder / "summary.json")
    # Each design: the real series, stretched in time and amplitude by its own amounts.
    warps, gains = rng.uniform(0.7, 1.4, count), rng.uniform(0.6, 1.5, count)

    def stretched(block):
        first = block.values(int(np.flatnonzero(block.solved)[0]))
        rows = np.array([first[name] for name in block.rows])
        where = np.linspace(0, 1, rows.shape[1])
        pairs = [quantize(np.array([np.interp(where**warp, where, r) for r in rows]) * gain)
                 for warp, gain in zip(warps, gains)]
        return DesignSeries(block.rows, hips.ravel(), knees.ravel(), np.ones(count, bool),
                            np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))

    grid = stretched(series)
    if series.touchdown is not None:
        grid.touchdown = stretched(series.touchdown)
    write_series(grid, folder)


@pytest.mark.slow  # a report of 10,000 designs, each with its landing
def test_report_of_a_100x100_grid_stays_under_20_mb(tmp_path):
    config = load_config("mini-cheetah-2dof", overrides=[
        "task.intervals=24", 'solver.refine="none"', 'solver.starts=["extension"]'])
    template = tmp_path / "template"
    template.mkdir()
    write_sweep(run_sweep(config, [9.0], [9.0], workers=1), template, figures=False)
    assert read_series(template).touchdown is not None
    folder = tmp_path / "grid"
    folder.mkdir()
    _synthetic_grid(folder, template)
    path = write_report(folder)
    size = path.stat().st_size
    data = json.loads(re.search(r'id="report-data">(.*?)</script>', path.read_text(), re.S).group(1))
    assert data["series"]["designs"] == 10_000 and len(data["table"]["hip_ratio"]) == 10_000
    assert data["touchdown_series"]["designs"] == 10_000
    assert size < REPORT_BUDGET_BYTES, f"{size / 1e6:.1f} MB"


def test_series_carry_each_designs_touchdown(sweep_landing_1d, sweep_1d):
    """The pad's peaks and the landing stance, as the report's animation and landing
    plots read them: against the results' own columns and the leg's kinematics."""
    folder, result = sweep_landing_1d
    sweep_1d_folder = sweep_1d[0]
    series = read_series(folder)
    assert "landing_t" in series.touchdown.rows and "pad_input_torque_hip" in series.touchdown.rows
    assert read_series(sweep_1d_folder).touchdown is None  # a sweep that does not land
    task = JumpTask(result.config)
    stances = 0
    for index, hip in enumerate(series.hip_ratio):
        design = result.results[(hip, None)]
        values, landing = series.values(index), design.landing
        quantum = 1 / 2047  # of the series' peak
        assert np.abs(values["pad_input_torque_hip"]).max() == pytest.approx(
            landing.hip_peak_input_torque_nm, rel=quantum)  # the peak is a sample
        assert values["pad_force"].max() == pytest.approx(landing.peak_ground_force_n, rel=quantum)
        if "stance_t" not in landing.series:
            assert not values["landing_t"].any()
            continue
        stances += 1
        assert values["landing_t"][0] == 0.0
        assert values["landing_t"][-1] == pytest.approx(landing.landing_stance_time_s, rel=quantum)
        assert np.abs(values["landing_input_torque_hip"]).max() == pytest.approx(
            landing.landing_stance_input_torque_nm, rel=2 * quantum)
        # Touchdown in the takeoff pose; rest in the stance's last pose.
        mp = model_values(task.parameters(hip))
        for node, sample in ((design.trajectory.angles[:, -1], 0), (landing.series["stance_angles"][:, -1], -1)):
            points = np.asarray(task.model.points(node, 0.0, mp))
            assert values["landing_hip_y"][sample] == pytest.approx(points[1, 0], abs=1e-3)
            assert values["landing_foot_x"][sample] == pytest.approx(points[0, 2], abs=1e-3)
    assert stances >= 2


def test_report_of_a_folder_without_results_is_one_line_exit_2(run_cli, tmp_path):
    status, _, stderr = run_cli("report", str(tmp_path))
    assert_one_line_exit_2(status, stderr, "not a sweep folder")
    assert stderr.strip().splitlines() == [
        f"actuopt: error: not a sweep folder: {tmp_path} (no results.csv)"]
    assert not (tmp_path / "report.html").exists()


@pytest.fixture(scope="module")
def run_folder(sweep_1d, tmp_path_factory):
    """A folder like `actuopt run`'s: seed-1dof, and a 'physical' copy whose best moved."""
    folder = tmp_path_factory.mktemp("run")
    seed, _ = sweep_1d
    without_report = shutil.ignore_patterns("report.html")
    shutil.copytree(seed, folder / "seed-1dof", ignore=without_report)
    physical = folder / "mini-cheetah-1dof"
    shutil.copytree(seed, physical, ignore=without_report)
    table = pd.read_csv(physical / "results.csv")
    table["height_m"] = [0.50, 0.58, 0.55]  # ratios 8, 10, 12
    table["checked_height_m"] = table["height_m"]
    table.to_csv(physical / "results.csv", index=False)
    summary = json.loads((physical / "summary.json").read_text())
    summary["config"]["leg"]["convention"] = "physical"  # ranked by its checked heights
    (physical / "summary.json").write_text(json.dumps(summary))
    (folder / "summary.txt").write_text("actuopt default study\n")
    write_run_manifest(folder, [("seed-1dof", "mini-cheetah-1dof")])
    return folder


def test_run_folder_compares_seed_and_physical_in_words(run_folder):
    studies = {"seed-1dof": read_sweep_folder(run_folder / "seed-1dof"),
               "mini-cheetah-1dof": read_sweep_folder(run_folder / "mini-cheetah-1dof")}
    seed_best = studies["seed-1dof"].table["height_m"].max()
    text = " ".join(comparison_sentences("seed-1dof", studies["seed-1dof"], "mini-cheetah-1dof",
                                         studies["mini-cheetah-1dof"]))
    assert "The best design moves from 12 (seed-1dof) to 10 (mini-cheetah-1dof)." in text
    assert f"0.580 m (checked) against {seed_best:.3f} m (optimizer's, unchecked)" in text
    assert f"{100 * (1 - 0.58 / seed_best):.1f}% lower" in text
    assert "At seed-1dof's best design 12, mini-cheetah-1dof jumps 0.550 m, 5.2% below" in text
    data = study_page_data(run_folder, [("seed-1dof", "mini-cheetah-1dof")])
    assert [s["name"] for s in data["studies"]] == ["mini-cheetah-1dof", "seed-1dof"]


def test_report_command_on_a_run_folder_writes_every_page(run_cli, run_folder):
    status, stdout, stderr = run_cli("report", str(run_folder))
    assert status == 0, stderr
    assert stdout.strip() == f"wrote {run_folder / 'report.html'}"
    for page in ("report.html", "seed-1dof/report.html", "mini-cheetah-1dof/report.html"):
        assert (run_folder / page).stat().st_size > 1_000_000
    data = json.loads(re.search(r'id="report-data">(.*?)</script>',
                                (run_folder / "report.html").read_text(), re.S).group(1))
    assert [(c["seed"], c["physical"]) for c in data["comparisons"]] == [
        ("seed-1dof", "mini-cheetah-1dof")]  # the pair of its run.json


def test_run_manifest_names_the_comparisons_and_may_be_missing(run_folder, tmp_path):
    assert json.loads((run_folder / RUN_MANIFEST).read_text()) == {
        "comparisons": [["seed-1dof", "mini-cheetah-1dof"]]}
    assert read_run_comparisons(run_folder) == [("seed-1dof", "mini-cheetah-1dof")]
    assert read_run_comparisons(tmp_path) == []  # no run.json: no comparison section
    (tmp_path / RUN_MANIFEST).write_text('{"comparisons": [["seed-1dof"]]}')
    with pytest.raises(ActuoptError, match="not a run manifest"):
        read_run_comparisons(tmp_path)


# ------------------------------------------------------------------ in a browser

def _check_plots_and_animation(page: Page, expected_plots: set[str]):
    plots = page.plots()
    assert expected_plots <= set(plots), plots
    assert all(points > 0 for points in plots.values()), plots
    slider = page.page.locator("#time-slider")
    assert slider.input_value() == "0"
    page.page.click("#play")
    page.page.wait_for_function("() => Number(document.getElementById('time-slider').value) > 3",
                                timeout=10_000)
    assert "t = 0.000 s" not in page.page.inner_text("#time-label")
    page.page.click("#play")  # pause: the time series' cursor shows the frame's time
    cursor = page.page.evaluate("() => document.getElementById('series-angles').layout.shapes[0].x0")
    label = page.page.inner_text("#time-label")
    assert label.startswith(f"t = {cursor:.3f} s"), (label, cursor)


@pytest.mark.browser
def test_2d_report_in_chromium(browser, sweep_2d):
    folder, result = sweep_2d
    page = Page(browser, folder / "report.html")
    best = result.best_checked
    assert page.torque_speed_title() == f"hip, gear {best.hip_ratio:g}"
    before = (page.page.inner_text("#detail-title"), page.path_speeds())
    other = (6.0, 12.0) if (best.hip_ratio, best.knee_ratio) != (6.0, 12.0) else (12.0, 6.0)
    page.click_design("overview-contour", *other)
    page.page.wait_for_function(
        "t => document.getElementById('detail-title').textContent !== t", arg=before[0])
    assert page.page.inner_text("#detail-title").startswith(f"Design hip {other[0]:g}, knee {other[1]:g}")
    assert page.torque_speed_title() == f"hip, gear {other[0]:g}"
    assert page.path_speeds() != before[1]
    _check_plots_and_animation(page, {
        "overview-contour", "overview-surface", "torque-speed-hip", "torque-speed-knee",
        "series-angles", "series-speeds", "series-torques", "series-force", "series-power",
        "animation"})
    assert page.errors == []


@pytest.mark.browser
def test_1d_report_in_chromium(browser, sweep_1d):
    folder, result = sweep_1d
    page = Page(browser, folder / "report.html")
    assert page.torque_speed_title() == f"hip, gear {result.best.hip_ratio:g}"
    eight = result.table.set_index("hip_ratio").loc[8.0, "height_m"]
    page.click_design("overview-curve", 8.0, eight)
    page.page.wait_for_function(
        "() => document.getElementById('torque-speed-hip').layout.title.text === 'hip, gear 8'")
    assert page.page.inner_text("#detail-title").startswith("Design gear ratio 8:")
    _check_plots_and_animation(page, {"overview-curve", "torque-speed-hip", "series-power",
                                      "animation"})
    assert page.errors == []


@pytest.mark.browser
def test_each_designs_landing_in_chromium(browser, sweep_landing_1d):
    """Each design's landing: its impact numbers, the pad's and the landing stance's
    input-gear torques against the failure line, and the animation continued from the
    flight into the touchdown and the landing stance to rest."""
    folder, result = sweep_landing_1d
    page = Page(browser, folder / "report.html")
    task = JumpTask(result.config)
    for hip in (6.0, 10.0):
        design = result.results[(hip, None)]
        landing = design.landing
        page.click_design("overview-curve", hip, design.height_m)
        page.page.wait_for_function(
            "g => document.getElementById('torque-speed-hip').layout.title.text === `hip, gear ${g}`",
            arg=f"{hip:g}")
        lands = "lands its own jump" if landing.landable == 1 else "cannot land its own jump"
        assert page.page.inner_text("#detail-title").endswith(lands)
        numbers = page.page.inner_text("#landing-numbers")
        assert f"{landing.touchdown_speed_mps:.3f} m/s" in numbers
        assert f"{landing.effective_mass_kg:.3f} / {landing.locked_mass_kg:.3f} kg" in numbers
        assert f"{landing.hip_peak_input_torque_nm:.3f} N·m" in numbers
        plots = page.plots()
        assert plots["landing-pad"] > 0 and plots["landing-stance"] > 0
        failure = page.page.evaluate(
            "() => document.getElementById('landing-stance').layout.shapes.map(s => s.y0)")
        assert sorted(failure)[:1] == [-11.0] and 11.0 in failure
        # The animation's phases in order, its last frame at rest in the stance's last pose.
        phases, last = page.page.evaluate("""() => [[...new Set(animation.frames.map(f => f.phase))],
            animation.frames.at(-1)]""")
        assert phases == ["stance", "flight", "landing"]
        assert last["since"] == pytest.approx(landing.landing_stance_time_s, abs=1 / 60)
        mp = model_values(task.parameters(hip))
        rest = np.asarray(task.model.points(landing.series["stance_angles"][:, -1], 0.0, mp))
        assert last["y"][0] == pytest.approx(rest[1, 0], abs=2e-3)
        assert last["x"][2] == pytest.approx(rest[0, 2], abs=2e-3)
    # Drag the slider to the end: the label and the landing plot's cursor say where.
    page.page.evaluate("""() => { const s = document.getElementById('time-slider');
        s.value = s.max; s.dispatchEvent(new Event('input')); }""")
    assert "after touchdown" in page.page.inner_text("#time-label")
    cursor = page.page.evaluate("""() => document.getElementById('landing-stance').layout.shapes
        .find(s => s.name === 'cursor')""")
    assert cursor["visible"] and cursor["x0"] > 0
    assert page.errors == []


@pytest.mark.browser
def test_a_design_without_its_landing_stance_and_an_older_folder_in_chromium(
        browser, sweep_landing_1d, tmp_path):
    """The page says why a landing is not drawn: the best design's stance removed (as for
    a design beyond its largest landing speed), or a folder whose series.npz predates the
    touchdown block (the animation then stops at the end of the flight)."""
    folder, _ = sweep_landing_1d
    for case in ("no stance", "older folder"):
        copy_folder = tmp_path / case.replace(" ", "-")
        shutil.copytree(folder, copy_folder, ignore=shutil.ignore_patterns("report.html"))
        series = read_series(copy_folder)
        table = pd.read_csv(copy_folder / "results.csv")
        best = int(table["checked_height_m"].idxmax())
        if case == "no stance":
            landing_rows = [r for r, name in enumerate(series.touchdown.rows) if name.startswith("landing_")]
            series.touchdown.codes[best, landing_rows] = 0
            table.loc[best, "landing_status"] = "beyond the largest landing speed 2 m/s"
            table.to_csv(copy_folder / "results.csv", index=False)
        else:
            series.touchdown = None
        write_series(series, copy_folder)
        write_report(copy_folder)
        page = Page(browser, copy_folder / "report.html")
        title = page.page.evaluate("() => document.getElementById('landing-stance').layout.title.text")
        phases = page.page.evaluate("() => [...new Set(animation.frames.map(f => f.phase))]")
        assert phases == ["stance", "flight"], case
        if case == "no stance":
            assert title == "landing stance: no solution (beyond the largest landing speed 2 m/s)"
            assert page.plots()["landing-pad"] > 0
        else:
            assert title.startswith("no touchdown series in this folder (written by an older actuopt")
            assert "then the touchdown" not in page.page.inner_text("#report")
        assert page.errors == []


@pytest.mark.browser
def test_run_report_in_chromium(browser, run_folder):
    write_report(run_folder)
    page = Page(browser, run_folder / "report.html")
    assert page.plots() and all(n > 0 for n in page.plots().values())
    assert "moves from 12 (seed-1dof) to 10" in page.page.inner_text("main")
    assert page.page.locator("a[href='seed-1dof/report.html']").count() == 1
    assert page.errors == []


def test_seed_formulation_is_ranked_by_the_optimizer_as_in_the_paper(sweep_1d, tmp_path):
    folder, _ = sweep_1d
    copy = tmp_path / "seed"
    shutil.copytree(folder, copy)
    table = pd.read_csv(copy / "results.csv")
    table["checked_height_m"] = [np.nan, 0.1, np.nan]  # one (weak) design passed
    table.to_csv(copy / "results.csv", index=False)
    assert read_sweep_folder(copy).ranking_column == "height_m"
    summary = json.loads((copy / "summary.json").read_text())
    summary["config"]["leg"]["convention"] = "physical"
    (copy / "summary.json").write_text(json.dumps(summary))
    # Physical: 1 of 3 passed, far below the optimizer's best: an artefact of the few
    # that pass (actuopt.answers.sweep), so the designs stay ranked by the optimizer's heights ...
    assert read_sweep_folder(copy).ranking_column == "height_m"
    # ... but a passing design within 5% of the optimizer's best is the answer.
    best = table["height_m"].idxmax()
    table.loc[best, "checked_height_m"] = 0.97 * table.loc[best, "height_m"]
    table.to_csv(copy / "results.csv", index=False)
    assert read_sweep_folder(copy).ranking_column == "checked_height_m"


@pytest.mark.browser
@pytest.mark.slow
def test_a_landing_sweep_report_in_chromium(browser, tmp_path):
    """The landing section (task.landing = "check"): its figures shown, each design's
    landing line in its details, no error on the page."""
    config = load_config("mini-cheetah-2dof", overrides=[
        "task.intervals=24", 'solver.refine="none"', 'solver.starts=["extension"]'])
    result = run_sweep(config, [5.0, 9.0], [5.0, 9.0], workers=1)
    write_sweep(result, tmp_path, figures=True)
    page = Page(browser, tmp_path / "report.html")
    headings = page.section_headings()
    assert "Landing" in headings
    loaded = page.embedded_figures_loaded()
    assert len(loaded) == 4 and all(loaded)  # three figures and the animation
    assert page.page.inner_text("#detail-title").endswith("land its own jump")
    assert page.plots()["landing-pad"] > 0
    assert page.errors == []


def test_the_page_carries_each_designs_mujoco_replay(sweep_landing_1d):
    """The third replay on the page beside the check's two: the table's MuJoCo heights and
    errors are results.csv's, and the hover text reads them."""
    folder, result = sweep_landing_1d
    text = (folder / "report.html").read_text()
    table = json.loads(re.search(r'id="report-data">(.*?)</script>', text, re.S).group(1))["table"]
    rows = pd.read_csv(folder / "results.csv")
    ok = rows["mujoco_status"] == "ok"
    assert ok.sum() >= 2  # the physical leg's solved designs are replayed
    for column in ("mujoco_height_m", "mujoco_error", "mujoco_peak_foot_force_n"):
        page = np.array([np.nan if v is None else v for v in table[column]], float)
        # The page carries six significant digits (content._column).
        assert page[ok] == pytest.approx(rows[column][ok].to_numpy(), rel=5e-6)
    assert (rows["mujoco_height_m"][ok] > 0).all()
    assert "mujocoText(i)" in text and "T.mujoco_height_m[i]" in text


@pytest.mark.browser
@pytest.mark.slow
def test_a_half_robot_sweep_report_in_chromium(browser, tmp_path):
    """The free body's section (leg.base = "planar", the sagittal half-robot): the body's
    snapshots, its feet's cones and the animation shown; the design's own plots hold both
    legs' joints, each in its pair of motors' box, and animate the body and both legs."""
    from actuopt.ocp.planar.task import PlanarTask

    config = load_config("mini-cheetah-sagittal", overrides=['solver.starts=["countermovement"]'])
    result = run_sweep(config, [5.0], [5.0], workers=1)
    write_sweep(result, tmp_path, figures=True)
    page = Page(browser, tmp_path / "report.html")
    assert "The free body" in page.section_headings()
    loaded = page.embedded_figures_loaded()
    assert len(loaded) == 3 and all(loaded)  # two figures and the animation
    _check_plots_and_animation(page, {
        f"torque-speed-{joint}" for joint in ("hip", "knee", "front_hip", "front_knee")})
    titles, tops = page.page.evaluate("""() => ['hip', 'front_knee'].map(j =>
        document.getElementById(`torque-speed-${j}`).layout).reduce(([t, y], l) =>
        [[...t, l.title.text], [...y, l.yaxis.range[1]]], [[], []])""")
    assert titles == ["hind hip, gear 5", "front knee, gear 5"]
    box = 2 * PlanarTask(config).motor.joint_side(5.0)["max_torque"]
    assert tops == pytest.approx([1.15 * box] * 2, rel=1e-6)
    names = page.page.evaluate(
        "() => document.getElementById('series-torques').data.map(t => t.name)")
    assert names == ["hind hip", "hind knee", "front hip", "front knee"]
    # The animation: the ground, the body's closed box, and each leg's hip, knee and foot.
    drawn = page.page.evaluate("() => document.getElementById('animation').data"
                               ".map(t => [t.name, t.x.length])")
    assert drawn == [["ground", 2], ["body", 5], ["hind leg", 3], ["front leg", 3]]
    assert page.errors == []
