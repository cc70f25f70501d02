"""Hermite-Simpson collocation (separated form): fourth-order accurate states.

Torques sit at the nodes and the interval midpoints and are quadratic in between.
Motor limits, joint limits, ground clearance and ``F >= 0`` hold at the midpoints too.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from actuopt.transcription.base import Transcription


class HermiteSimpson(Transcription):
    name = "hermite_simpson"

    def control_fractions(self):
        return np.linspace(0.0, 1.0, 2 * self.intervals + 1)

    def add_dynamics(self):
        x, u = self.states, self.controls
        u_nodes, u_mid = u[:, 0::2], u[:, 1::2]
        slope = self.vector_field(x, u_nodes)
        h = self.step
        x_mid = 0.5 * (x[:, :-1] + x[:, 1:]) + h / 8 * (slope[:, :-1] - slope[:, 1:])
        slope_mid = self.vector_field(x_mid, u_mid)
        defect = x[:, 1:] - x[:, :-1] - h / 6 * (slope[:, :-1] + 4 * slope_mid + slope[:, 1:])
        self.opti.subject_to(ca.vec(defect) == 0)
        self.add_motor_constraints(ca.horzcat(x, x_mid), ca.horzcat(u_nodes, u_mid))
        self.add_state_constraints(ca.horzcat(x[:, 1:], x_mid))
        # Interleave node and midpoint forces in time order.
        force_nodes = self.force_at_columns(x, u_nodes)
        force_mid = self.force_at_columns(x_mid, u_mid)
        columns = []
        for k in range(self.intervals):
            columns += [force_nodes[:, k], force_mid[:, k]]
        columns.append(force_nodes[:, -1])
        return ca.horzcat(*columns)

    def control_at(self, t, controls, stance_time):
        t = np.atleast_1d(np.asarray(t, float))
        h = stance_time / self.intervals
        k = np.clip(np.floor(t / h).astype(int), 0, self.intervals - 1)
        s = (t - k * h) / h  # position inside the interval, 0..1
        u0, um, u1 = controls[:, 2 * k], controls[:, 2 * k + 1], controls[:, 2 * k + 2]
        # Quadratic through (0, u0), (1/2, um), (1, u1).
        return (u0 * (2 * s - 1) * (s - 1) + um * 4 * s * (1 - s) + u1 * s * (2 * s - 1))
