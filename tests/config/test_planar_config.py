"""The planar base's defaults where a rail configuration lacks them, and the rail's
fingerprint untouched by the planar keys."""

import pytest

from actuopt.config import load_config
from actuopt.config.planar import body_values


def test_a_rail_configuration_on_the_planar_base_gets_the_stated_defaults():
    rail = load_config("mini-cheetah-2dof")
    config = load_config("mini-cheetah-2dof", overrides=['leg.base="planar"'])
    values = body_values(config)
    assert values["height"] == pytest.approx(2 * 0.05)  # twice leg.hip_clearance
    # A uniform 0.38 m x 0.10 m box of the body's 1.365 kg.
    assert values["pitch_inertia"] == pytest.approx(1.365 * (0.38**2 + 0.10**2) / 12)
    assert values["hip_offsets"] == ((0.0, 0.0),)
    two = load_config("mini-cheetah-2dof", overrides=['leg.base="planar"', "leg.legs=2"])
    assert body_values(two)["hip_offsets"] == ((-0.19, 0.0), (0.19, 0.0))
    assert config.fingerprint() != rail.fingerprint()
    # Planar keys left at their defaults leave the rail's fingerprint as it was.
    assert load_config("mini-cheetah-2dof", overrides=["ground.friction=0.4"]).fingerprint() \
        == rail.fingerprint()
