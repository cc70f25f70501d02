"""Dynamics checks: energy conservation and the ground force against Newton's law."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from actuopt.config import load_config
from actuopt.model import GRAVITY
from actuopt.ocp.task import JumpTask
from actuopt.ocp.parameters import model_values

CASES = [("seed-1dof", 1), ("seed-2dof", 2), ("mini-cheetah-1dof", 1), ("mini-cheetah-2dof", 2)]


def _task(preset):
    return JumpTask(load_config(preset))


def _total_mass(task):
    leg = task.config.leg
    return leg.body_mass + leg.thigh_mass + leg.shank_mass


def _start(task, dof):
    p = task.parameters(9.0, 7.0 if dof == 2 else None)
    angles = [np.radians(50.0)] if dof == 1 else [np.radians(50.0), np.radians(125.0)]
    rates = [1.5] if dof == 1 else [1.5, -2.0]
    return p, np.array(angles + rates)


@pytest.mark.parametrize("preset, dof", CASES)
def test_energy_is_conserved_without_torque(preset, dof):
    task = _task(preset)
    model = task.model
    p, x0 = _start(task, dof)
    mp = model_values(p)
    zero = np.zeros(dof)

    def rhs(t, x):
        return np.concatenate([x[dof:], np.asarray(model.acceleration(x, zero, mp)).ravel()])

    def energy(x):
        q = np.concatenate([[0.0], x[:dof]])
        qd = np.concatenate([[0.0], x[dof:]])
        return float(model.energy(q, qd, mp))

    sol = solve_ivp(rhs, (0, 0.08), x0, rtol=1e-11, atol=1e-11, dense_output=True)
    energies = [energy(sol.sol(t)) for t in np.linspace(0, 0.08, 9)]
    assert np.ptp(energies) < 1e-7 * max(1.0, abs(energies[0]))
    # ...and a torque does change it (the check can fail).
    pushed = solve_ivp(lambda t, x: np.concatenate(
        [x[dof:], np.asarray(model.acceleration(x, np.ones(dof), mp)).ravel()]),
        (0, 0.08), x0, rtol=1e-11, atol=1e-11)
    assert abs(energy(pushed.y[:, -1]) - energies[0]) > 1e-3


@pytest.mark.parametrize("preset, dof", CASES)
def test_ground_force_holds_a_static_leg(preset, dof):
    """Hand calculation: a leg held still carries its whole weight, F = m*g."""
    task = _task(preset)
    model = task.model
    p, x0 = _start(task, dof)
    mp = model_values(p)
    x = x0.copy()
    x[dof:] = 0.0
    # The torques that hold the leg still: acceleration is linear in the torque.
    base = np.asarray(model.acceleration(x, np.zeros(dof), mp)).ravel()
    jac = np.column_stack([np.asarray(model.acceleration(x, e, mp)).ravel() - base
                           for e in np.eye(dof)])
    hold = np.linalg.solve(jac, -base)
    assert np.allclose(np.asarray(model.acceleration(x, hold, mp)).ravel(), 0, atol=1e-9)
    weight = _total_mass(task) * GRAVITY
    assert float(model.ground_force(x, hold, mp)) == pytest.approx(weight, rel=1e-9)


@pytest.mark.parametrize("preset, dof", CASES)
def test_ground_force_is_newtons_law_for_the_com(preset, dof):
    """F = m*(g + z_com'') in any state: the rail only pushes sideways."""
    task = _task(preset)
    model = task.model
    p, x = _start(task, dof)
    mp = model_values(p)
    u = np.linspace(3.0, -2.0, dof)
    accel = np.asarray(model.acceleration(x, u, mp)).ravel()
    h = 1e-6
    step = np.concatenate([x[dof:], accel])
    vz = [float(model.com(x + s * h * step, mp)[3]) for s in (-1, 1)]
    com_accel = (vz[1] - vz[0]) / (2 * h)
    expected = _total_mass(task) * (GRAVITY + com_accel)
    assert float(model.ground_force(x, u, mp)) == pytest.approx(expected, rel=1e-5)


def test_physical_knee_torque_reacts_on_the_thigh():
    physical = _task("mini-cheetah-2dof").model
    seed = _task("seed-2dof").model
    assert np.allclose(np.asarray(physical.actuation([2.0, 3.0])).ravel(), [-1.0, 3.0])
    assert np.allclose(np.asarray(seed.actuation([2.0, 3.0])).ravel(), [2.0, 3.0])
    # Physical knee speed is relative: shank rate minus thigh rate.
    assert np.allclose(np.asarray(physical.joint_speed([1, 2, 0.5, 2.0])).ravel(), [0.5, 1.5])


def test_reflected_rotor_inertia_grows_with_the_square_of_the_gear():
    task = _task("mini-cheetah-1dof")
    model = task.model
    q, qd = [0.0, 0.8], [0.0, 1.0]
    energies = []
    for gear in (5.0, 10.0):
        p = model_values(task.parameters(gear))
        energies.append(float(model.energy(q, qd, p)))
    rotor = task.motor.rotor_inertia
    assert energies[1] - energies[0] == pytest.approx(0.5 * rotor * (100 - 25), rel=1e-9)


@pytest.mark.parametrize("preset", ["seed-1dof", "mini-cheetah-2dof"])
def test_start_hip_height_of_the_config_is_the_model_geometry(preset):
    from actuopt.config import load_config
    from actuopt.ocp.task import JumpTask

    config = load_config(preset, overrides=["leg.initial_thigh_angle_deg=37"])
    task = JumpTask(config)
    p = task.parameters(5.0, 5.0 if task.dof == 2 else None)
    angles = task.start_state(p)[: task.dof]
    hip = float(task.model.heights(angles, task.unpack(p).model)[1])
    assert config.leg.start_hip_height() == pytest.approx(hip, rel=1e-12)


@pytest.mark.parametrize("preset, dof", CASES)
def test_compact_dynamics_equal_casadi_differentiation_of_the_energy(preset, dof):
    """The model's M and h (SymPy, compact form) against Euler-Lagrange applied to its
    own energy function by CasADi's automatic differentiation: two derivation paths."""
    import casadi as ca

    model = _task(preset).model
    q, qd, p = ca.SX.sym("q", dof + 1), ca.SX.sym("qd", dof + 1), ca.SX.sym("p", 12)
    total = model.energy(q, qd, p)
    potential = model.energy(q, ca.DM.zeros(dof + 1), p)
    kinetic = total - potential
    mass = ca.hessian(kinetic, qd)[0]
    bias = ca.jtimes(ca.mtimes(mass, qd), q, qd) - ca.gradient(kinetic, q) + ca.gradient(potential, q)
    reference = ca.Function("reference", [q, qd, p], [mass, bias])
    rng = np.random.default_rng(3)
    for _ in range(5):
        args = (rng.normal(size=dof + 1), rng.normal(size=dof + 1), rng.uniform(0.05, 2.0, 12))
        for ours, theirs in zip(model.full_dynamics(*args), reference(*args)):
            assert np.allclose(np.asarray(ours), np.asarray(theirs), rtol=1e-12, atol=1e-12)
        x = np.concatenate([args[0][1:], args[1][1:]])
        mass_aa, mass_ya = model.mass_matrix(x[:dof], args[2])
        full_mass = np.asarray(reference(np.r_[0.0, x[:dof]], np.r_[0.0, x[dof:]], args[2])[0])
        assert np.allclose(np.asarray(mass_aa), full_mass[1:, 1:], rtol=1e-12, atol=1e-12)
        assert np.allclose(np.asarray(mass_ya).ravel(), full_mass[0, 1:], rtol=1e-12, atol=1e-12)


def test_compact_dynamics_keep_the_hessian_short():
    """The reason for the compact form: the seed 1DoF program's Lagrangian Hessian is a
    few hundred operations per node (CasADi's own derivation gave 2400)."""
    from actuopt.problem.jump import transcription_for

    tr = transcription_for(load_config("seed-1dof"))
    operations = tr._solvers.get("warm").get_function("nlp_hess_l").n_instructions()
    assert operations < 500 * tr.intervals


def test_a_model_read_from_the_disk_cache_is_the_derived_one(tmp_path, monkeypatch):
    """The cache (model/cache.py) stores the derived CasADi functions whole: read back,
    every function gives the derived one's numbers exactly; a cache turned off stores
    nothing."""
    import dataclasses

    import casadi as ca

    from actuopt.model.cache import cache_folder, model_key
    from actuopt.model.leg import LegModel, build_leg_model

    monkeypatch.setenv("ACTUOPT_CACHE", str(tmp_path))
    derived = build_leg_model(1, "physical")  # derives and stores
    assert [p.name for p in tmp_path.iterdir()] == [model_key(1, "physical")]
    loaded = build_leg_model(1, "physical")  # read back
    rng = np.random.default_rng(3)
    for field in dataclasses.fields(LegModel):
        if field.type != "ca.Function":
            continue
        ours, theirs = getattr(derived, field.name), getattr(loaded, field.name)
        inputs = [ca.DM(rng.uniform(0.1, 1.0, ours.size_in(i))) for i in range(ours.n_in())]
        for a, b in zip(ours(*inputs) if ours.n_out() > 1 else [ours(*inputs)],
                        theirs(*inputs) if theirs.n_out() > 1 else [theirs(*inputs)]):
            assert np.array_equal(np.asarray(a), np.asarray(b)), field.name
    assert loaded is not derived
    monkeypatch.setenv("ACTUOPT_CACHE", "off")
    assert cache_folder() is None  # derived every time, stored nowhere
    assert model_key(1, "physical") != model_key(1, "seed") != model_key(2, "physical")
