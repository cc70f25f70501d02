"""The sections of a study's configuration: motor, leg and solver (the task:
``config/task.py``; the flags' thresholds: ``config/flags.py``)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, StrictBool, model_validator

from actuopt.motor import Motor, catalog_entry, catalog_names, motor_from_catalog

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class _Section(BaseModel):
    # Every number must be finite: an infinite mass or length only shows up later as
    # NaNs inside the solver.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class MotorConfig(_Section):
    """The motor of every joint, on the motor side of the gear."""

    catalog: str | None = Field(None, description=(
        "Motor catalog entry, one of "
        + ", ".join(f"`{name}`" for name in catalog_names())
        + " (`actuopt motors`; docs/reference/catalogue.md); the keys below override it. "
        "Without an entry, give `saturation_torque`, `free_speed`, `line_intercept` and "
        "`rotor_inertia`."))
    saturation_torque: Positive | None = Field(None, description=(
        "`Ts`, the saturation torque, motor side [N·m]; the joint sees `g·Ts`."))
    free_speed: Positive | None = Field(None, description=(
        "`S`, the free speed, motor side [rad/s]; the joint sees `S/g`."))
    line_intercept: Positive | None = Field(None, description=(
        "`b`, the torque intercept of the limit line `tau <= b + m·w`, motor side [N·m]."))
    line_slope: Annotated[float, Field(lt=0)] | None = Field(None, description=(
        "`m` < 0, the slope of the limit line [N·m·s/rad]; unset: the line through "
        "`(free_speed, 0)`."))
    rotor_inertia: NonNegative | None = Field(None, description=(
        "`Jr`, the rotor's inertia about its spin axis [kg·m²], reflected through the gear."))
    envelope: Literal["box", "line"] = Field("line", description=(
        "`\"box\"`: saturation torque and free speed only (paper Fig. 5); `\"line\"`: "
        "also the voltage band of the limit line (Fig. 6)."))
    torque_constant: Positive | None = Field(None, description=(
        "`Kt`, motor side [N·m/A]: the phase current is `tau_m/Kt`. With `[driver]` it "
        "sets the saturation torque `Kt·I_max`; it gives the current and copper loss of "
        "every design (docs/guide/actuators.md)."))
    phase_resistance: Positive | None = Field(None, description=(
        "`R` [ohm] of the DC-equivalent motor: the copper loss is `R·i²` and the voltage "
        "limit `V = R·i + Ke·w_m` (for a datasheet's three-phase motor, the resistance "
        "line to line)."))
    back_emf_constant: Positive | None = Field(None, description=(
        "`Ke`, motor side [V·s/rad] (`1/KV`): with `[driver] bus_voltage` it sets the "
        "free speed `V/Ke` and the voltage line."))
    mass: NonNegative | None = Field(None, description=(
        "The actuator's mass [kg], counted on the leg with `leg.count_actuator_mass`; "
        "unset: the catalog actuator's."))

    # The study's [driver] section, set by the configuration that holds this one.
    _driver = PrivateAttr(None)

    @model_validator(mode="after")
    def _complete(self):
        if self.catalog is not None and self.catalog not in catalog_names():
            raise ValueError(f"unknown motor catalog entry {self.catalog!r}; "
                             f"known: {', '.join(sorted(catalog_names()))}")
        if self.catalog is None:
            missing = [k for k in ("saturation_torque", "free_speed", "line_intercept",
                                   "rotor_inertia") if getattr(self, k) is None]
            if missing:
                raise ValueError(f"give catalog or all of: {', '.join(missing)}")
        return self

    def electrical_values(self) -> dict:
        """Kt, R, Ke, bus voltage and current limit (or saturation torque) as given: the
        catalog entry's, then this section's keys, then the driver's."""
        values = catalog_entry(self.catalog)[0] if self.catalog is not None else {}
        values = {k: v for k, v in values.items()
                  if k in ("torque_constant", "phase_resistance", "back_emf_constant",
                           "bus_voltage", "current_limit", "saturation_torque")}
        for key in ("torque_constant", "phase_resistance", "back_emf_constant"):
            if getattr(self, key) is not None:
                values[key] = getattr(self, key)
        driver = self._driver
        if driver is not None:
            if driver.bus_voltage is not None:
                values["bus_voltage"] = driver.bus_voltage
            if driver.current_limit is not None:
                values["current_limit"] = driver.current_limit
                values.pop("saturation_torque", None)  # Kt*I_max replaces it
        return values

    def motor(self) -> Motor:
        """The motor: the catalog entry (if any) with explicit keys overriding it.

        A motor whose electrical data are complete (Kt, R, Ke, bus voltage, and a current
        limit or saturation torque) takes its envelope from them, the driver's limits
        replacing the catalog's. Without ``line_slope`` the limit line passes through
        ``(free_speed, 0)``; this also holds for electrical data, where ``b/S = Kt*Ke/R``.
        """
        keys = ("saturation_torque", "free_speed", "line_intercept", "rotor_inertia")
        values, name, source, extra, base = {}, "custom", "config", {}, None
        if self.catalog is not None:
            base = motor_from_catalog(self.catalog)
            name, source, extra = base.name, base.source, base.extra
        electrical = self.electrical_values()
        inertia = self.rotor_inertia if self.rotor_inertia is not None else getattr(
            base, "rotor_inertia", None)
        if (inertia is not None and {"torque_constant", "phase_resistance",
                                     "back_emf_constant", "bus_voltage"} <= set(electrical)
                and {"current_limit", "saturation_torque"} & set(electrical)):
            base = Motor.from_electrical(rotor_inertia=inertia, **electrical)
        if base is not None:
            values = {k: getattr(base, k) for k in keys}
        values |= {k: getattr(self, k) for k in keys if getattr(self, k) is not None}
        data = {k: electrical.get(k) for k in ("torque_constant", "phase_resistance",
                                               "back_emf_constant", "bus_voltage")}
        return Motor.from_limits(line_slope=self.line_slope, name=name, source=source,
                                 extra=extra, **data, **values)

    def actuator_mass(self) -> float | None:
        """The actuator's mass [kg]: this section's ``mass``, else the catalog's."""
        if self.mass is not None:
            return self.mass
        if self.catalog is not None:
            return catalog_entry(self.catalog)[1].get("mass")
        return None


class LegConfig(_Section):
    """The planar leg whose hip rides a vertical rail; angles from the horizontal."""

    dof: Literal[1, 2] = Field(description=(
        "1: one motor, the shank at `180° − thigh`; 2: hip and knee motors."))
    convention: Literal["physical", "seed"] = Field("physical", description=(
        "`\"physical\"`: joint torques, rotor energy `0.5·Jr·(g·w)²`; `\"seed\"`: the "
        "formulation of the paper's code, quirks included (`docs/theory/model.md`)."))
    thigh_length: Positive = Field(description="Hip to knee [m]; 1DoF: equal to `shank_length`.")
    shank_length: Positive = Field(description="Knee to foot [m].")
    thigh_mass: NonNegative = Field(description="Thigh mass [kg].")
    thigh_com: NonNegative = Field(description="Thigh centre of mass, distance from the hip [m].")
    thigh_inertia: NonNegative = Field(description="Thigh inertia about its centre of mass [kg·m²].")
    shank_mass: NonNegative = Field(description="Shank mass [kg].")
    shank_com: NonNegative = Field(description="Shank centre of mass, distance from the knee [m].")
    shank_inertia: NonNegative = Field(description="Shank inertia about its centre of mass [kg·m²].")
    body_mass: Positive = Field(description="Body mass, carried at the hip [kg].")
    initial_thigh_angle_deg: float = Field(description=(
        "Start pose: thigh angle from the horizontal [deg], within `thigh_angle_limits_deg`."))
    initial_shank_angle_deg: float | None = Field(None, description=(
        "Start pose: shank angle from the horizontal [deg]; required for 2DoF."))
    thigh_angle_limits_deg: tuple[float, float] = Field((0.0, 90.0), description=(
        "`[min, max]` thigh angle from the horizontal [deg]."))
    shank_angle_limits_deg: tuple[float, float] = Field((90.0, 270.0), description=(
        "`[min, max]` shank angle from the horizontal [deg]."))
    knee_angle_limits_deg: tuple[float, float] | None = Field(None, description=(
        "`[min, max]` of the knee's joint angle, the shank's angle from the thigh's "
        "(`shank − thigh`) [deg], 2DoF; unset: none (a URDF's knee limit, `actuopt leg`)."))
    urdf: str | None = Field(None, description=(
        "A URDF file (relative to the configuration file) whose chain `hip_joint` -> "
        "`knee_joint` gives the leg's lengths, masses, inertias and joint limits "
        "(`actuopt leg` writes them out with their origins); its values replace those "
        "of these keys, the start pose and `dof` stay the configuration's."))
    hip_joint: str | None = Field(None, description="The URDF's hip joint (`urdf`).")
    knee_joint: str | None = Field(None, description="The URDF's knee joint (`urdf`).")
    hip_clearance: NonNegative = Field(0.0, description=(
        "Lowest hip height [m]: how far the body reaches below the hip axis "
        "(0: a point body)."))
    count_actuator_mass: StrictBool = Field(False, description=(
        "Add each actuator's mass (`motor.mass` or the catalog's) where it sits: the hip "
        "motor on the body; the knee motor (2DoF) at the hip (coaxial, as on the Mini "
        "Cheetah) or at the knee on the thigh (`knee_actuator_at`); first removing "
        "`built_in_actuator_mass` per actuator from the body."))
    knee_actuator_at: Literal["hip", "knee"] = Field("hip", description=(
        "Where the knee actuator sits (2DoF, `count_actuator_mass`): `\"hip\"`, on the "
        "hip axis (a point mass there moves with the body); `\"knee\"`, on the thigh at "
        "the knee."))
    base: Literal["rail", "planar"] = Field("rail", description=(
        "What carries the leg: `\"rail\"`, the paper's vertical rail (the body neither "
        "pitches nor moves sideways; the foot slides freely); `\"planar\"`, a free body "
        "in the sagittal plane (x, z, pitch) with `[body]`'s outline and hips and "
        "`[ground]`'s friction (2DoF legs; docs/theory/planar.md)."))
    legs: Literal[1, 2] = Field(1, description=(
        "Planar base: `1`, a monoped; `2`, the sagittal half-robot, a hind and a front "
        "leg on one body, each standing for a pair of real legs (their masses, inertias, "
        "rotors and motor torques doubled, the same speeds)."))
    lock_body: tuple[Literal["x", "pitch"], ...] = Field((), description=(
        "Planar base: body coordinates held fixed (`[\"x\", \"pitch\"]` with "
        "`ground.friction = 0` is the rail)."))
    front_ratios: tuple[Positive, Positive] | None = Field(None, description=(
        "Planar base, two legs: the front leg's own `[hip, knee]` gear ratios; unset: "
        "both legs take the design's ratios (which then are the hind leg's only)."))
    built_in_actuator_mass: NonNegative = Field(0.0, description=(
        "Actuator mass per joint already inside `body_mass` (and, for the knee motor, in "
        "the thigh at the hip) [kg]; `count_actuator_mass` removes it from the body "
        "before adding the actuators' (the Mini Cheetah presets: 0.48)."))

    @model_validator(mode="after")
    def _consistent(self):
        if self.dof == 1 and not math.isclose(self.thigh_length, self.shank_length):
            raise ValueError("a 1DoF leg needs thigh_length == shank_length "
                             f"(got {self.thigh_length} and {self.shank_length})")
        if self.dof == 2 and self.initial_shank_angle_deg is None:
            raise ValueError("a 2DoF leg needs initial_shank_angle_deg")
        for name in ("thigh", "shank"):
            lo, hi = getattr(self, f"{name}_angle_limits_deg")
            if not lo < hi:
                raise ValueError(f"{name}_angle_limits_deg must be increasing, got [{lo}, {hi}]")
        self._check_start("thigh", self.initial_thigh_angle_deg)
        if self.dof == 2:
            self._check_start("shank", self.initial_shank_angle_deg)
        self._check_knee()
        if self.start_hip_height() < self.hip_clearance:
            raise ValueError(f"the start pose holds the hip {self.start_hip_height():.4g} m "
                             f"above the ground, below hip_clearance = {self.hip_clearance}")
        return self

    def inertial_values(self, actuator_mass: float | None) -> dict[str, float]:
        """Body and thigh mass, thigh CoM and inertia with the actuators counted (as
        they are without ``count_actuator_mass``).

        A point mass on the hip axis moves with the body whether it rides the body or
        the thigh, so masses at the hip add to (and the built-in ones come off) the
        body; a knee motor at the knee joins the thigh by the parallel-axis theorem.
        """
        values = {"body_mass": self.body_mass, "thigh_mass": self.thigh_mass,
                  "thigh_com": self.thigh_com, "thigh_inertia": self.thigh_inertia}
        if not self.count_actuator_mass:
            return values
        mass = float(actuator_mass)
        at_hip = 1 if (self.dof == 2 and self.knee_actuator_at == "knee") else self.dof
        values["body_mass"] += at_hip * mass - self.dof * self.built_in_actuator_mass
        if at_hip < self.dof:  # the knee motor on the thigh, at the knee
            m1, c1, i1 = self.thigh_mass, self.thigh_com, self.thigh_inertia
            total = m1 + mass
            com = (m1 * c1 + mass * self.thigh_length) / total
            values.update(thigh_mass=total, thigh_com=com,
                          thigh_inertia=i1 + m1 * (c1 - com) ** 2
                          + mass * (self.thigh_length - com) ** 2)
        return values

    def start_hip_height(self) -> float:
        """Hip height above the foot in the start pose (the geometry of ``model/leg.py``;
        1DoF: the shank at ``pi - thigh``)."""
        thigh = math.radians(self.initial_thigh_angle_deg)
        shank = math.pi - thigh if self.dof == 1 else math.radians(self.initial_shank_angle_deg)
        return self.thigh_length * math.sin(thigh) + self.shank_length * math.sin(shank)

    def _check_knee(self):
        if self.knee_angle_limits_deg is None:
            return
        if self.dof == 1:
            raise ValueError("knee_angle_limits_deg needs a 2DoF leg (1DoF: the knee's "
                             "angle is 180 - 2·thigh; limit the thigh)")
        lo, hi = self.knee_angle_limits_deg
        if not lo < hi:
            raise ValueError(f"knee_angle_limits_deg must be increasing, got [{lo}, {hi}]")
        knee = self.initial_shank_angle_deg - self.initial_thigh_angle_deg
        if not lo <= knee <= hi:
            raise ValueError(f"the start pose's knee angle {knee:g} is outside "
                             f"knee_angle_limits_deg [{lo}, {hi}]")

    def _check_start(self, name, angle):
        lo, hi = getattr(self, f"{name}_angle_limits_deg")
        if not lo <= angle <= hi:
            raise ValueError(f"initial_{name}_angle_deg = {angle} is outside "
                             f"{name}_angle_limits_deg [{lo}, {hi}]")


class SolverConfig(_Section):
    """Starts, continuation, Ipopt, the re-simulation check and refinement."""

    starts: tuple[Literal["extension", "countermovement", "zero"], ...] = Field(
        ("extension", "countermovement"), description=(
            "Initial guesses: `\"extension\"` (hold, then extend straight), "
            "`\"countermovement\"` (crouch, then extend), `\"zero\"` (the paper code's "
            "all-zero guess)."))
    continuation: StrictBool = Field(True, description=(
        "Also warm-start each design from its best solved neighbours, forward then "
        "backward over the grid."))
    max_iter: Annotated[int, Field(ge=1)] = Field(3000, description="Ipopt's iteration limit.")
    tol: Positive = Field(1e-8, description="Ipopt's convergence tolerance.")
    disagreement: Positive = Field(0.01, description=(
        "Relative spread of the starts' heights flagged `multimodal` (and, with the "
        "lattice, where cold starts spread to the neighbours)."))
    accuracy: Positive = Field(0.01, description=(
        "Bound on `check_error` (relative), above which a design fails its check (a "
        "discretization artefact)."))
    ground_pull_tol: NonNegative = Field(0.01, description=(
        "How much a replay may pull on the ground and still pass the design: the "
        "impulse of its negative ground force over that of its positive one. A replay "
        "that pulls on the ground is not a jump."))
    envelope_excess_tol: NonNegative = Field(0.01, description=(
        "How much of the tracked replay's torque impulse (plan plus feedback) may lie "
        "beyond the motor's torque limits and voltage line and still pass the design."))
    tracking_bandwidth: Positive = Field(300.0, description=(
        "Bandwidth of the feedback that holds the tracked re-simulation on the plan "
        "[rad/s]. It must outrun the crouch's open-loop instability: a deviation doubles "
        "in about 7 ms at the physical leg's weak-knee designs, a growth rate of 100/s, "
        "and a critically damped loop at that bandwidth would only just hold it."))
    refine: Literal["failed_checks", "anomalies", "all", "none"] = Field(
        "failed_checks", description=(
            "Which designs are re-solved on a finer mesh (twice the intervals; "
            "Hermite–Simpson for backward Euler): `\"failed_checks\"` (those failing "
            "the check, and `no_jump` anomalies), `\"anomalies\"` (`no_jump` only), "
            "`\"all\"`, `\"none\"`."))
    multistart: Literal["chains", "every_design", "lattice"] = Field("chains", description=(
        "`\"chains\"`: every start is solved cold at the first design of each grid row "
        "and then continued warm along the row (chains reaching the same solution are "
        "merged); `\"every_design\"`: every start is solved cold at every design; "
        "`\"lattice\"`: every start is solved cold at every `lattice_stride`-th design "
        "along both grid axes, next to a design whose starts disagree by more than "
        "`disagreement`, and wherever continuation has nothing to start from or fails; "
        "the designs in between by continuation from their neighbours only."))
    lattice_stride: Annotated[int, Field(ge=2)] = Field(2, description=(
        "Spacing of the lattice's cold starts, in grid steps (`multistart = "
        "\"lattice\"` only)."))
    warm_start: StrictBool = Field(True, description=(
        "Warm starts (continuation) reuse the neighbour's multipliers (Ipopt "
        "`warm_start_init_point`) and begin at `warm_start_barrier`; a failed warm start "
        "is retried cold. `false`: the neighbour's primal point only, cold options."))
    warm_start_barrier: Annotated[float, Field(gt=0, le=1)] = Field(1e-5, description=(
        "Ipopt's initial barrier parameter in a warm start. Small is fast where the "
        "optimum moves little between neighbours (the seed: 10 iterations at 1e-5, 33 at "
        "1e-2, the same optima); a multimodal problem needs a larger one not to be held "
        "in a poor basin near the neighbour's active set."))

    @model_validator(mode="after")
    def _some_start(self):
        if not self.starts:
            raise ValueError("solver.starts needs at least one initial guess")
        return self
