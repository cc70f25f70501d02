"""The sweep engine: store and resume, back ends, failures and timeouts, progress (the
Dask back end: test_dask.py)."""

import contextlib
import fcntl
import json
import math
import os
import pty
import signal
import sqlite3
import struct
import subprocess
import termios
import threading
import time

import numpy as np
import pandas as pd
import psutil
import pytest

from actuopt.studies.paper import SweepSpec

from actuopt.config import load_config
from actuopt.errors import ActuoptError
from actuopt.engine.backends import LocalBackend
from actuopt.engine.guard import DesignTimeout, deadline
from actuopt.problem.jump import JumpProblem, transcription_for
from actuopt.engine.progress import SweepMonitor, SweepObserver
from actuopt.result import SCHEMA_VERSION
from actuopt.engine.store import STORE_NAME, SweepStore
from actuopt.studies.paper import run_paper_study
from actuopt.sweep import run_sweep
from helpers import (ACTUOPT, TINY_SEED_1DOF, TINY_SWEEP, actuopt_cli, assert_one_line_exit_2,
                     cli_env, free_port, log_events, stored_count, table_without_times)


# ---------------------------------------------------------------- store and resume

@pytest.mark.process
def test_sigkill_mid_run_resumes_to_the_uninterrupted_table(tmp_path):
    grid = ["--hip", "2:17.5:0.5", "--workers", "2", "--no-figures", "--quiet"]  # 32 designs
    killed, whole = tmp_path / "killed", tmp_path / "whole"
    proc = subprocess.Popen(ACTUOPT + TINY_SWEEP + grid + ["--out", str(killed)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True, env=cli_env())
    deadline = time.monotonic() + 60
    while stored_count(killed) == 0 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    workers = psutil.Process(proc.pid).children()
    proc.kill()  # the driver only: its workers must not outlive it
    proc.wait()
    _, alive = psutil.wait_procs(workers, timeout=5)
    with contextlib.suppress(ProcessLookupError):  # clean up whatever survived
        os.killpg(proc.pid, signal.SIGKILL)
    assert len(workers) == 2 and not alive
    partial = stored_count(killed)
    assert 0 < partial < 32, "the sweep should be killed part-way"
    assert not (killed / "results.csv").exists()

    log = tmp_path / "resume.jsonl"
    resumed = actuopt_cli(*TINY_SWEEP, *grid, "--out", str(killed), "--log", str(log))
    assert resumed.returncode == 0, resumed.stderr
    events = log_events(log)
    assert events[0]["event"] == "resume" and events[0]["stored"] == partial
    assert sum(e["event"] == "design" for e in events) == 32 - partial  # none solved twice
    assert actuopt_cli(*TINY_SWEEP, *grid, "--out", str(whole)).returncode == 0

    table = table_without_times(killed)
    assert len(table) == 32 and table["hip_ratio"].is_unique
    assert stored_count(killed) == 32
    pd.testing.assert_frame_equal(table, table_without_times(whole))


@pytest.mark.process
def test_other_configuration_is_refused_unless_forced(tmp_path):
    out = tmp_path / "sweep"
    args = ["--hip", "8:9:1", "--no-figures", "--out", str(out), "--workers", "1"]
    assert actuopt_cli(*TINY_SWEEP, *args).returncode == 0
    before = (out / "results.csv").read_text()

    other = actuopt_cli(*TINY_SWEEP, "--set", "leg.body_mass=0.5", *args)
    assert other.returncode == 2
    assert other.stderr.strip().splitlines() == [
        f"actuopt: error: {out} holds a sweep of a different configuration "
        f"(fingerprint {TINY_SEED_1DOF.fingerprint()}); use --force to start afresh"]
    assert (out / "results.csv").read_text() == before

    forced = actuopt_cli(*TINY_SWEEP, "--set", "leg.body_mass=0.5", *args, "--force")
    assert forced.returncode == 0, forced.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["config"]["leg"]["body_mass"] == 0.5
    assert stored_count(out) == 2


def test_the_lattice_stride_counts_in_the_fingerprint_only_for_a_lattice():
    def fingerprint(*overrides):
        return load_config("mini-cheetah-1dof", overrides=list(overrides)).fingerprint()

    assert fingerprint("solver.lattice_stride=3") == fingerprint()  # every_design: no effect
    lattice = 'solver.multistart="lattice"'
    assert fingerprint(lattice, "solver.lattice_stride=3") != fingerprint(lattice)
    assert fingerprint(lattice) != fingerprint()


def test_a_damaged_store_is_refused_unless_forced(tmp_path):
    (tmp_path / STORE_NAME).write_bytes(b"not a database" * 100)
    with pytest.raises(ActuoptError, match="is not a sweep store .*use --force"):
        SweepStore.open_for(tmp_path, TINY_SEED_1DOF)
    store = SweepStore.open_for(tmp_path, TINY_SEED_1DOF, force=True)
    assert store.count() == 0 and store.meta()["fingerprint"] == TINY_SEED_1DOF.fingerprint()
    store.close()


def test_a_store_of_another_result_schema_is_refused_unless_forced(run_cli, tmp_path):
    """A store written before the result's redesign holds pickles of another class: it is
    refused in one line that names --force (which starts afresh)."""
    args = [*TINY_SWEEP, "--hip", "8", "--no-figures", "--quiet", "--workers", "1",
            "--out", tmp_path]
    SweepStore.open_for(tmp_path, TINY_SEED_1DOF).close()
    with sqlite3.connect(tmp_path / STORE_NAME) as db:  # as the first schema left it
        db.execute("DELETE FROM meta WHERE key = 'schema'")
    status, _, stderr = run_cli(*args)
    assert_one_line_exit_2(status, stderr, f"holds a sweep stored by another version of "
                           f"actuopt (result schema 1, this one writes {SCHEMA_VERSION}); "
                           "use --force to start afresh")
    assert not (tmp_path / "results.csv").exists()
    store = SweepStore.open_for(tmp_path, TINY_SEED_1DOF, force=True)  # what --force does
    assert store.meta()["schema"] == str(SCHEMA_VERSION) and store.count() == 0
    store.close()


@pytest.mark.process
def test_a_folder_that_is_not_a_sweep_is_refused(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    proc = actuopt_cli(*TINY_SWEEP, "--hip", "8", "--out", str(tmp_path))
    assert proc.returncode == 2
    assert "holds no sweep store; use --force" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_a_larger_grid_extends_the_store(tmp_path):
    store = SweepStore.open_for(tmp_path, TINY_SEED_1DOF)
    first = run_sweep(TINY_SEED_1DOF, [8.0, 9.0], workers=1, store=store)
    calls = []
    original = JumpProblem.assess

    def counted(self, hip, knee, runs, **options):
        calls.append(hip)
        return original(self, hip, knee, runs, **options)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(JumpProblem, "assess", counted)
        second = run_sweep(TINY_SEED_1DOF, [8.0, 9.0, 10.0], workers=1, store=store)
    assert store.count() == 3
    store.close()
    # The batch is solved again for continuation, but the stored designs keep their rows.
    assert 10.0 in calls
    with sqlite3.connect(tmp_path / STORE_NAME) as db:
        batches = dict(db.execute("SELECT hip, batch FROM designs"))
    assert batches == {8.0: "rows 0-1", 9.0: "rows 0-1", 10.0: "rows 0-2"}
    assert list(second.table["height_m"][:2]) == list(first.table["height_m"])


def test_paper_study_resumes_its_sweeps(tmp_path):
    studies = [SweepSpec("tiny", "seed-1dof", ("task.intervals=20",), "8:9:1", None)]
    log = tmp_path / "run.jsonl"
    for _ in range(2):
        monitor = SweepMonitor(bar=False, log=log)
        run_paper_study(tmp_path / "run", figures=False, studies=studies, workers=1,
                          observer=monitor)
        monitor.close()
    events = [(e["event"], e.get("sweep")) for e in log_events(log)]
    assert events == [("start", "tiny"), ("design", None), ("design", None),
                      ("finish", "tiny"), ("resume", "tiny"), ("finish", "tiny")]
    assert (tmp_path / "run" / "tiny" / "results.csv").exists()
    assert (tmp_path / "run" / "summary.txt").exists()


# ---------------------------------------------------------------- back ends

@pytest.mark.process
def test_killed_worker_process_is_retried(tmp_path):
    hips = np.arange(4.0, 14.0, 0.5)  # 20 designs, 3 batches
    retries = []

    class KillOnce(SweepObserver):
        """Kills a busy pool worker when the first design reports; records retries."""
        killed = False

        def design(self, batch, success):
            if not self.killed:
                workers = [p for p in psutil.Process().children()
                           if "resource_tracker" not in " ".join(p.cmdline())]
                workers[0].kill()
                self.killed = True

        def retry(self, batch, reason):
            retries.append((batch, reason))

    store = SweepStore.open_for(tmp_path, TINY_SEED_1DOF)
    sweep = run_sweep(TINY_SEED_1DOF, hips, backend=LocalBackend(2), store=store,
                      observer=KillOnce())
    assert retries and all(reason == "worker process died" for _, reason in retries)
    assert store.count() == len(hips)
    store.close()
    alone = run_sweep(TINY_SEED_1DOF, hips, workers=1)
    assert sweep.table["success"].all()
    assert list(sweep.table["height_m"]) == list(alone.table["height_m"])


@pytest.mark.process
def test_a_batch_that_kills_its_worker_fails_alone(tmp_path, monkeypatch):
    hips = np.arange(4.0, 14.0, 0.5)  # 20 designs: rows 0-7, 8-15, 16-19
    assess = JumpProblem.assess

    def crash_at_9_5(self, hip, knee, runs, **options):
        if hip == 9.5:  # in rows 8-15; the forked workers inherit the patch
            os._exit(3)
        return assess(self, hip, knee, runs, **options)

    monkeypatch.setattr(JumpProblem, "assess", crash_at_9_5)
    store = SweepStore.open_for(tmp_path, TINY_SEED_1DOF)
    table = run_sweep(TINY_SEED_1DOF, hips, backend=LocalBackend(2, retries=1), store=store).table
    crashed = table["hip_ratio"].between(8.0, 11.5)
    assert (table[crashed]["status"] == "failed: worker process died (2 attempts)").all()
    assert table[~crashed]["success"].all(), "the batches beside it should not be charged"
    # Lost to its worker, not failed by its own solve: not stored, tried again on resume.
    assert store.count() == len(hips) - crashed.sum()
    store.close()


@pytest.mark.parametrize("args, message", [
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"],
     "give --workers or --scheduler, not both"),
    (["--timeout", "0"], "Invalid value for '--timeout'"),
    (["--workers", "0"], "Invalid value for '--workers'"),
    (["--log", "/nonexistent/dir/log.jsonl"], "cannot open the log file"),
])
def test_bad_engine_options_are_one_line_and_exit_2(run_cli, tmp_path, args, message):
    out = tmp_path / "out"
    status, _, stderr = run_cli(*TINY_SWEEP, "--hip", "8", "--out", str(out), *args)
    assert_one_line_exit_2(status, stderr, message)
    assert not out.exists()


@pytest.mark.process
@pytest.mark.parametrize("address, message", [
    ("tcp://127.0.0.1:{port}", "cannot reach the Dask scheduler at"),
    ("nonsense://nowhere", "malformed Dask scheduler address"),
    ("127.0.0.1", "missing port number"),
])
def test_bad_scheduler_is_one_line_and_exit_2(tmp_path, address, message):
    out = tmp_path / "out"
    proc = actuopt_cli(*TINY_SWEEP, "--hip", "8", "--out", str(out), "--scheduler",
                       address.format(port=free_port()))
    assert_one_line_exit_2(proc.returncode, proc.stderr, message)
    assert not out.exists()


# ---------------------------------------------------------------- failures

def test_raising_hanging_and_non_finite_designs_fail_with_their_reason(monkeypatch):
    assess = JumpProblem.assess

    def broken_assess(self, hip, knee, runs, **options):
        if hip == 6.0:
            raise RuntimeError("injected failure\nsecond line")
        if hip == 8.0:
            time.sleep(30)
        result = assess(self, hip, knee, runs, **options)
        if hip == 10.0:
            result.height_m = math.inf
        return result

    monkeypatch.setattr(JumpProblem, "assess", broken_assess)
    started = time.monotonic()
    table = run_sweep(TINY_SEED_1DOF, [4.0, 6.0, 8.0, 10.0, 12.0], workers=1, timeout=1.0).table
    assert time.monotonic() - started < 20, "the hanging design should be cut short"
    status = dict(zip(table["hip_ratio"], table["status"]))
    assert status[6.0] == "failed: RuntimeError: injected failure"
    assert status[8.0] == "failed: timeout after 1s"
    assert status[10.0] == "failed: non-finite height_m"
    failed = table[table["hip_ratio"].isin([6.0, 8.0, 10.0])]
    assert (~failed["success"]).all() and (failed["flags"] == "failed").all()
    assert failed["height_m"].isna().all()
    assert table[table["hip_ratio"].isin([4.0, 12.0])]["success"].all()


def test_deadline_leaves_no_alarm_behind():
    handler = signal.getsignal(signal.SIGALRM)
    with pytest.raises(DesignTimeout, match="timeout after 0.05s"):
        with deadline(0.05):
            time.sleep(5)
    time.sleep(0.2)  # a repeating alarm left armed would interrupt this
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) is handler
    with deadline(5):
        pass


def test_deadline_in_a_thread_fails_an_overrunning_body_when_it_ends():
    outcome = []

    def body():
        try:
            with deadline(0.05):
                time.sleep(0.2)
        except DesignTimeout as exc:
            outcome.append(str(exc))

    thread = threading.Thread(target=body)
    thread.start()
    thread.join()
    assert outcome == ["timeout after 0.05s"]


@pytest.mark.slow  # two solves of seconds each, by design
def test_timeout_stops_a_running_ipopt_solve():
    # A 2DoF design on a fine mesh from two cold starts: seconds of Ipopt, against the
    # sweep's own overhead of a few tens of milliseconds.
    # The landing and the MuJoCo replay come after the solve: not under test.
    config = load_config("mini-cheetah-2dof", overrides=['solver.refine="none"',
                                                         "task.intervals=120",
                                                         'task.landing="none"',
                                                         "simulator.replay=false"])
    transcription_for(config)  # builds the solver: not interruptible
    started = time.monotonic()
    untimed = run_sweep(config, [9.0], [9.0], workers=1).table
    solving = time.monotonic() - started
    started = time.monotonic()
    timed = run_sweep(config, [9.0], [9.0], workers=1, timeout=0.2).table
    assert untimed["success"].all()
    assert solving > 1.0, "the solve is too short to show an interruption"
    assert list(timed["status"]) == ["failed: timeout after 0.2s"]
    assert time.monotonic() - started < solving / 3


# ---------------------------------------------------------------- progress and log

@pytest.mark.process
def test_log_is_json_lines_and_no_bar_without_a_terminal(tmp_path):
    log = tmp_path / "events.jsonl"
    proc = actuopt_cli(*TINY_SWEEP, "--hip", "8:9:1", "--out", tmp_path / "out", "--no-figures",
                       "--workers", "1", "--log", log)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    events = log_events(log)
    assert [e["event"] for e in events] == ["start", "design", "design", "finish"]
    design = events[1]
    assert design["hip"] == 8.0 and design["knee"] is None and design["success"] is True
    for key in ("height_m", "status", "solve_time_s", "worker", "batch", "time"):
        assert key in design


def _stderr_on_a_terminal(*args) -> str:
    parent, child = pty.openpty()
    fcntl.ioctl(child, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    proc = subprocess.Popen(ACTUOPT + list(args), stdout=subprocess.DEVNULL, stderr=child,
                            env=cli_env())
    os.close(child)
    chunks = []
    while True:
        try:
            chunk = os.read(parent, 4096)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        chunks.append(chunk)
    proc.wait()
    os.close(parent)
    return b"".join(chunks).decode(errors="replace")


@pytest.mark.process
def test_progress_bar_on_a_terminal_unless_quiet(tmp_path):
    args = [*TINY_SWEEP, "--hip", "8:9:1", "--no-figures", "--workers", "1"]
    shown = _stderr_on_a_terminal(*args, "--out", str(tmp_path / "a"))
    assert "2/2" in shown and "design/s" in shown and "failed=0" in shown
    assert _stderr_on_a_terminal(*args, "--out", str(tmp_path / "b"), "--quiet") == ""
