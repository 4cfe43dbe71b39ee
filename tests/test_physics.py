"""The pymunk world against the model M ẍ + β ẋ = u, walls and contacts."""

import numpy as np
import pytest

from swarm_region_env import make
from swarm_region_env.physics import World
from tests import oracles


def closed_form(t, M, beta, u, v0=0.0):
    """x(t), v(t) of M ẍ + β ẋ = u from rest at 0 (constant u)."""
    tau = M / beta
    v_inf = u / beta
    v = v_inf + (v0 - v_inf) * np.exp(-t / tau)
    x = v_inf * t + (v0 - v_inf) * tau * (1 - np.exp(-t / tau))
    return x, v


def test_one_step_is_semi_implicit_euler():
    """x₁ = x₀ + dt·v₁ with v₁ = v₀ + dt·F/M: the position moves with the *new* velocity.
    pymunk's own order (explicit for a force set before the step) gives x₁ = 0.001 m here."""
    world = World.of(np.zeros((1, 2)), np.array([1.0]), np.array([0.0]), 0.05, [], 1e-3)
    world._bodies[0].velocity = (1.0, 0.0)
    world.step(np.array([[1000.0, 0.0]]), 1)
    x, v = world.read()
    np.testing.assert_allclose(v[0], [2.0, 0.0], rtol=1e-12)
    np.testing.assert_allclose(x[0], [0.002, 0.0], rtol=1e-12)


def _damped_error(M, beta, dt, t_end=2.0):
    u = np.array([[1.5, -0.4]])
    world = World.of(np.zeros((1, 2)), np.array([M]), np.array([beta]), 0.05, [], dt)
    world.step(u, round(t_end / dt))
    x, v = world.read()
    xe, ve = closed_form(t_end, M, beta, u[0])
    return np.abs(x[0] - xe).max() / np.abs(xe).max(), np.abs(v[0] - ve).max() / np.abs(ve).max()


@pytest.mark.parametrize("M,beta", [(1.0, 0.5), (2.5, 0.2), (0.7, 3.0)])
def test_free_robot_follows_damped_point_mass_to_first_order(M, beta):
    coarse, fine = _damped_error(M, beta, 2e-3), _damped_error(M, beta, 1e-3)
    # small, and halving with the step: the global error of a first-order method, O(dt)
    assert max(fine) < 2e-3 * max(1.0, beta / M)
    for c, f in zip(coarse, fine, strict=True):
        assert 1.8 < c / f < 2.2


def test_free_robot_matches_semi_implicit_euler_exactly():
    dt, M, beta = 1e-3, 1.3, 0.5
    u = np.array([0.8, 0.3])
    world = World.of(np.zeros((1, 2)), np.array([M]), np.array([beta]), 0.05, [], dt)
    x, v = np.zeros(2), np.zeros(2)
    for _ in range(500):
        world.step(u[None], 1)
        v = v + dt * (u - beta * v) / M
        x = x + dt * v
    xw, vw = world.read()
    np.testing.assert_allclose(vw[0], v, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(xw[0], x, rtol=1e-12, atol=1e-15)


def test_undamped_oscillator_energy_stays_bounded():
    """u = −k x set before each step, ω = 100 rad/s, 1 ms, 10⁴ steps (16 periods). Explicit Euler
    multiplies the energy by (1 + ω²dt²) per step, ×2·10⁴³ here; semi-implicit Euler keeps it
    within ωdt/2 of the start (it conserves a nearby quadratic form)."""
    k, dt = 1e4, 1e-3
    world = World.of(np.array([[1.0, 0.0]]), np.array([1.0]), np.array([0.0]), 0.05, [], dt)
    energy = []
    for _ in range(10_000):
        x, v = world.read()
        energy.append(0.5 * v[0] @ v[0] + 0.5 * k * x[0] @ x[0])
        world.step(-k * x, 1)
    energy = np.array(energy) / energy[0]
    omega_dt = np.sqrt(k) * dt
    assert energy.max() < 1 + omega_dt and energy.min() > 1 - omega_dt
    # and no drift: the last period's mean equals the first's
    period = round(2 * np.pi / omega_dt)
    assert abs(energy[-period:].mean() - energy[:period].mean()) < 1e-3


def test_damping_is_the_model_not_pymunk_global_damping():
    world = World.of(np.zeros((1, 2)), np.array([1.0]), np.array([0.0]), 0.05, [], 1e-3)
    world.step(np.array([[1.0, 0.0]]), 1000)
    _, v = world.read()
    np.testing.assert_allclose(v[0], [1.0, 0.0], rtol=1e-12)  # no damping at β = 0


def test_rows_survive_removal_and_addition():
    pos = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    world = World.of(pos, np.ones(4), np.full(4, 0.5), 0.05, [], 1e-3)
    world.remove(np.array([1]))
    world.add(0, np.array([9.0, 9.0]), 1.0, 0.5)
    x, _ = world.read()
    np.testing.assert_array_equal(x, [[0.0, 0.0], [2.0, 0.0], [3.0, 0.0], [9.0, 9.0]])
    world.step(np.array([[0, 0], [0, 0], [0, 0], [1.0, 0]]), 10)
    x, v = world.read()
    assert v[3, 0] > 0 and np.all(v[:3] == 0)


@pytest.mark.parametrize("dt", [1e-3, 2e-3])
@pytest.mark.parametrize(
    "start,direction", [((7.5, 2.0), (1.0, 0.0)), ((7.5, 2.0), (1.0, 0.3)), ((8.5, 0.0), (0.0, 1.0))]
)
def test_robot_pushed_into_wall_at_u_max_never_enters_it(start, direction, dt):
    env = make(num_robots=1, region={"radius": 0.5}, motion={"velocity": [0.0, 0.0]}, physics_dt=dt, substeps=1,
               start={"kind": "grid", "grid_center": list(start)}, action={"u_max": 200.0}, obstacle={"kind": "door"})
    env.reset_arrays(seed=0)
    a = np.array([direction]) / np.linalg.norm(direction)
    touched, closest, fastest = 0, np.inf, 0.0
    for _ in range(round(1.0 / dt)):
        res = env.step_arrays(a)
        _, distance = oracles.wall_vectors(env.positions, *env.world.wall_boxes, 5.0)  # 0 inside a wall
        assert (distance > 0).all()
        touched += int(res.infos["wall_contacts"][0] > 0)
        closest = min(closest, distance[0])
        fastest = max(fastest, np.linalg.norm(env.velocities))
    assert touched > 0.1 / dt
    # Semi-implicit Euler moves a body by v·dt before pymunk sees the contact: an impact sinks
    # in by at most the last step's travel, and a body pressed on by u rests u·dt²/(M·c) + slop
    # deep, c the overlap corrected per step (0.8 mm at 1 ms, 2.8 mm at 2 ms, for 200 N).
    cfg = env.config
    radius = cfg.robot.radius
    slop = cfg.physics.collision_slop
    assert closest > radius - fastest * dt - slop
    if direction != (1.0, 0.3):  # the sliding robot has left the wall's end by now
        pressed = cfg.action.u_max * dt**2 / (1.0 * cfg.physics.overlap_correction) + slop
        depth = radius - distance[0]  # at the last step
        assert depth < 1.05 * pressed
        if dt == 1e-3:
            assert depth < 1e-3


def test_robot_contacts_counted():
    world = World.of(np.array([[0.0, 0.0], [0.3, 0.0]]), np.ones(2), np.zeros(2), 0.05, [], 1e-3)
    total = 0
    for _ in range(400):
        c = world.step(np.array([[2.0, 0.0], [-2.0, 0.0]]), 1)
        total += int(c.new_robot_pairs.sum())
        if c.robot.any():
            assert c.robot.tolist() == [1, 1]
    assert total == 1
    x, _ = world.read()
    assert x[1, 0] - x[0, 0] > 0.1 - 2e-3  # bodies do not pass through each other


def test_relabelling_permutes_bodies_bit_identically():
    rng = np.random.default_rng(0)
    pos = rng.uniform(-1, 1, (30, 2))
    u = rng.uniform(-5, 5, (30, 2))
    perm = rng.permutation(30)
    a = World.of(pos, np.ones(30), np.full(30, 0.5), 0.05, [], 1e-3)
    b = World.of(pos[perm], np.ones(30), np.full(30, 0.5), 0.05, [], 1e-3)
    for _ in range(200):
        a.step(u, 1)
        b.step(u[perm], 1)
    np.testing.assert_array_equal(a.read()[0][perm], b.read()[0])
