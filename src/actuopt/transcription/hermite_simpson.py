"""Hermite-Simpson collocation (separated form): fourth-order accurate states.

Torques sit at the nodes and are linear in between (a free midpoint torque lets the
optimizer chatter between nodes on bang-bang arcs). Motor limits, joint limits, ground
clearance and ``F >= 0`` hold at the interval midpoints too.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from actuopt.transcription.base import Transcription


class HermiteSimpson(Transcription):
    name = "hermite_simpson"

    def control_fractions(self):
        return self.node_fractions()

    def force_fractions(self):
        nodes = self.node_fractions()
        both = np.empty(2 * self.intervals + 1)
        both[0::2], both[1::2] = nodes, 0.5 * (nodes[:-1] + nodes[1:])
        return both

    def add_dynamics(self):
        x, u = self.states, self.controls
        u_nodes, u_mid = u, 0.5 * (u[:, :-1] + u[:, 1:])
        slope = self.vector_field(x, u_nodes)
        h = ca.repmat(self.steps, x.shape[0], 1)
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
        grid = self.node_fractions() * stance_time
        t = np.atleast_1d(np.asarray(t, float))
        return np.vstack([np.interp(t, grid, row) for row in controls])
