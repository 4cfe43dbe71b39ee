"""Starts strictly inside the region, pairs at least the spacing the region allows, for any seed."""

import numpy as np
import pytest

from swarm_region_env import load_config, make
from swarm_region_env.motion import to_region_frame
from swarm_region_env.packing import capacity, hex_packing, min_pair_distance

SCENARIOS = ["door_circle", "door_square", "tunnel_ellipse", "tunnel_ring"]


@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("n", [10, 37, 100])
def test_env_starts_strictly_inside_with_the_spacing_the_region_allows(scenario, n):
    env = make(scenario, num_robots=n)
    cfg = env.config
    allowed = cfg.capacity_spacing * cfg.spacing_radius  # n ≤ capacity keeps at least this
    for seed in range(20):
        env.reset_arrays(seed=seed)
        y = to_region_frame(env.region_state, env.positions)
        assert env.region.values(y).max() <= 0.0, f"seed {seed}: a robot starts outside"
        assert min_pair_distance(y) >= min(allowed, cfg.spacing_radius) * (1 - 1e-9), f"seed {seed}"
        m = env.metrics()
        assert m["fraction_strictly_inside"] == 1.0 and m["max_outside_distance"] == 0.0


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_from_one_robot_to_the_capacity(scenario):
    cfg = load_config(scenario)
    region, r = cfg.region.build(), cfg.spacing_radius
    allowed = cfg.capacity_spacing * r
    for n in (1, 2, cfg.capacity):
        for seed in range(3):
            pts, floor = hex_packing(region, n, np.random.default_rng(seed), r, target=allowed)
            assert len(pts) == n and region.values(pts).max() <= 0.0
            assert floor >= allowed and min_pair_distance(pts) >= floor * (1 - 1e-12)
            if n <= 2:
                assert floor == r  # room to spare: robots never start closer than r
    assert capacity(region, allowed) == cfg.capacity


def test_spacing_floor_holds_after_jitter_and_seeds_differ():
    cfg = load_config("door_circle")
    region = cfg.region.build()
    a, fa = hex_packing(region, 100, np.random.default_rng(0), 0.3, jitter=0.3, target=0.27)
    b, _ = hex_packing(region, 100, np.random.default_rng(1), 0.3, jitter=0.3, target=0.27)
    assert min_pair_distance(a) >= fa * (1 - 1e-12) and not np.allclose(np.sort(a, axis=0), np.sort(b, axis=0))
    lattice, _ = hex_packing(region, 100, np.random.default_rng(0), 0.3, jitter=0.0, target=0.27)
    assert not np.allclose(np.sort(a, axis=0), np.sort(lattice, axis=0))  # the jitter moved some


def test_scaled_geometry_starts_inside_at_every_size():
    for n in (10, 20, 1000):
        env = make("door_circle", num_robots=n, scale_geometry=True)
        env.reset_arrays(seed=3)
        y = to_region_frame(env.region_state, env.positions)
        assert env.region.values(y).max() <= 0.0
        assert min_pair_distance(y) >= 0.9 * env.config.spacing_radius * (1 - 1e-9)
