"""The parameter vector of a planar jump, and a named view of it (the rail's is
:mod:`actuopt.ocp.parameters`). The design's ``hip_ratio`` and ``knee_ratio`` carry the
rail's names, so that the optimizer frees them the same way."""

from __future__ import annotations

import functools

import numpy as np

BODY = ("body_mass", "body_pitch_inertia", "body_length", "body_height")
LEG = ("thigh_length", "shank_length", "thigh_mass", "thigh_com", "thigh_inertia",
       "shank_mass", "shank_com", "shank_inertia", "rotor_inertia")
REST = ("hip_ratio", "knee_ratio", "front_hip_ratio", "front_knee_ratio", "pair",
        "saturation_torque", "free_speed", "line_intercept", "line_slope",
        "thigh_min", "thigh_max", "shank_min", "shank_max", "start_thigh", "start_shank",
        "stance_time", "min_stance_time", "max_stance_time", "time_penalty",
        "torque_smoothing", "friction", "landing_pitch", "sequence")


@functools.lru_cache(maxsize=None)
def planar_task_parameters(legs: int) -> tuple[str, ...]:
    """The names of the parameter vector's entries, in order."""
    hips = tuple(f"hip_{axis}_{i}" for i in range(legs) for axis in ("x", "z"))
    return BODY + LEG + hips + REST


@functools.lru_cache(maxsize=None)
def _index(legs: int) -> dict[str, int]:
    return {name: i for i, name in enumerate(planar_task_parameters(legs))}


class PlanarParameters:
    """A named view of a planar parameter vector (NumPy array or CasADi expression)."""

    __slots__ = ("vector", "legs")

    def __init__(self, vector, legs: int):
        self.vector, self.legs = vector, legs

    def __getitem__(self, name: str):
        return self.vector[_index(self.legs)[name]]

    def __getattr__(self, name: str):
        try:
            return self.vector[_index(self.legs)[name]]
        except KeyError:
            raise AttributeError(f"no parameter named {name!r}") from None


def with_planar_values(p, legs: int, **values) -> np.ndarray:
    """A copy of ``p`` (numbers) with the named entries replaced."""
    out = np.array(p, float)
    for name, value in values.items():
        out[_index(legs)[name]] = value
    return out
