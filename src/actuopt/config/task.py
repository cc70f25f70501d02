"""The task section of a study's configuration: the jump, its goal and its phases."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StrictBool, model_validator

from actuopt.config.sections import NonNegative, Positive, _Section


class TaskConfig(_Section):
    """The jump as an optimal control problem and its transcription."""

    countermovement: StrictBool = Field(True, description=(
        "`false` keeps the hip at or above its start height (no crouch)."))
    stance_time: Literal["free"] | Positive = Field("free", description=(
        "`\"free\"` (optimized between `min_stance_time` and `max_stance_time`) or a "
        "fixed stance time [s]."))
    max_stance_time: Positive = Field(1.25, description=(
        "Longest free stance [s]; a fixed `stance_time` may not exceed it."))
    min_stance_time: Positive = Field(0.02, description=(
        "Shortest free stance [s]; below `max_stance_time`."))
    transcription: Literal["hermite_simpson", "trapezoidal", "backward_euler"] = Field(
        "hermite_simpson", description=(
            "`\"hermite_simpson\"` (separated form), `\"trapezoidal\"` or "
            "`\"backward_euler\"` (exactly as the paper's code steps it)."))
    intervals: Annotated[int, Field(ge=2, le=5000)] = Field(40, description=(
        "Number of mesh intervals over the stance."))
    mesh_grading: Annotated[float, Field(ge=1, le=100)] = Field(1.0, description=(
        "Ratio of the first to the last interval length. The push ends at takeoff, the "
        "last node, where the dynamics are fastest; 1 is a uniform mesh (the paper's)."))
    objective: Literal["foot_clearance", "com_apex"] = Field("foot_clearance", description=(
        "`\"foot_clearance\"`: foot clearance at the apex with the leg held in its "
        "takeoff pose, `vz²/(2g)`; `\"com_apex\"`: the apex of the centre of mass, "
        "`z_com + vz²/(2g)`, as the paper maximizes."))
    time_penalty: NonNegative = Field(0.05, description=(
        "Price on stance time [m of height per s of stance, m/s]; free stance only. "
        "Without it the leg may idle before it pushes at no loss of height, and the mesh "
        "offers spurious optima that stretch the stance to move the push onto the finest "
        "intervals. At an interior optimum the price costs height only to second order."))
    torque_smoothing: NonNegative = Field(0.0, description=(
        "Price on the integral of the squared torque rate, torques relative to their "
        "saturation torque `g·Ts` [m·s]; 0 is the plain problem."))
    contact_sequence: Literal["auto"] | tuple[tuple[str, ...], ...] = Field(
        "auto", description=(
            "Planar base: the stance phases, each the list of legs on the ground (`leg`; "
            "`hind`, `front`), every foot down first, each later phase keeping some of "
            "the feet of the one before, then the flight: `[[\"hind\", \"front\"], "
            "[\"hind\"]]` lifts the front foot first. `\"auto\"`: the monoped's one "
            "stance; for two legs both orders are solved, each from the takeoff of both "
            "feet at once, and the better kept (minutes a design; either order allows a "
            "takeoff of both feet at once)."))
    landing_pitch_deg: Positive = Field(15.0, description=(
        "Planar base: the largest pitch at touchdown [deg], with the legs held in their "
        "takeoff pose through a ballistic flight; it bounds the pitch rate at takeoff."))
    landing: Literal["none", "check", "constrain"] = Field("none", description=(
        "The touchdown after the jump (`[landing]`, `docs/theory/landing.md`): `\"none\"`; "
        "`\"check\"`: every design also gets its impact (effective mass, pad simulation, "
        "peak input-gear torque) and its landing stance; `\"constrain\"`: also the jump is "
        "kept within `gearbox.failure_torque` at touchdown and capped at the height the "
        "landing stance can brake. The physical convention only (no effect on the seed's). "
        "On the planar base `\"check\"` is the rigid impact of the sticking feet "
        "(`touchdown_*`, docs/theory/planar.md) and `\"constrain\"` is refused."))

    goal: Literal["height", "distance", "energy"] = Field("height", description=(
        "What the program optimizes: `\"height\"`, the most height (as `objective` "
        "measures it); `\"distance\"` (planar base), the horizontal travel of the centre "
        "of mass from its start until it falls back to its takeoff height; `\"energy\"` "
        "(rail), the least energy per jump (`energy`) with the height at least "
        "`min_height` (the points of `actuopt pareto`)."))
    travel: Literal["forward", "backward"] = Field("forward", description=(
        "The direction `goal = \"distance\"` measures: `\"forward\"` (+x, towards the "
        "sagittal half-robot's front leg) or `\"backward\"` (−x, the side the knees point "
        "to)."))
    min_height: Positive | None = Field(None, description=(
        "The least height [m] of `goal = \"energy\"`, measured as `objective` measures it."))
    energy: Literal["auto", "electrical", "copper", "mechanical"] = Field("auto", description=(
        "The energy per jump `goal = \"energy\"` minimizes: `\"electrical\"` (motor work "
        "plus copper loss, regeneration credited), `\"copper\"` (copper loss `R·i²`), "
        "`\"mechanical\"` (the motors' positive work); `\"auto\"`: electrical where the "
        "motor has `torque_constant` and `phase_resistance`, else mechanical."))

    @property
    def measure(self) -> str:
        """What the design's ``height_m`` holds, in a word: its height, or with
        ``goal = "distance"`` its distance, and which way (the energy goal keeps a height,
        at least ``min_height``)."""
        if self.goal != "distance":
            return "height"
        return "distance" if self.travel == "forward" else "distance backward"

    @model_validator(mode="after")
    def _goal(self):
        if self.goal == "energy" and self.min_height is None:
            raise ValueError("task.goal = \"energy\" needs task.min_height")
        if self.travel != "forward" and self.goal != "distance":
            raise ValueError("task.travel needs task.goal = \"distance\"")
        return self

    @model_validator(mode="after")
    def _times(self):
        if self.stance_time != "free" and self.stance_time > self.max_stance_time:
            raise ValueError(f"stance_time {self.stance_time} exceeds max_stance_time "
                             f"{self.max_stance_time}")
        if self.min_stance_time >= self.max_stance_time:
            raise ValueError("min_stance_time must be below max_stance_time")
        return self
