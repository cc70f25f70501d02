"""Every design's time series in a compact file, ``DIR/series.npz``, for the report.

Each solved design's stance is resampled to ``SAMPLES`` points spaced evenly in mesh
index (so a mesh graded toward takeoff stays finest there) and each series is
quantized to 12 bits (stored as int16) with its own scale: 0.05% of the series' peak,
finer than a plot shows, and small numbers that pack tightly, so that a 100 x 100 grid
fits the report's size budget. The report needs only this file, ``results.csv`` and
``summary.json``.

The series are the designs' own (their trajectories carry the leg's points), resampled:
nothing is recomputed. A sweep whose designs land (``Config.lands``) stores each design's touchdown too, as a
second, shorter block (``TOUCHDOWN_SAMPLES`` per series, so that a 100 x 100 grid that
lands still fits the budget): the pad simulation (its force and input-gear torques,
with each joint's peak kept as a sample) and the landing stance to rest (its leg points
for the animation and its input-gear torques). A design without a landing stance has
its ``landing_t`` all zero.

On the planar base the stance's series hold every driven joint (the half-robot's front
leg as ``front_hip``, ``front_knee``), and a third block holds each design's outline (the
body's corners and every leg's hip, knee and foot) at ``POSE_SAMPLES`` times evenly over
the stance and the flight (:mod:`actuopt.ocp.planar.poses`), for the report's animation.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from actuopt.config.planar import driven_legs
from actuopt.result import design_key

SAMPLES = 48
TOUCHDOWN_SAMPLES = 24
POSE_SAMPLES = 48
FILE_NAME = "series.npz"
_FULL_SCALE = 2047  # 12 bits
POINT_ROWS = ("hip_y", "knee_x", "knee_y", "foot_x")


def series_joints(config) -> tuple[str, ...]:
    """The joints whose stance series are stored: the leg's hip (and knee), and on the
    half-robot the front leg's as ``front_hip`` (and ``front_knee``)."""
    return tuple(("front_" if leg == "front" else "") + joint
                 for leg in driven_legs(config) for joint in _joints(config.leg.dof))


def series_rows(joints: tuple[str, ...]) -> tuple[str, ...]:
    """Names of the stored series of ``joints`` (:func:`series_joints`); leg points are
    hip, knee and foot in the leg's plane (the first leg's, on the planar base)."""
    per_joint = tuple(f"{kind}_{joint}" for kind in ("angle", "speed", "torque")
                      for joint in joints)
    return ("t",) + per_joint + ("ground_force",) + POINT_ROWS


def pose_rows(points: int) -> tuple[str, ...]:
    """Names of the planar outline's series: ``pose_t`` (time from the start), then
    ``pose_x{k}`` and ``pose_z{k}`` for each of its ``points``."""
    return (("pose_t",) + tuple(f"pose_x{k}" for k in range(points))
            + tuple(f"pose_z{k}" for k in range(points)))


def touchdown_rows(dof: int) -> tuple[str, ...]:
    """Names of the touchdown's series: ``pad_*`` (time from touchdown, pad force,
    input-gear torque per joint) and ``landing_*`` (the landing stance's time, its
    input-gear torque per joint and its leg points)."""
    joints = _joints(dof)
    return (("pad_t", "pad_force") + tuple(f"pad_input_torque_{j}" for j in joints)
            + ("landing_t",) + tuple(f"landing_input_torque_{j}" for j in joints)
            + tuple(f"landing_{name}" for name in POINT_ROWS))


def _joints(dof: int) -> tuple[str, ...]:
    return ("hip",) if dof == 1 else ("hip", "knee")


@dataclass
class DesignSeries:
    """Quantized series of a sweep's designs, in the order of ``results.csv``."""

    rows: tuple[str, ...]
    hip_ratio: np.ndarray  # (designs,)
    knee_ratio: np.ndarray  # (designs,), NaN for 1DoF
    solved: np.ndarray  # (designs,) bool: unsolved designs have no series
    scales: np.ndarray  # (designs, rows) float32: value = code * scale
    codes: np.ndarray  # (designs, rows, samples) int16
    touchdown: "DesignSeries | None" = None  # the same designs' touchdown, where they land
    poses: "DesignSeries | None" = None  # their outlines, on the planar base

    def values(self, index: int) -> dict[str, np.ndarray]:
        """One design's series (and its touchdown's and outline's), decoded."""
        decoded = self.codes[index].astype(float) * self.scales[index][:, None]
        values = dict(zip(self.rows, decoded))
        for block in (self.touchdown, self.poses):
            if block is not None:
                values.update(block.values(index))
        return values


def quantize(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows of ``values`` (rows, samples) -> (scales, int16 codes), each row to full scale."""
    peak = np.max(np.abs(values), axis=-1)
    scales = np.where(peak > 0, peak / _FULL_SCALE, 1.0).astype(np.float32)
    codes = np.round(values / scales[..., None]).clip(-_FULL_SCALE, _FULL_SCALE)
    return scales, codes.astype(np.int16)


def sample_positions(nodes: int, samples: int) -> np.ndarray:
    """Mesh-index positions of the samples: even, and on every node when there are fewer.

    On a short mesh each node moves the sample nearest to it onto itself, so that no
    node value (a torque peak, the takeoff) is lost between samples.
    """
    where = np.linspace(0, nodes - 1, samples)
    if nodes <= samples:
        where[np.abs(where[:, None] - np.arange(nodes)).argmin(axis=0)] = np.arange(nodes)
    return where


def _resample(row: np.ndarray, samples: int) -> np.ndarray:
    return np.interp(sample_positions(len(row), samples), np.arange(len(row)), row)


def _resample_keeping(rows: np.ndarray, keep, samples: int) -> np.ndarray:
    """``rows`` (rows, nodes) at ``samples`` even positions, the sample nearest to each
    index of ``keep`` (a peak the report must show as it is) moved onto it. The first and
    last samples stay on the first and last nodes (the touchdown and the end)."""
    where = sample_positions(rows.shape[1], samples)
    taken = np.zeros(samples, bool)
    taken[[0, -1]] = True
    for index in sorted(set(keep)):
        if index in where:
            continue
        free = np.where(taken, np.inf, np.abs(where - index))
        if np.isfinite(free).any():
            nearest = free.argmin()
            where[nearest], taken[nearest] = index, True
    where.sort()
    return np.vstack([np.interp(where, np.arange(rows.shape[1]), row) for row in rows])


def design_touchdown_rows(result, dof: int, samples: int = TOUCHDOWN_SAMPLES) -> np.ndarray:
    """One design's touchdown as an array (rows, samples), in ``touchdown_rows`` order:
    zeros where the design has no pad simulation or landing stance."""
    count = (2 + dof) + (1 + dof) + len(POINT_ROWS)
    rows = np.zeros((count, samples))
    series = result.landing.series or {}
    if "pad_t" in series:
        torque = np.atleast_2d(series["pad_input_torque"])
        pad = np.vstack([series["pad_t"], series["pad_force"], torque])
        peaks = [int(np.argmax(np.abs(row))) for row in torque] + [int(np.argmax(pad[1]))]
        rows[: 2 + dof] = _resample_keeping(pad, peaks, samples)
    if "stance_t" in series:
        torque = np.atleast_2d(series["stance_input_torque"])
        peaks = [int(np.argmax(np.abs(row))) for row in torque]
        rows[2 + dof:] = _resample_keeping(np.vstack([series["stance_t"], torque,
                                                      series["stance_points"]]), peaks, samples)
    return rows


def design_rows(result, joints: int, samples: int = SAMPLES) -> np.ndarray:
    """One solved design's series as an array (rows, samples), in ``series_rows`` order
    (of its first ``joints`` joints)."""
    series = result.trajectory
    t = _resample(np.asarray(series.t, float), samples)
    per_joint = [np.atleast_2d(getattr(series, key))[j] for key in ("angles", "joint_speed", "torque")
                 for j in range(joints)]
    force = np.interp(t, series.ground_force_t, series.ground_force)
    points = [series.hip_height, series.knee_x, series.knee_height, series.foot_x]
    return np.vstack([t] + [_resample(row, samples) for row in per_joint] + [force]
                     + [_resample(np.asarray(row, float), samples) for row in points])


def design_pose_rows(result, config, samples: int = POSE_SAMPLES) -> np.ndarray:
    """One planar design's outline as an array (rows, samples), in ``pose_rows`` order:
    at ``samples`` times evenly from the start to the touchdown."""
    from actuopt.ocp.planar.poses import jump_poses

    times, outlines = jump_poses(result, config, lambda end: np.linspace(0.0, end, samples))
    poses = np.stack(outlines)  # (samples, 2, points)
    return np.vstack([times, poses[:, 0].T, poses[:, 1].T])


def sweep_series(sweep, samples: int = SAMPLES) -> DesignSeries:
    """The compact series of every design of a :class:`~actuopt.sweep.SweepResult`
    (with their touchdown where the designs land, and their outlines on the planar base)."""
    config = sweep.config
    dof, joints = config.leg.dof, series_joints(config)
    table = sweep.table
    by_ratios = {design_key(r.hip_ratio, r.knee_ratio): r for r in sweep.results.values()}
    designs = [by_ratios.get(design_key(hip, knee))
               for hip, knee in zip(table["hip_ratio"], table["knee_ratio"])]
    solved = np.array([r is not None and r.success for r in designs], bool)
    hips, knees = table["hip_ratio"].to_numpy(float), table["knee_ratio"].to_numpy(float)

    def block(rows, samples, rows_of):
        scales = np.ones((len(designs), len(rows)), np.float32)
        codes = np.zeros((len(designs), len(rows), samples), np.int16)
        for i in np.flatnonzero(solved):
            scales[i], codes[i] = quantize(rows_of(designs[i]))
        return DesignSeries(rows, hips, knees, solved, scales, codes)

    series = block(series_rows(joints), samples,
                   lambda r: design_rows(r, len(joints), samples))
    if config.lands:
        series.touchdown = block(touchdown_rows(dof), TOUCHDOWN_SAMPLES,
                                 lambda r: design_touchdown_rows(r, dof))
    if config.leg.base == "planar":
        points = 4 + 3 * len(driven_legs(config))  # the body's corners, each leg's 3
        series.poses = block(pose_rows(points), POSE_SAMPLES,
                             lambda r: design_pose_rows(r, config))
    return series


def _arrays(series: DesignSeries, prefix: str = "") -> dict:
    return {f"{prefix}rows": np.array(series.rows), f"{prefix}scales": series.scales,
            f"{prefix}codes": series.codes}


BLOCKS = ("touchdown", "poses")  # the further blocks, each stored under its prefix


def write_series(series: DesignSeries, folder: Path):
    further = {key: value for name in BLOCKS if getattr(series, name) is not None
               for key, value in _arrays(getattr(series, name), f"{name}_").items()}
    np.savez_compressed(Path(folder) / FILE_NAME, hip_ratio=series.hip_ratio,
                        knee_ratio=series.knee_ratio, solved=series.solved,
                        **_arrays(series), **further)


def read_series(folder: Path) -> DesignSeries | None:
    """The folder's series, or None for a folder written before series were stored."""
    path = Path(folder) / FILE_NAME
    if not path.exists():
        return None
    with np.load(path) as data:
        def block(prefix=""):
            return DesignSeries(tuple(str(r) for r in data[f"{prefix}rows"]), data["hip_ratio"],
                                data["knee_ratio"], data["solved"], data[f"{prefix}scales"],
                                data[f"{prefix}codes"])

        series = block()
        for name in BLOCKS:
            if f"{name}_rows" in data:
                setattr(series, name, block(f"{name}_"))
    return series


def series_index(series: DesignSeries, hips, knees) -> list[int | None]:
    """For each table row (hip, knee), its index in ``series`` (None if it has none)."""
    where = {design_key(h, k): i for i, (h, k) in enumerate(zip(series.hip_ratio, series.knee_ratio))}
    return [where.get(design_key(h, k)) for h, k in zip(hips, knees)]
