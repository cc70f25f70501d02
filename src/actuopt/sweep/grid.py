"""The grid of a sweep: ranges of gear ratios, and the batches its rows are split into."""

from __future__ import annotations

import math
import re

import numpy as np

from actuopt.errors import ConfigError

# A batch (one task) is this many designs or more, in whole hip rows: seconds of work.
# The split depends on the grid only, so that results do not depend on the back end
# or on the number of workers, and a resumed sweep solves the same batches again.
BATCH_DESIGNS = 8
MAX_RANGE_VALUES = 100_000  # per range: a typo, not a sweep, beyond this
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"


def parse_range(text: str, what: str = "range") -> np.ndarray:
    """``START:STOP:STEP`` (STOP included) or a single value, as gear ratios."""
    text = str(text).strip()
    if re.fullmatch(_NUMBER, text):
        values = np.array([float(text)])
        if not np.isfinite(values[0]):
            raise ConfigError(f"{what} {text!r}: not a finite number")
    else:
        match = re.fullmatch(rf"({_NUMBER}):({_NUMBER}):({_NUMBER})", text)
        if not match:
            raise ConfigError(f"malformed {what} {text!r}: expected START:STOP:STEP or a number")
        start, stop, step = (float(g) for g in match.groups())
        if not all(map(math.isfinite, (start, stop, step))):
            raise ConfigError(f"{what} {text!r}: START, STOP and STEP must be finite numbers")
        if step <= 0:
            raise ConfigError(f"{what} {text!r}: STEP must be positive")
        if stop < start:
            raise ConfigError(f"{what} {text!r}: STOP is below START")
        steps = (stop - start) / step
        if not steps < MAX_RANGE_VALUES:  # also an infinite count (a tiny STEP)
            raise ConfigError(f"{what} {text!r}: more than {MAX_RANGE_VALUES} values")
        count = int(math.floor(steps + 1e-9)) + 1
        values = np.round(start + step * np.arange(count), 10)
    if np.any(values <= 0):
        raise ConfigError(f"{what} {text!r}: gear ratios must be positive")
    return values


def check_ratios(values, joint: str):
    for value in values:
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{joint} gear ratio must be positive, got {value}")


def grid_values(dof: int, hips, knees) -> tuple[np.ndarray, list]:
    """The grid's hip ratios and knee ratios (``[None]`` for a 1DoF leg), checked."""
    hips = np.atleast_1d(np.asarray(hips, float))
    if dof == 2 and knees is None:
        raise ConfigError("a 2DoF sweep needs a knee range")
    if dof == 1 and knees is not None:
        raise ConfigError("a 1DoF leg has no knee gear ratio")
    knee_values = [None] if dof == 1 else list(np.atleast_1d(np.asarray(knees, float)))
    check_ratios(hips, "hip")
    if dof == 2:
        check_ratios(knee_values, "knee")
    return hips, knee_values


def grid_batches(n_hip: int, n_knee: int, batch_designs: int = BATCH_DESIGNS) -> list[np.ndarray]:
    """Contiguous blocks of hip rows, each at least ``batch_designs`` designs (but the last)."""
    rows = max(1, math.ceil(batch_designs / n_knee))
    return [np.arange(start, min(start + rows, n_hip)) for start in range(0, n_hip, rows)]


def batch_id(rows) -> str:
    return f"rows {int(rows[0])}-{int(rows[-1])}"


def neighbours(i: int, j: int, shape: tuple[int, int], direction: int):
    """Grid neighbours solved before (i, j) in a pass going ``direction`` (+1 or -1)."""
    for di, dj in ((0, -direction), (-direction, 0)):
        a, b = i + di, j + dj
        if 0 <= a < shape[0] and 0 <= b < shape[1]:
            yield a, b
