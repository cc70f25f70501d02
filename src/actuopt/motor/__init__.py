"""Motor envelopes: box, limit line, voltage band; catalog and fitting."""

from actuopt.motor.envelope import (
    ENVELOPES,
    LINE_SIDES,
    Motor,
    catalog,
    envelope_polygon,
    envelope_slack,
    max_torque_at_speed,
    motor_from_catalog,
)
from actuopt.motor.fit import fit_envelope, plot_fit, read_curve

__all__ = ["ENVELOPES", "LINE_SIDES", "Motor", "catalog", "envelope_polygon",
           "envelope_slack", "fit_envelope", "max_torque_at_speed", "motor_from_catalog",
           "plot_fit", "read_curve"]
