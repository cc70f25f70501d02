"""What several test files share: tiny configurations, and the command line run in a
subprocess or in this process."""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import actuopt
from actuopt.config import load_config

# The source the tests import: a subprocess of the CLI runs the same code.
SOURCE_DIR = Path(actuopt.__file__).resolve().parent.parent

# A coarse mesh of the paper's 1DoF leg: a design solves in a fraction of a second.
TINY_INTERVALS = "task.intervals=20"
TINY_SEED_1DOF = load_config("seed-1dof", overrides=[TINY_INTERVALS])
# The same as command-line arguments of a sweep.
TINY_SWEEP = ["sweep", "--preset", "seed-1dof", "--set", TINY_INTERVALS]

# The command line, run as a module of the interpreter that runs the tests.
ACTUOPT = [sys.executable, "-m", "actuopt.cli"]


def cli_env() -> dict:
    """The environment of a CLI subprocess: the tests' own source first on its path, and
    no display for matplotlib."""
    path = os.pathsep.join([str(SOURCE_DIR), *filter(None, [os.environ.get("PYTHONPATH")])])
    return {**os.environ, "PYTHONPATH": path, "MPLBACKEND": "Agg"}


def actuopt_cli(*args, **kwargs) -> subprocess.CompletedProcess:
    """``actuopt ARGS`` in a subprocess, its output captured as text."""
    return subprocess.run(ACTUOPT + [str(a) for a in args], capture_output=True, text=True,
                          env=cli_env(), **kwargs)


def actuopt_in_process(capsys, *args, cwd=None) -> tuple[int, str, str]:
    """``actuopt ARGS`` through ``actuopt.cli.main`` in this process (in folder ``cwd``):
    (exit status, stdout, stderr)."""
    from actuopt.cli import main

    capsys.readouterr()  # what the test printed before is not the command's
    with contextlib.chdir(cwd or os.getcwd()), pytest.raises(SystemExit) as exit_:
        main([str(a) for a in args])
    out, err = capsys.readouterr()
    code = exit_.value.code
    return (0 if code is None else code), out, err


def assert_one_line_exit_2(returncode: int, stderr: str, message: str):
    """Bad input: exit status 2, and one line on stderr that says ``message``."""
    assert returncode == 2, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], stderr
    assert "Traceback" not in stderr


def log_events(path: Path) -> list[dict]:
    """The events of a JSON-lines log (``--log``)."""
    return [json.loads(line) for line in Path(path).read_text().splitlines()]


def table_without_times(folder: Path):
    """A sweep folder's ``results.csv`` without its solve times (which vary run to run)."""
    import pandas as pd

    return pd.read_csv(Path(folder) / "results.csv").drop(columns=["solve_time_s"])


def stored_count(folder: Path) -> int:
    """How many designs a sweep folder's store holds (0 before it exists)."""
    import sqlite3

    from actuopt.engine.store import STORE_NAME

    try:
        with sqlite3.connect(f"file:{Path(folder) / STORE_NAME}?mode=ro", uri=True) as db:
            return db.execute("SELECT COUNT(*) FROM designs").fetchone()[0]
    except sqlite3.OperationalError:  # not created yet
        return 0


def free_port() -> int:
    """A TCP port on loopback that nothing listens on (now)."""
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class Page:
    """A report opened in the browser, with every console error and page error kept."""

    def __init__(self, browser, path: Path):
        self.page = browser.new_page(viewport={"width": 1300, "height": 900})
        self.errors = []
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(path.resolve().as_uri())
        self.page.wait_for_selector("body[data-ready=true]", timeout=30_000)

    def plots(self) -> dict[str, int]:
        """Every plot div: how many data points its traces hold."""
        return self.page.evaluate("""() => Object.fromEntries([...document.querySelectorAll('.plot')]
            .map(d => [d.id, (d.data || []).reduce((n, t) => n + (t.x ? t.x.length : 0)
                + (t.z ? t.z.length : 0), 0)]))""")

    def click_design(self, plot_id: str, x: float, y: float):
        """A real mouse click at the data point (x, y) of a 2D plotly plot."""
        self.page.locator(f"#{plot_id}").scroll_into_view_if_needed()
        where = self.page.evaluate("""([id, x, y]) => {
            const div = document.getElementById(id), layout = div._fullLayout;
            const box = div.querySelector('.nsewdrag').getBoundingClientRect();
            return [box.left + layout.xaxis.l2p(x), box.top + layout.yaxis.l2p(y)];
        }""", [plot_id, x, y])
        self.page.mouse.click(*where)

    def torque_speed_title(self) -> str:
        return self.page.evaluate(
            "() => document.getElementById('torque-speed-hip').layout.title.text")

    def path_speeds(self) -> list:
        return self.page.evaluate("() => document.getElementById('torque-speed-hip').data.at(-1).x")

    def section_headings(self) -> list[str]:
        return self.page.eval_on_selector_all("section h2", "hs => hs.map(h => h.textContent)")

    def embedded_figures_loaded(self) -> list[bool]:
        """Per embedded figure of a section (landing, free body): whether it has loaded."""
        return self.page.eval_on_selector_all(
            "img.embedded-figure", "images => images.map(i => i.complete && i.naturalWidth > 100)")


def grid_region(config, hips, knees=None):
    """The best design of a 0.5-step grid and the bounding box of its designs within 1%."""
    from actuopt.sweep import run_sweep

    table = run_sweep(config, hips, knees, workers=2).table
    solved = table[table["success"]]
    best = solved["height_m"].max()
    near = solved[solved["height_m"] >= 0.99 * best]
    return best, near


# The planar base's tests: every start; the landing is not under test. The preset's 40
# intervals: on 24 the held frictionless monoped at (5, 5) found a plan its replay did
# not reproduce.
COARSE = ['task.landing="none"', 'solver.starts=["extension", "countermovement"]']


def planar(*overrides, preset="mini-cheetah-planar"):
    """A planar configuration with :data:`COARSE` and ``overrides``."""
    from actuopt import load_config

    return load_config(preset, overrides=[*COARSE, *overrides])
