"""Study configuration: presets, TOML files and ``--set`` overrides, validated by pydantic.

A configuration is resolved in this order, later sources winning key by key:
preset -> ``--config FILE.toml`` -> each ``--set section.key=value``.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from actuopt.errors import ConfigError
from actuopt.motor import Motor, catalog, motor_from_catalog

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
TRANSCRIPTIONS = ("hermite_simpson", "trapezoidal", "backward_euler")
START_KINDS = ("extension", "countermovement", "zero")


class _Section(BaseModel):
    # Every number must be finite: an infinite mass or length only shows up later as
    # NaNs inside the solver.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class MotorConfig(_Section):
    catalog: str | None = None
    saturation_torque: Positive | None = None
    free_speed: Positive | None = None
    line_intercept: Positive | None = None
    line_slope: Annotated[float, Field(lt=0)] | None = None
    rotor_inertia: NonNegative | None = None
    envelope: Literal["box", "line"] = "line"

    @model_validator(mode="after")
    def _complete(self):
        if self.catalog is not None and self.catalog not in catalog():
            raise ValueError(f"unknown motor catalog entry {self.catalog!r}; "
                             f"known: {', '.join(sorted(catalog()))}")
        if self.catalog is None:
            missing = [k for k in ("saturation_torque", "free_speed", "line_intercept",
                                   "rotor_inertia") if getattr(self, k) is None]
            if missing:
                raise ValueError(f"give catalog or all of: {', '.join(missing)}")
        return self

    def motor(self) -> Motor:
        """The motor: the catalog entry (if any) with explicit keys overriding it.

        Without ``line_slope`` the limit line passes through ``(free_speed, 0)``; this
        also holds for electrical data, where ``b/S = Kt*Ke/R``.
        """
        keys = ("saturation_torque", "free_speed", "line_intercept", "rotor_inertia")
        values, name, source = {}, "custom", "config"
        if self.catalog is not None:
            base = motor_from_catalog(self.catalog)
            values = {k: getattr(base, k) for k in keys}
            name, source = base.name, base.source
        values |= {k: getattr(self, k) for k in keys if getattr(self, k) is not None}
        return Motor.from_limits(line_slope=self.line_slope, name=name, source=source, **values)


class LegConfig(_Section):
    dof: Literal[1, 2]
    convention: Literal["physical", "seed"] = "physical"
    thigh_length: Positive
    shank_length: Positive
    thigh_mass: NonNegative
    thigh_com: NonNegative
    thigh_inertia: NonNegative
    shank_mass: NonNegative
    shank_com: NonNegative
    shank_inertia: NonNegative
    body_mass: Positive
    initial_thigh_angle_deg: float
    initial_shank_angle_deg: float | None = None
    thigh_angle_limits_deg: tuple[float, float] = (0.0, 90.0)
    shank_angle_limits_deg: tuple[float, float] = (90.0, 270.0)
    # Lowest hip height [m]: how far the body reaches below the hip axis (0: a point body).
    hip_clearance: NonNegative = 0.0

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
        if self.start_hip_height() < self.hip_clearance:
            raise ValueError(f"the start pose holds the hip {self.start_hip_height():.4g} m "
                             f"above the ground, below hip_clearance = {self.hip_clearance}")
        return self

    def start_hip_height(self) -> float:
        """Hip height above the foot in the start pose (the geometry of ``model/leg.py``;
        1DoF: the shank at ``pi - thigh``)."""
        thigh = math.radians(self.initial_thigh_angle_deg)
        shank = math.pi - thigh if self.dof == 1 else math.radians(self.initial_shank_angle_deg)
        return self.thigh_length * math.sin(thigh) + self.shank_length * math.sin(shank)

    def _check_start(self, name, angle):
        lo, hi = getattr(self, f"{name}_angle_limits_deg")
        if not lo <= angle <= hi:
            raise ValueError(f"initial_{name}_angle_deg = {angle} is outside "
                             f"{name}_angle_limits_deg [{lo}, {hi}]")


class TaskConfig(_Section):
    countermovement: bool = True
    stance_time: Literal["free"] | Positive = "free"
    max_stance_time: Positive = 1.25
    min_stance_time: Positive = 0.02
    transcription: Literal["hermite_simpson", "trapezoidal", "backward_euler"] = "hermite_simpson"
    intervals: Annotated[int, Field(ge=2, le=5000)] = 40
    # Ratio of the first to the last interval length. The push ends at takeoff, the
    # last node, where the dynamics are fastest; 1 is a uniform mesh (the paper's).
    mesh_grading: Annotated[float, Field(ge=1, le=100)] = 1.0
    objective: Literal["foot_clearance", "com_apex"] = "foot_clearance"
    # Price on stance time (metres of height per second of stance; free stance only).
    # Without it the leg may idle before it pushes at no loss of height, and the mesh
    # offers spurious optima that stretch the stance to move the push onto the finest
    # intervals. At an interior optimum the price costs height only to second order.
    time_penalty: NonNegative = 0.05
    # Price on the integral of the squared torque rate (m*s; torques relative to their
    # saturation torque). 0 is the plain problem.
    torque_smoothing: NonNegative = 0.0

    @model_validator(mode="after")
    def _times(self):
        if self.stance_time != "free" and self.stance_time > self.max_stance_time:
            raise ValueError(f"stance_time {self.stance_time} exceeds max_stance_time "
                             f"{self.max_stance_time}")
        if self.min_stance_time >= self.max_stance_time:
            raise ValueError("min_stance_time must be below max_stance_time")
        return self


class SolverConfig(_Section):
    starts: tuple[Literal["extension", "countermovement", "zero"], ...] = (
        "extension", "countermovement")
    continuation: bool = True
    max_iter: Annotated[int, Field(ge=1)] = 3000
    tol: Positive = 1e-8
    # Relative spread of start heights flagged `multimodal` (and, with the lattice, where
    # cold starts spread to the neighbours).
    disagreement: Positive = 0.01
    accuracy: Positive = 0.01  # check error (simulate.py) above which a design is a discretization artefact
    # Bandwidth [rad/s] of the feedback that holds the tracked re-simulation on the plan
    # (simulate.py). It must outrun the crouch's open-loop instability: a deviation
    # doubles in about 7 ms at the physical leg's weak-knee designs, a growth rate of
    # 100/s, and a critically damped loop at that bandwidth would only just hold it.
    tracking_bandwidth: Positive = 300.0
    # Which designs are re-solved on a finer mesh (an accurate transcription for backward
    # Euler): those failing the re-simulation check, only no_jump anomalies, all, none.
    refine: Literal["failed_checks", "anomalies", "all", "none"] = "failed_checks"
    # "chains": every start is solved cold at the first design of each grid row and then
    # continued warm along the row (chains reaching the same solution are merged);
    # "every_design": every start is solved cold at every design (slow; the core's way);
    # "lattice": every start is solved cold at every lattice_stride-th design along both
    # grid axes, next to a design whose starts disagree by more than `disagreement`, and
    # wherever continuation has nothing to start from or fails; the designs in between
    # by continuation from their neighbours only.
    multistart: Literal["chains", "every_design", "lattice"] = "chains"
    lattice_stride: Annotated[int, Field(ge=2)] = 2
    # Warm starts (continuation) reuse the neighbour's multipliers and begin with a small
    # barrier parameter; a failed warm start is retried cold.
    warm_start: bool = True
    # Ipopt's initial barrier parameter in a warm start. Small is fast where the optimum
    # moves little between neighbours (the seed: 10 iterations at 1e-5, 33 at 1e-2, the
    # same optima); a multimodal problem needs a larger one not to be held in a poor
    # basin near the neighbour's active set (see the mini-cheetah-2dof preset).
    warm_start_barrier: Annotated[float, Field(gt=0, le=1)] = 1e-5

    @model_validator(mode="after")
    def _some_start(self):
        if not self.starts:
            raise ValueError("solver.starts needs at least one initial guess")
        return self


class FlagConfig(_Section):
    foot_slip_m: Positive = 0.05  # sideways foot travel during stance
    double_jump_force_n: NonNegative = 1e-2  # ground force counted as "about zero"
    no_jump_ratio: Annotated[float, Field(gt=0, lt=1)] = 0.6  # height below this share of the best neighbour
    no_jump_min_drop_m: NonNegative = 0.02  # ... and at least this much lower
    boundary_tol: Positive = 0.02  # relative distance to the envelope counted as on it


class Config(_Section):
    name: str = "custom"
    description: str = ""
    motor: MotorConfig
    leg: LegConfig
    task: TaskConfig = TaskConfig()
    solver: SolverConfig = SolverConfig()
    flags: FlagConfig = FlagConfig()

    def fingerprint(self) -> str:
        """Stable hash of the resolved configuration."""
        data = self.model_dump(mode="json")
        if data["solver"]["multistart"] != "lattice":
            # A setting without effect is not part of it, so that sweeps stored before
            # the lattice existed still resume.
            del data["solver"]["lattice_stride"]
        text = json.dumps(data, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


# ---------------------------------------------------------------- loading

def preset_names() -> list[str]:
    root = resources.files("actuopt.presets")
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def preset_data(name: str) -> dict:
    if name not in preset_names():
        raise ConfigError(f"unknown preset {name!r}; known: {', '.join(preset_names())}")
    text = resources.files("actuopt.presets").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


def _merge(base: dict, extra: dict) -> dict:
    out = dict(base)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def parse_override(text: str) -> dict:
    """``section.key=value`` -> nested dict; the value is read as TOML (bare words as text)."""
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected section.key=value")
    path, raw = text.split("=", 1)
    keys = [k.strip() for k in path.split(".")]
    if len(keys) < 2 or not all(keys):
        raise ConfigError(f"--set {text!r}: the key must be section.key")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    nested: dict = {keys[-1]: value}
    for key in reversed(keys[:-1]):
        nested = {key: nested}
    return nested


def _one_line(error: ValidationError) -> str:
    parts = []
    for item in error.errors():
        where = ".".join(str(x) for x in item["loc"])
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            message = "unknown key"
        parts.append(f"{where}: {message}" if where else message)
    return "; ".join(parts)


def build_config(data: dict) -> Config:
    try:
        return Config.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(f"invalid configuration: {_one_line(exc)}") from None


def load_config(preset: str | None = None, config_file: str | Path | None = None,
                overrides: list[str] | tuple[str, ...] = ()) -> Config:
    """Resolve a configuration from a preset, a TOML file and overrides."""
    data: dict = {}
    if preset is not None:
        data = preset_data(preset)
    if config_file is not None:
        path = Path(config_file)
        try:
            data = _merge(data, tomllib.loads(path.read_text()))
        except FileNotFoundError:
            raise ConfigError(f"config file not found: {path}") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise ConfigError(f"config file {path} is not valid TOML: {exc}") from None
        except OSError as exc:
            raise ConfigError(f"cannot read config file {path}: {exc.strerror}") from None
    if not data:
        raise ConfigError(f"config file {config_file} is empty" if config_file is not None
                          else "give --preset or --config")
    for text in overrides:
        data = _merge(data, parse_override(text))
    return build_config(data)
