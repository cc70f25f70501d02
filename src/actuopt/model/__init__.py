"""Leg dynamics: the one place where the physics of the leg lives."""

from actuopt.model.leg import CONVENTIONS, GRAVITY, PARAMETERS, LegModel, build_leg_model

__all__ = ["CONVENTIONS", "GRAVITY", "PARAMETERS", "LegModel", "build_leg_model"]
