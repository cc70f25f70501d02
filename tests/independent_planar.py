"""A second derivation of the planar floating base, by recursive Newton-Euler in NumPy.

Nothing here comes from ``actuopt.model.planar``: the chain (body, hip, thigh, knee,
shank, foot) is walked forward for the accelerations of every link, then backward for
the wrenches each joint passes on, and the generalized forces are the moments about
each joint (and the total force and moment on the body). With ``qdd = 0`` and gravity
they are the bias ``h``; with ``qd = 0``, no gravity and ``qdd = e_k`` they are the mass
matrix's column ``k``. Conventions (stated in the model's docstring, re-implemented
here): a link's direction in the world is ``-(cos(pitch + th), sin(pitch + th))``, angles
grow counter-clockwise, the hip at ``(hip_x, hip_z)`` in the body frame, the hip torque
between body and thigh, the knee torque between thigh and shank, rotor energy
``0.5 Jr (g w)**2`` with ``w`` the joint speed.
"""

from __future__ import annotations

import numpy as np

G = 9.81


def cross(w: float, r: np.ndarray) -> np.ndarray:
    """The planar ``w e_y x r`` for a counter-clockwise rate ``w``."""
    return w * np.array([-r[1], r[0]])


def moment(r: np.ndarray, f: np.ndarray) -> float:
    return float(r[0] * f[1] - r[1] * f[0])


class NewtonEulerBase:
    """The floating base with ``legs`` legs; ``values`` maps the model's parameter names
    (``body_mass``, ``thigh_length_0``, ...) to numbers."""

    def __init__(self, legs: int, values: dict):
        self.legs, self.v = legs, values
        self.n = 3 + 2 * legs

    def leg(self, i, name):
        return self.v[f"{name}_{i}"]

    def _walk(self, q, qd, qdd):
        """Positions, velocities and accelerations of every point, and every body's
        (mass, CoM position, CoM acceleration, inertia, angular acceleration)."""
        origin = np.array(q[:2], float)
        pitch, rate, accel = q[2], qd[2], qdd[2]
        rot = np.array([[np.cos(pitch), -np.sin(pitch)], [np.sin(pitch), np.cos(pitch)]])
        a_origin = np.array(qdd[:2], float)
        v_origin = np.array(qd[:2], float)
        bodies = [(self.v["body_mass"], origin, v_origin, a_origin,
                   self.v["body_pitch_inertia"], rate, accel)]
        legs = []
        for i in range(self.legs):
            r = rot @ np.array([self.leg(i, "hip_x"), self.leg(i, "hip_z")])
            hip, v_hip = origin + r, v_origin + cross(rate, r)
            a_hip = a_origin + cross(accel, r) - rate**2 * r
            joints = {"hip": (hip, v_hip, a_hip)}
            start = (hip, v_hip, a_hip)
            for j, (link, end) in enumerate((("thigh", "knee"), ("shank", "foot"))):
                angle = pitch + q[3 + 2 * i + j]
                w, dw = rate + qd[3 + 2 * i + j], accel + qdd[3 + 2 * i + j]
                direction = -np.array([np.cos(angle), np.sin(angle)])
                p0, v0, a0 = start

                def at(length):
                    rr = length * direction
                    return p0 + rr, v0 + cross(w, rr), a0 + cross(dw, rr) - w**2 * rr

                com = at(self.leg(i, f"{link}_com"))
                bodies.append((self.leg(i, f"{link}_mass"), com[0], com[1], com[2],
                               self.leg(i, f"{link}_inertia"), w, dw))
                start = at(self.leg(i, f"{link}_length"))
                joints[end] = start
            legs.append(joints)
        return bodies, legs

    def generalized_forces(self, q, qd, qdd, gravity=True) -> np.ndarray:
        """``M qdd + h`` (with gravity) by the backward pass."""
        bodies, legs = self._walk(q, qd, qdd)
        g = np.array([0.0, G if gravity else 0.0])
        forces = [(m * (a + g), inertia * dw, p) for m, p, _, a, inertia, _, dw in bodies]
        out = np.zeros(self.n)
        origin = np.asarray(q[:2], float)
        for f, n_c, p in forces:
            out[:2] += f
            out[2] += n_c + moment(p - origin, f)
        for i, joints in enumerate(legs):
            (f_t, n_t, p_t), (f_s, n_s, p_s) = forces[1 + 2 * i], forces[2 + 2 * i]
            hip, knee = joints["hip"][0], joints["knee"][0]
            shank_about_knee = n_s + moment(p_s - knee, f_s)
            out[4 + 2 * i] = shank_about_knee
            # The shank's direction is measured from the body, so th1 only carries it along.
            out[3 + 2 * i] = n_t + moment(p_t - hip, f_t) + moment(knee - hip, f_s)
            g1, g2 = self.leg(i, "hip_ratio"), self.leg(i, "knee_ratio")
            jr = self.leg(i, "rotor_inertia")
            hip_acc = qdd[3 + 2 * i]
            knee_acc = qdd[4 + 2 * i] - qdd[3 + 2 * i]
            out[3 + 2 * i] += jr * g1**2 * hip_acc - jr * g2**2 * knee_acc
            out[4 + 2 * i] += jr * g2**2 * knee_acc
        return out

    def mass_matrix(self, q) -> np.ndarray:
        zero = np.zeros(self.n)
        return np.column_stack([self.generalized_forces(q, zero, np.eye(self.n)[k], gravity=False)
                                for k in range(self.n)])

    def bias(self, q, qd) -> np.ndarray:
        return self.generalized_forces(q, qd, np.zeros(self.n))

    def feet(self, q, qd, qdd=None):
        """Each foot's position, velocity and acceleration."""
        qdd = np.zeros(self.n) if qdd is None else qdd
        _, legs = self._walk(q, qd, qdd)
        return [joints["foot"] for joints in legs]

    def foot_jacobian(self, q) -> np.ndarray:
        """Rows x, z of each foot: its velocity under each unit rate."""
        zero = np.zeros(self.n)
        columns = [np.concatenate([f[1] for f in self.feet(q, np.eye(self.n)[k], zero)])
                   for k in range(self.n)]
        return np.column_stack(columns)

    def foot_bias(self, q, qd) -> np.ndarray:
        return np.concatenate([f[2] for f in self.feet(q, qd)])

    def momentum(self, q, qd):
        """(px, pz, angular momentum about the CoM, pitch inertia about the CoM)."""
        bodies, _ = self._walk(q, qd, np.zeros(self.n))
        total = sum(b[0] for b in bodies)
        com = sum(b[0] * b[1] for b in bodies) / total
        p = sum(b[0] * b[2] for b in bodies)
        v_com = p / total
        angular = sum(m * moment(r - com, v - v_com) + inertia * w
                      for m, r, v, _, inertia, w, _ in bodies)
        inertia = sum(m * float(np.sum((r - com) ** 2)) + i for m, r, _, _, i, _, _ in bodies)
        return np.array([p[0], p[1], angular, inertia]), com


def random_values(legs: int, rng) -> dict:
    """Parameters unlike any preset's, each leg its own (a value taken from the wrong leg
    or a preset built into a formula shows)."""
    from actuopt.model.planar import planar_parameters

    names = planar_parameters(legs)
    values = {name: float(rng.uniform(0.05, 0.6)) for name in names}
    for name in names:
        if name.startswith(("hip_x", "hip_z")):
            values[name] = float(rng.uniform(-0.2, 0.2))
        if "inertia" in name:
            values[name] = float(rng.uniform(1e-4, 5e-2))
        if "ratio" in name:
            values[name] = float(rng.uniform(2, 12))
    return values


def parameter_vector(legs: int, values: dict) -> np.ndarray:
    """The model's parameter vector of ``values`` (a :func:`random_values` draw)."""
    from actuopt.model.planar import planar_parameters

    return np.array([values[k] for k in planar_parameters(legs)])
