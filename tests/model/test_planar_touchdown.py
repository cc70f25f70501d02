"""The free body's held flight and its feet's rigid impact (``model/planar_touchdown.py``)
against the conservation laws, at random states, both layouts: after the impact the
sticking feet are at rest; the linear momentum changes by the feet's impulses and the
angular momentum by their moments; the kinetic energy (the model's own, not the mass
matrix) falls by the closed form; in the held flight the momenta stay constant."""

import numpy as np
import pytest

from actuopt.model import GRAVITY
from actuopt.model.planar import build_planar_model
from actuopt.model.planar_touchdown import (feet_impact, flight_duration, held_flight,
                                           landing_impact)

from independent_planar import parameter_vector, random_values

SAMPLES = 10


def kinetic(model, q, qd, mp) -> float:
    return float(model.energy(q, qd, mp)) - float(model.energy(q, 0 * qd, mp))


def cross(r, p):  # the planar cross product of (x, z) vectors, the model's pitch sense
    return r[..., 0] * p[..., 1] - r[..., 1] * p[..., 0]


@pytest.mark.parametrize("legs", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_the_feet_impact_keeps_the_conservation_laws(legs):
    rng = np.random.default_rng(7 + legs)
    model = build_planar_model(legs)
    n = model.n_coordinates
    for _ in range(SAMPLES):
        values = random_values(legs, rng)
        mp = parameter_vector(legs, values)
        q, qd = rng.uniform(-1.5, 1.5, n), rng.uniform(-3, 3, n)
        out = feet_impact(model, q, qd, mp)
        after = out["rates_after"]
        assert np.abs(np.asarray(model.foot_jacobian(q, mp)) @ after).max() < 1e-9
        before_m, after_m = (np.asarray(model.momentum(q, v, mp)).ravel() for v in (qd, after))
        total = out["impulse"].sum(axis=0)
        assert after_m[:2] - before_m[:2] == pytest.approx(total, abs=1e-9 * max(1, abs(total).max()))
        com = np.asarray(model.com(q, qd, mp)).ravel()[:2]
        feet = np.asarray(model.points(q, mp))[:, 2::3][:, :legs].T  # each foot's (x, z)
        turned = cross(feet - com, out["impulse"]).sum()  # the impulses' moment about the CoM
        assert after_m[2] - before_m[2] == pytest.approx(turned, abs=1e-9 * max(1.0, abs(turned)))
        lost = kinetic(model, q, qd, mp) - kinetic(model, q, after, mp)
        assert lost == pytest.approx(out["energy_lost"], rel=1e-9, abs=1e-12)
        assert lost >= -1e-12


def test_the_held_flight_keeps_its_momenta_and_its_parabola():
    rng = np.random.default_rng(3)
    model = build_planar_model(1)
    values = random_values(1, rng)
    mp = parameter_vector(1, values)
    q = rng.uniform(-1, 1, model.n_coordinates)
    qd = rng.uniform(-2, 2, model.n_coordinates)
    qd[1] = 3.0 + abs(qd[1])  # upward
    com = np.asarray(model.com(q, qd, mp)).ravel()
    duration = flight_duration(model, q, qd, mp)
    assert duration > 0
    start = np.asarray(model.momentum(q, qd, mp)).ravel()
    for s in (0.0, duration / 3, duration):
        pose, rates = held_flight(model, q, qd, mp, s)
        assert np.all(rates[3:] == 0)
        here = np.asarray(model.com(pose, rates, mp)).ravel()
        assert here[:2] == pytest.approx([com[0] + com[2] * s,
                                          com[1] + com[3] * s - GRAVITY * s**2 / 2], abs=1e-12)
        assert here[2:] == pytest.approx([com[2], com[3] - GRAVITY * s], abs=1e-12)
        moment = np.asarray(model.momentum(pose, rates, mp)).ravel()
        # The held pose keeps its angular momentum and pitch inertia about the CoM.
        assert moment[3] == pytest.approx(start[3], rel=1e-9)
        assert moment[2] == pytest.approx(start[2], rel=1e-9)
    assert flight_duration(model, q, qd * np.array([1, -1] + [1] * (len(qd) - 2)), mp) == 0.0


@pytest.mark.parametrize("legs", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_a_foot_that_cannot_stick_slides_on_its_cone(legs):
    """Where the sticking impulse leaves a foot's cone, that foot slides: its vertical
    velocity goes to zero, its impulse lies on the cone's edge against its slip, the
    momenta change by the impulses, and the impact still loses energy."""
    rng = np.random.default_rng(11 + legs)
    model = build_planar_model(legs)
    n, mu, seen = model.n_coordinates, 0.3, 0
    for _ in range(40):
        values = random_values(legs, rng)
        mp = parameter_vector(legs, values)
        q, qd = rng.uniform(-1.5, 1.5, n), rng.uniform(-3, 3, n)
        out = landing_impact(model, q, qd, mp, mu)
        if not out["sliding"].any() or np.any(out["impulse"][:, 1] < 0):
            continue
        seen += 1
        velocity = (np.asarray(model.foot_jacobian(q, mp)) @ out["rates_after"]).reshape(-1, 2)
        before = (np.asarray(model.foot_jacobian(q, mp)) @ qd).reshape(-1, 2)
        for foot, slides in enumerate(out["sliding"]):
            assert abs(velocity[foot, 1]) < 1e-9
            px, pz = out["impulse"][foot]
            if slides:
                assert px == pytest.approx(-np.sign(before[foot, 0]) * mu * pz, abs=1e-12)
            else:
                assert abs(velocity[foot, 0]) < 1e-9
        change = np.asarray(model.momentum(q, out["rates_after"], mp)).ravel()[:2] - \
            np.asarray(model.momentum(q, qd, mp)).ravel()[:2]
        assert change == pytest.approx(out["impulse"].sum(axis=0), abs=1e-9)
        lost = kinetic(model, q, qd, mp) - kinetic(model, q, out["rates_after"], mp)
        assert lost == pytest.approx(out["energy_lost"], rel=1e-9, abs=1e-12)
        assert lost >= -1e-12
    assert seen >= 3  # the draw holds sliding feet
