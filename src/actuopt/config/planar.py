"""The floating base's sections, ``[body]`` and ``[ground]``, and the rules a planar
configuration (``leg.base = "planar"``) obeys.

Both sections are read only on the planar base; their defaults leave every rail
configuration as it was (and the sections out of the fingerprint).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from pydantic import Field

from actuopt.config.sections import NonNegative, Positive, _Section

if TYPE_CHECKING:
    from actuopt.config.config import Config

# The legs' names, by layout: the monoped's one leg, the half-robot's hind and front pair.
LEG_NAMES = {1: ("leg",), 2: ("hind", "front")}


def legs_per_planar_leg(legs: int) -> int:
    """How many real legs each planar leg stands for: the half-robot's two are pairs
    (their masses, inertias, rotors and motor torques doubled); the monoped is one leg."""
    return 1 if legs == 1 else 2


def motors_per_joint(config: "Config") -> int:
    """Motors at each joint the program drives: two on the half-robot, whose legs are
    pairs; one on the monoped and the rail."""
    return legs_per_planar_leg(config.leg.legs) if config.leg.base == "planar" else 1


def driven_legs(config: "Config") -> tuple[str, ...]:
    """The legs whose joints the program drives, by name: one leg ("") on the rail and
    the monoped; the half-robot's hind and front legs."""
    return LEG_NAMES[2] if config.leg.base == "planar" and config.leg.legs == 2 else ("",)


def leg_gears(config: "Config", hip: float, knee: float | None) -> list[tuple[str, tuple]]:
    """Each driven leg (:func:`driven_legs`) with its joints' gear ratios: the design's,
    and the front leg's own where `leg.front_ratios` gives them."""
    gears = (hip,) if config.leg.dof == 1 else (hip, knee)
    front = tuple(config.leg.front_ratios or gears)
    return [(leg, front if leg == "front" else gears) for leg in driven_legs(config)]


class BodyConfig(_Section):
    """The free body of the planar base: a box outline with the hips on it."""

    length: Positive = Field(0.38, description=(
        "Length of the body's box outline [m] (the Mini Cheetah's, Cheetah-Software "
        "`MiniCheetah.h`: `_bodyLength = 0.19*2`)."))
    height: NonNegative | None = Field(None, description=(
        "Height of the box outline [m], centred on the body's centre of mass; unset: "
        "twice `leg.hip_clearance`, so that with the hips at mid-height the underside is "
        "where the rail's clearance puts it (0: a flat body)."))
    pitch_inertia: NonNegative | None = Field(None, description=(
        "The body's inertia about the pitch axis through its centre of mass [kg·m²]; "
        "unset: a uniform box of `leg.body_mass`, `m·(length² + height²)/12`."))
    hip_offsets: tuple[tuple[float, float], ...] | None = Field(None, description=(
        "Each leg's hip `[x, z]` in the body frame from the centre of mass [m] (x "
        "forward), inside the outline; unset: the monoped's `[0, 0]`, the half-robot's "
        "hind `[-length/2, 0]` and front `[length/2, 0]`."))


class GroundConfig(_Section):
    """The ground under the planar base's feet."""

    friction: NonNegative = Field(0.4, description=(
        "Coulomb friction coefficient `μ` between foot and ground: a sticking foot's "
        "force stays in the cone `|Fx| <= μ·Fz` (0.4, the value Cheetah-Software's convex "
        "MPC gives the Mini Cheetah's feet: `setup_problem(dtMPC, horizonLength, 0.4, "
        "120)`, `ConvexMPCLocomotion.cpp`); 0: a frictionless ground on which the feet "
        "slide, as on the rail."))


def body_values(config: Config) -> dict:
    """The body's outline, pitch inertia and hip offsets with the defaults resolved."""
    leg, body = config.leg, config.body
    height = 2 * leg.hip_clearance if body.height is None else body.height
    inertia = body.pitch_inertia
    if inertia is None:
        inertia = leg.body_mass * (body.length**2 + height**2) / 12
    hips = body.hip_offsets
    if hips is None:
        hips = ((0.0, 0.0),) if leg.legs == 1 else ((-body.length / 2, 0.0),
                                                    (body.length / 2, 0.0))
    return {"length": body.length, "height": height, "pitch_inertia": inertia,
            "hip_offsets": tuple(tuple(map(float, h)) for h in hips)}


def check_planar(config: Config) -> None:
    """Raise ValueError (one line) where a planar configuration cannot be built, or where
    a key of the planar base is set on the rail."""
    leg, task = config.leg, config.task
    if leg.base == "rail":
        if task.goal == "distance":
            raise ValueError(f"task.goal = \"{task.goal}\" needs leg.base = \"planar\" (the "
                             "rail holds the body from moving sideways)")
        if task.contact_sequence != "auto":
            raise ValueError("task.contact_sequence needs leg.base = \"planar\"")
        return
    if leg.dof != 2:
        raise ValueError("leg.base = \"planar\" needs a 2DoF leg (leg.dof = 2)")
    if leg.convention != "physical":
        raise ValueError("leg.base = \"planar\" needs leg.convention = \"physical\"")
    if task.goal == "energy":
        raise ValueError("task.goal = \"energy\" is not built for the planar base (leg.base)")
    if config.transmission.varies:
        raise ValueError("a ratio profile ([transmission]) is not built for the planar base "
                         "(leg.base)")
    if config.gearbox.map != "ideal":
        raise ValueError("gearbox.map is not built for the planar base (leg.base): its "
                         "losses are not modelled there")
    if leg.urdf is not None:
        raise ValueError("leg.urdf is not built for the planar base (leg.base)")
    if not config.gearbox.lossless(leg.dof):
        raise ValueError("gearbox losses are not modelled on the planar base (leg.base)")
    if config.driver.max_power is not None or config.driver.max_regen_power is not None:
        raise ValueError("the driver's power limits are not modelled on the planar base")
    if task.landing == "constrain":
        raise ValueError("task.landing = \"constrain\" is not built for the planar base "
                         "(\"check\" is)")
    if leg.front_ratios is not None and leg.legs != 2:
        raise ValueError("leg.front_ratios needs two legs (leg.legs = 2)")
    if len(set(leg.lock_body)) != len(leg.lock_body):
        raise ValueError(f"leg.lock_body names a coordinate twice: {list(leg.lock_body)}")
    _check_sequence(leg.legs, task.contact_sequence)
    _check_body(config)


def _check_sequence(legs: int, sequence) -> None:
    if sequence == "auto":
        return
    names = LEG_NAMES[legs]
    for phase in sequence:
        for name in phase:
            if name not in names:
                raise ValueError(f"task.contact_sequence names the leg {name!r}, which this "
                                 f"layout (leg.legs = {legs}) does not have; its legs: "
                                 f"{', '.join(names)}")
    if not sequence or set(sequence[0]) != set(names) or len(sequence[0]) != len(names):
        raise ValueError("task.contact_sequence must begin with every foot on the ground "
                         f"({list(names)})")
    for before, after in zip(sequence, sequence[1:]):
        if not after or not set(after) < set(before) or len(set(after)) != len(after):
            raise ValueError("each phase of task.contact_sequence must keep some of the "
                             f"feet of the one before it, not all: {list(before)} then "
                             f"{list(after)}")


def _check_body(config: Config) -> None:
    leg, values = config.leg, body_values(config)
    hips = values["hip_offsets"]
    if len(hips) != leg.legs:
        raise ValueError(f"body.hip_offsets gives {len(hips)} hips for {leg.legs} legs")
    half_l, half_h = values["length"] / 2, values["height"] / 2
    for name, (x, z) in zip(LEG_NAMES[leg.legs], hips):
        if abs(x) > half_l + 1e-12 or abs(z) > half_h + 1e-12:
            raise ValueError(f"the {name} hip [{x:g}, {z:g}] lies outside the body (its "
                             f"outline spans ±{half_l:g} by ±{half_h:g} m)")
    if leg.legs == 2 and not math.isclose(hips[0][1], hips[1][1], abs_tol=1e-12):
        raise ValueError("body.hip_offsets: both hips need the same height in the body "
                         "for both feet to start on level ground")
    underside = leg.start_hip_height() - hips[0][1] - half_h
    if underside < 0:
        raise ValueError(f"the start pose puts the body's underside {-underside:.4g} m "
                         "below the ground")
