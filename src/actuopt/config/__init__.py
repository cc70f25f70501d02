"""Study configuration: presets, TOML files and ``--set`` overrides, validated by pydantic.

A configuration is resolved in this order, later sources winning key by key:
preset -> ``--config FILE.toml`` -> each ``--set section.key=value``. A preset or a file
may ``extends = "PRESET"``: it then holds only its differences. The sections live in
their own modules (:mod:`.sections` and beside it), the reading of keys in
:mod:`.reading`, the validation in :mod:`.loading`.

The names are imported on first use (PEP 562): listing the presets needs no pydantic.
"""

from __future__ import annotations

import importlib

_LAZY = {
    "Config": "actuopt.config.config",
    "DriverConfig": "actuopt.config.driver",
    "FlagConfig": "actuopt.config.flags",
    "GearboxConfig": "actuopt.config.gearbox",
    "LandingConfig": "actuopt.config.landing",
    "LimitsConfig": "actuopt.config.limits",
    "SimulatorConfig": "actuopt.config.simulator",
    "TaskConfig": "actuopt.config.task",
    "TransmissionConfig": "actuopt.config.transmission",
    **{name: "actuopt.config.sections" for name in (
        "LegConfig", "MotorConfig", "NonNegative", "Positive", "SolverConfig")},
    **{name: "actuopt.config.ranges" for name in (
        "check_bounds", "check_joints", "joint_bounds", "joint_ratios", "parameter_range",
        "parse_bounds", "parse_range")},
    **{name: "actuopt.config.reading" for name in ("parse_override", "preset_data",
                                                   "preset_names")},
    **{name: "actuopt.config.loading" for name in ("build_config", "load_config")},
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'actuopt.config' has no attribute {name!r}")
    return getattr(importlib.import_module(_LAZY[name]), name)


def __dir__():
    return sorted({*globals(), *_LAZY})


__all__ = sorted(_LAZY)
