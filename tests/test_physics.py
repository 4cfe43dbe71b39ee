"""The pymunk world against the model M ẍ + β ẋ = u, walls and contacts."""

import numpy as np
import pytest

from swarm_region_env import make
from swarm_region_env.physics import World


def closed_form(t, M, beta, u, v0=0.0):
    """x(t), v(t) of M ẍ + β ẋ = u from rest at 0 (constant u)."""
    tau = M / beta
    v_inf = u / beta
    v = v_inf + (v0 - v_inf) * np.exp(-t / tau)
    x = v_inf * t + (v0 - v_inf) * tau * (1 - np.exp(-t / tau))
    return x, v


@pytest.mark.parametrize("M,beta", [(1.0, 0.5), (2.5, 0.2), (0.7, 3.0)])
def test_free_robot_follows_damped_point_mass(M, beta):
    dt, steps = 1e-3, 2000
    u = np.array([[1.5, -0.4]])
    world = World(np.zeros((1, 2)), np.array([M]), np.array([beta]), 0.05, [], dt)
    for _ in range(steps // 10):
        world.step(u, 10)
    x, v = world.read()
    xe, ve = closed_form(steps * dt, M, beta, u[0])
    # Semi-implicit Euler is first order: the error is O(dt) relative to the motion.
    np.testing.assert_allclose(v[0], ve, rtol=2 * dt / min(1.0, M / beta), atol=1e-9)
    np.testing.assert_allclose(x[0], xe, rtol=2 * dt / min(1.0, M / beta) + 1e-3, atol=1e-6)


def test_free_robot_matches_semi_implicit_euler_exactly():
    dt, M, beta = 1e-3, 1.3, 0.5
    u = np.array([0.8, 0.3])
    world = World(np.zeros((1, 2)), np.array([M]), np.array([beta]), 0.05, [], dt)
    x, v = np.zeros(2), np.zeros(2)
    for _ in range(500):
        world.step(u[None], 1)
        # Chipmunk moves bodies with the velocity they have, then applies the forces.
        x = x + dt * v
        v = v + dt * (u - beta * v) / M
    xw, vw = world.read()
    np.testing.assert_allclose(vw[0], v, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(xw[0], x, rtol=1e-12, atol=1e-15)


def test_damping_is_the_model_not_pymunk_global_damping():
    world = World(np.zeros((1, 2)), np.array([1.0]), np.array([0.0]), 0.05, [], 1e-3)
    world.step(np.array([[1.0, 0.0]]), 1000)
    _, v = world.read()
    np.testing.assert_allclose(v[0], [1.0, 0.0], rtol=1e-12)  # no damping at β = 0


def test_rows_survive_removal_and_addition():
    pos = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    world = World(pos, np.ones(4), np.full(4, 0.5), 0.05, [], 1e-3)
    world.remove(np.array([1]))
    world.add(np.array([9.0, 9.0]), 1.0, 0.5)
    x, _ = world.read()
    np.testing.assert_array_equal(x, [[0.0, 0.0], [2.0, 0.0], [3.0, 0.0], [9.0, 9.0]])
    world.step(np.array([[0, 0], [0, 0], [0, 0], [1.0, 0]]), 10)
    x, v = world.read()
    assert v[3, 0] > 0 and np.all(v[:3] == 0)


@pytest.mark.parametrize(
    "start,direction", [((7.5, 2.0), (1.0, 0.0)), ((7.5, 2.0), (1.0, 0.3)), ((8.5, 0.0), (0.0, 1.0))]
)
def test_robot_pushed_into_wall_at_u_max_never_enters_it(start, direction):
    env = make(num_robots=1, region={"radius": 0.5}, motion={"velocity": [0.0, 0.0]},
               start={"kind": "grid", "grid_center": list(start)}, u_max=200.0, obstacle={"kind": "door"})
    env.reset_arrays(seed=0)
    a = np.array([direction]) / np.linalg.norm(direction)
    touched, closest = 0, np.inf
    for _ in range(1000):
        res = env.step_arrays(a)
        x = env.positions
        assert not env.world.inside_walls(x).any()
        touched += int(res.infos["wall_contacts"][0] > 0)
        closest = min(closest, env.world.wall_vectors(x, 5.0)[1][0])
    assert touched > 100
    # The centre stays a radius from the wall up to the solver's penetration: a few mm
    # when it hits at tens of m/s (u_max / β is 400 m/s), under 1 mm while pressed on.
    radius = env.config.robot.radius
    assert closest > radius - 1e-2
    if direction != (1.0, 0.3):  # the sliding robot has left the wall's end by now
        assert env.world.wall_vectors(x, 5.0)[1][0] > radius - 1e-3


def test_robot_contacts_counted():
    world = World(np.array([[0.0, 0.0], [0.3, 0.0]]), np.ones(2), np.zeros(2), 0.05, [], 1e-3)
    total = 0
    for _ in range(400):
        c = world.step(np.array([[2.0, 0.0], [-2.0, 0.0]]), 1)
        total += c.new_robot_pairs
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
    a = World(pos, np.ones(30), np.full(30, 0.5), 0.05, [], 1e-3)
    b = World(pos[perm], np.ones(30), np.full(30, 0.5), 0.05, [], 1e-3)
    for _ in range(200):
        a.step(u, 1)
        b.step(u[perm], 1)
    np.testing.assert_array_equal(a.read()[0][perm], b.read()[0])
