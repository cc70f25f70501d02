"""The declared result of one design, in parts: the answer, the solve, the check, the
sweep's diagnosis and the trajectory.

Every field is declared once, here, with its unit and meaning. ``results.csv``,
``summary.json``, ``solution.json``, the store and the report derive their columns
from these declarations (:func:`columns`, :meth:`JumpResult.row`), so a new field is
one line in one class. State lives in values: a failed design has ``success`` False
and its ``error``; a design that was never refined has ``refined`` False.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from actuopt.config import Config
    from actuopt.transcription import RawSolution

NAN = math.nan
SCHEMA_VERSION = 2  # of the stored results; a store of another version is refused


def declared(default: Any = NAN, unit: str = "", doc: str = "", *, column: bool = True,
             factory=None, names=None, report=False):
    """A declared field: its default, unit and meaning; ``column`` puts it in
    ``results.csv`` (and the summary's rows); ``names``, the enum of a set's values
    (written in declared order; a set without one is written sorted); ``report``, a
    column the report's page carries."""
    metadata = {"unit": unit, "doc": doc, "column": column, "names": names, "report": report}
    if factory is not None:
        return field(default_factory=factory, metadata=metadata)
    return field(default=default, metadata=metadata)


class Flag(enum.StrEnum):
    """What a design's solution shows (the order is the order written in ``flags``)."""

    DOUBLE_JUMP = "double_jump"  # the ground force falls to about zero and comes back
    FOOT_SLIP = "foot_slip"  # the foot travels sideways more than flags.foot_slip_m
    BANG_BANG = "bang_bang"  # most of the push rides the envelope's boundary
    MULTIMODAL = "multimodal"  # the starts' heights disagree by more than solver.disagreement
    NO_JUMP = "no_jump"  # far below its grid neighbours
    FAILED = "failed"  # no start converged, or the design raised or timed out


# Flags that mark a design as suspicious in the plots and the report.
WARNING_FLAGS = frozenset({Flag.NO_JUMP, Flag.DOUBLE_JUMP, Flag.MULTIMODAL})


class Artefact(enum.StrEnum):
    """Why a reported height may not be the continuous problem's answer."""

    LOCAL_OPTIMUM = "local_optimum"  # some start converged to a worse solution here
    DISCRETIZATION = "discretization"  # the check error is above solver.accuracy


def design_key(hip, knee) -> tuple[float, float | None]:
    """A design's gear ratios as a key (the one rounding of the package): a 1DoF design
    has knee None (results carry a NaN knee ratio)."""
    if knee is None or (isinstance(knee, float) and math.isnan(knee)):
        return round(float(hip), 10), None
    return round(float(hip), 10), round(float(knee), 10)


def flagged(flags_column, flags) -> "list[bool]":
    """Per ``results.csv`` row (its ``flags`` text), whether it has any of ``flags``."""
    wanted = frozenset(flags)
    return [bool(names_of(text, Flag) & wanted) for text in flags_column]


def names_text(values, kinds: type[enum.StrEnum]) -> str:
    """A set of named values as ``results.csv`` writes it: ``;``-joined, declared order."""
    return ";".join(kind.value for kind in kinds if kind in values)


def names_of(text: str | float | None, kinds: type[enum.StrEnum]) -> frozenset:
    """The set of named values a ``results.csv`` cell holds (empty cells: none)."""
    if not isinstance(text, str):
        return frozenset()
    return frozenset(kinds(name) for name in text.split(";") if name)


@dataclass
class Check:
    """The re-simulation of a solution (``simulate.resimulate``): open loop and tracked."""

    resim_height_m: float = declared(report=True, unit="m", doc="height of the open-loop replay")
    resim_error: float = declared(report=True, doc="relative error of the height against the open-loop replay")
    resim_min_ground_force_n: float = declared(
        unit="N", doc="smallest ground force of the open-loop replay")
    resim_ground_pull: float = declared(
        doc="how much the open-loop replay pulls on the ground: negative over positive impulse")
    resim_status: str = declared("", doc="how the open-loop replay ended ('ok' or why not)")
    tracked_height_m: float = declared(report=True, unit="m", doc="height of the tracked replay")
    tracked_error: float = declared(doc="relative error of the height against the tracked replay")
    feedback_energy: float = declared(report=True,
        doc="the tracked replay's feedback work over the planned torques' gross work")
    tracked_status: str = declared("", doc="how the tracked replay ended ('ok' or why not)")
    tracked_min_ground_force_n: float = declared(
        unit="N", doc="smallest ground force of the tracked replay (at the interval ends)")
    tracked_ground_pull: float = declared(
        doc="how much the tracked replay pulls on the ground: negative over positive impulse")
    feedback_envelope_excess: float = declared(
        doc="how far the tracked replay's torque leaves the envelope at worst, relative to the limit")
    torque_outside_envelope: float = declared(
        doc="the tracked replay's torque impulse beyond the envelope over its whole torque impulse")
    check_error: float = declared(report=True,
        doc="the smaller error of the replays that may pass (not pulling on the ground; "
            "held, the torque inside the envelope): what solver.accuracy bounds; empty if "
            "neither may")
    passed_by: str = declared("", report=True,
                              doc="the replay that passed: open_loop, tracked, or empty")
    check_note: str = declared("", doc="why neither replay passed, in words")

    @classmethod
    def from_resimulation(cls, out: dict) -> "Check":
        return cls(resim_height_m=out["resim_height"], resim_error=out["resim_error"],
                   resim_min_ground_force_n=out["resim_min_ground_force"],
                   resim_ground_pull=out["resim_ground_pull"],
                   resim_status=out["resim_status"], tracked_height_m=out["tracked_height"],
                   tracked_error=out["tracked_error"], feedback_energy=out["feedback_energy"],
                   tracked_status=out["tracked_status"],
                   tracked_min_ground_force_n=out["tracked_min_ground_force"],
                   tracked_ground_pull=out["tracked_ground_pull"],
                   feedback_envelope_excess=out["feedback_envelope_excess"],
                   torque_outside_envelope=out["torque_outside_envelope"],
                   check_error=out["check_error"], passed_by=out["passed_by"],
                   check_note=out["check_note"])

    def passed(self, accuracy: float) -> bool:
        """Whether the check error is within ``accuracy`` (a NaN error never passes)."""
        return self.check_error <= accuracy


@dataclass
class Diagnosis:
    """What the sweep (or ``solve``) concludes about a design from all its starts."""

    trapped_starts: frozenset = declared(
        factory=frozenset, doc="starts that converged more than solver.disagreement below the best")
    refined: bool = declared(False, doc="whether the design was re-solved on a finer mesh",
                             column=False)
    refined_height_m: float = declared(report=True, unit="m", doc="height on the finer mesh")
    refined_check_error: float = declared(doc="check error on the finer mesh")
    checked_height_m: float = declared(report=True,
        unit="m", doc="the height that passed its check (this mesh's or the finer one's), if any")
    artefact: frozenset = declared(report=True, factory=frozenset, names=Artefact,
                                   doc="artefact kinds (see Artefact): ;-joined")


# Trajectory series: name -> unit (also the units solution.json states).
@dataclass
class Trajectory:
    """A design's stance on the transcription's grids (torques and forces on their own)."""

    t: np.ndarray = declared(None, "s", "node times")
    angles: np.ndarray = declared(None, "rad from horizontal (thigh, shank)", "joint angles")
    rates: np.ndarray = declared(None, "rad/s", "angle rates")
    torque: np.ndarray = declared(None, "N*m at the joint", "joint torque at the nodes")
    joint_speed: np.ndarray = declared(None, "rad/s at the joint", "joint speed")
    motor_speed: np.ndarray = declared(None, "rad/s at the motor", "motor speed")
    motor_torque: np.ndarray = declared(None, "N*m at the motor", "motor torque")
    ground_force_t: np.ndarray = declared(None, "s", "times of the ground force values")
    ground_force: np.ndarray = declared(None, "N", "vertical ground force")
    control_t: np.ndarray = declared(None, "s", "times of the control values")
    controls: np.ndarray = declared(None, "N*m at the joint", "the program's torque values")
    control_joint_speed: np.ndarray = declared(None, "rad/s at the joint",
                                               "joint speed at the control times")
    hip_height: np.ndarray = declared(None, "m", "hip height")
    foot_x: np.ndarray = declared(None, "m from the rail", "foot position")
    com_height: np.ndarray = declared(None, "m", "centre of mass height")
    com_velocity: np.ndarray = declared(None, "m/s (vertical)", "centre of mass velocity")

    def sample(self, name: str, t) -> np.ndarray:
        """Interpolate series ``name`` (one row per joint) at times ``t``."""
        grid = {"controls": self.control_t, "ground_force": self.ground_force_t,
                "control_joint_speed": self.control_t}.get(name, self.t)
        series = np.atleast_2d(getattr(self, name))
        return np.vstack([np.interp(t, grid, row) for row in series])

    def units(self) -> dict[str, str]:
        return {f.name: f.metadata["unit"] for f in dataclasses.fields(self)}

    def series(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}


@dataclass
class StartOutcome:
    """One run made at a design: its start's name, whether it is usable, its height."""

    start: str
    usable: bool
    height: float


@dataclass
class JumpResult:
    """One design: its answer, how it was found, its check, its diagnosis, its stance.

    ``success`` is False for a failed solve, and then ``height_m`` is NaN: a failure is
    never reported as a height. ``solution`` is the program's own solution (the warm
    start of a neighbouring design); ``config`` the resolved configuration.
    """

    hip_ratio: float = declared(report=True, unit="-", doc="hip (or 1DoF) gear ratio")
    knee_ratio: float = declared(report=True, unit="-", doc="knee gear ratio (empty for 1DoF)")
    height_m: float = declared(report=True, unit="m", doc="the optimizer's height (the objective)")
    takeoff_velocity_mps: float = declared(report=True, unit="m/s", doc="vertical CoM velocity at takeoff")
    stance_time_s: float = declared(report=True, unit="s", doc="stance duration")
    status: str = declared("", report=True, doc="the solver's status of the best start, or 'failed: ...'")
    flags: frozenset = declared(report=True, factory=frozenset, names=Flag, doc="flags (see Flag): ;-joined")
    success: bool = declared(False, doc="whether a start converged", column=False)
    message: str = declared("", doc="what happened, in words", column=False)
    error: str | None = declared(None, doc="why the design failed outright (raised, timed "
                                 "out, non-finite numbers)", column=False)
    starts: int = declared(0, doc="runs made at this design (cold and warm)")
    iterations: int = declared(0, doc="solver iterations of all runs")
    solve_time_s: float = declared(0.0, unit="s", doc="time spent on the design")
    best_start: str = declared("", doc="the start whose run is reported")
    start_spread: float = declared(doc="relative spread of the starts' best heights")
    start_heights: dict = declared(factory=dict, doc="best height per start", column=False)
    bang_bang_fraction: float = declared(report=True, doc="share of the push on the envelope's boundary")
    foot_travel_m: float = declared(unit="m", doc="sideways foot travel")
    check: Check = field(default_factory=Check)
    diagnosis: Diagnosis = field(default_factory=Diagnosis)
    trajectory: Trajectory | None = None
    solution: "RawSolution | None" = None
    outcomes: list = field(default_factory=list)  # StartOutcome of every run made here
    config: "Config | None" = None

    @property
    def ratios(self) -> tuple[float, float | None]:
        """The gear ratios as the solver takes them: ``(hip, knee)``, knee None for 1DoF."""
        return self.hip_ratio, None if math.isnan(self.knee_ratio) else self.knee_ratio

    @property
    def passed(self) -> bool:
        """Whether a height of this design passed its check."""
        return not math.isnan(self.diagnosis.checked_height_m)

    def sample(self, name: str, t) -> np.ndarray:
        """Interpolate a trajectory series (``angles``, ``torque``, ...) at times ``t``."""
        return self.trajectory.sample(name, t)

    def row(self) -> dict:
        """The design's ``results.csv`` row (sets of names ``;``-joined)."""
        return {f.name: _cell(getattr(owner, f.name), f) for owner, f in _column_fields(self)}

    @classmethod
    def failed(cls, hip, knee, reason: str, solve_time: float = 0.0, *, error: bool = True,
               **fields) -> "JumpResult":
        """A design without a solution: no height, its reason in ``status``; ``error``
        marks a design that raised, timed out or returned non-finite numbers."""
        fields.setdefault("status", f"failed: {reason}")
        fields.setdefault("message", reason)
        return cls(hip_ratio=float(hip), knee_ratio=NAN if knee is None else float(knee),
                   flags=frozenset({Flag.FAILED}), solve_time_s=float(solve_time),
                   error=reason if error else None, **fields)


def _column_fields(result: JumpResult):
    """``(object holding the value, field)`` of every column, in column order."""
    for part, f in declarations():
        yield (getattr(result, part) if part else result), f


def _cell(value, f: dataclasses.Field):
    if isinstance(value, frozenset):
        kinds = f.metadata["names"]
        return names_text(value, kinds) if kinds else ";".join(sorted(value))
    return value


def declarations() -> list[tuple[str, dataclasses.Field]]:
    """``(part, field)`` of every ``results.csv`` column, in column order (part "" is
    the result itself)."""
    out = [("", f) for f in dataclasses.fields(JumpResult) if f.metadata.get("column")]
    for part, kind in (("check", Check), ("diagnosis", Diagnosis)):
        out += [(part, f) for f in dataclasses.fields(kind) if f.metadata["column"]]
    return out


def columns() -> list[str]:
    """The columns of ``results.csv``, in order."""
    return [f.name for _, f in declarations()]


def report_columns() -> list[str]:
    """The columns the report's page carries."""
    return [f.name for _, f in declarations() if f.metadata["report"]]


def text_columns() -> list[str]:
    """Columns that hold text (read back as strings, empty cells as "")."""
    return [f.name for _, f in declarations() if f.type in ("str", "frozenset")]


def reference_markdown() -> str:
    """``docs/results.md``: every column of ``results.csv`` and every series of
    ``solution.json``, from the declarations above."""
    lines = ["# Results", "", "Generated from `src/actuopt/result.py` "
             "(`python -m actuopt.result > docs/results.md`); a test keeps them equal.", "",
             "## `results.csv`: one row per design", "",
             "| column | part | unit | meaning |", "|---|---|---|---|"]
    for part, f in declarations():
        lines.append(f"| `{f.name}` | {part or 'result'} | {f.metadata['unit'] or '-'} "
                     f"| {f.metadata['doc']} |")
    lines += ["", "## `solution.json` series (the stance)", "",
              "| series | unit | meaning |", "|---|---|---|"]
    for f in dataclasses.fields(Trajectory):
        lines.append(f"| `{f.name}` | {f.metadata['unit']} | {f.metadata['doc']} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(reference_markdown(), end="")
