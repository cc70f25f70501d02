"""Fit the three-constraint envelope to measured (speed, max torque) points."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from actuopt.motor.envelope import Motor


def read_curve(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a CSV of ``speed, torque`` rows (motor side, rad/s and N*m; header optional)."""
    rows = []
    for line_no, line in enumerate(Path(path).read_text().splitlines(), start=1):
        cells = [c.strip() for c in line.split(",")]
        if not line.strip():
            continue
        try:
            rows.append((float(cells[0]), float(cells[1])))
        except (ValueError, IndexError):
            if line_no == 1:
                continue  # header
            raise ValueError(f"{path}:{line_no}: expected 'speed, torque', got {line!r}")
    if len(rows) < 4:
        raise ValueError(f"{path}: need at least 4 (speed, torque) points, got {len(rows)}")
    data = np.array(rows)
    speed, torque = data[:, 0], data[:, 1]
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{path}: every speed and torque must be a finite number")
    if np.any(speed < 0) or np.any(torque < 0):
        raise ValueError(f"{path}: speeds and torques must not be negative (one quadrant)")
    # Three numbers are fitted (saturation torque, the line's intercept and slope).
    if len(np.unique(speed)) < 3 or not torque.max() > 0:
        raise ValueError(f"{path}: need positive torques at 3 or more distinct speeds")
    return speed, torque


def fit_envelope(speed, torque, rotor_inertia: float, name="fitted") -> Motor:
    """Least-squares fit of ``tau_max(w) = max(0, min(Ts, b + m*w))`` to the points.

    The free speed is where the fitted line reaches zero torque.
    """
    speed, torque = np.asarray(speed, float), np.asarray(torque, float)

    def model(theta, w):
        ts, b, m = theta
        return np.maximum(0.0, np.minimum(ts, b + m * w))

    ts0 = float(torque.max())
    w_top = float(speed.max())
    guess = (ts0, 2 * ts0, -2 * ts0 / max(w_top, 1e-9))
    fit = least_squares(lambda th: model(th, speed) - torque, guess,
                        bounds=([1e-9, 1e-9, -np.inf], [np.inf, np.inf, -1e-12]))
    ts, b, m = fit.x
    return Motor(saturation_torque=ts, free_speed=-b / m, line_intercept=b, line_slope=m,
                 rotor_inertia=rotor_inertia, name=name, source="least-squares fit")


def plot_fit(speed, torque, motor: Motor, path: str | Path):
    """Save the measured points with the fitted envelope drawn over them."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = np.linspace(0, motor.free_speed * 1.05, 300)
    fitted = np.maximum(0, np.minimum(motor.saturation_torque,
                                      motor.line_intercept + motor.line_slope * w))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(speed, torque, "o", color="0.3", label="measured")
    ax.plot(w, fitted, color="C3", label="fitted envelope")
    ax.set_xlabel("motor speed [rad/s]")
    ax.set_ylabel("max torque [N·m]")
    ax.set_title(f"Ts={motor.saturation_torque:.3g} N·m, S={motor.free_speed:.4g} rad/s, "
                 f"line {motor.line_intercept:.3g}{motor.line_slope:+.3g}·w")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
