"""SHA-256 of controlled trajectories at fixed seeds: the check that a refactor changed no number.

    python scripts/trajectory_hash.py            # one line per case: name, digest

Each case steps the analytic controller (or fixed random actions) 300 times and hashes positions,
velocities, observations and rewards after every step. ``door_square_numpy`` runs the engine and the
controller on the numpy references of tests/oracles.py.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.analytic import AnalyticController
from swarm_region_env import make
from tests import oracles  # noqa: F401 (registers kernels: numpy, the references of door_square_numpy)

CASES = {
    "robust_30": ("door_circle", {"num_robots": 30, "region": {"radius": 0.9}, "robot": {"mass": [0.8, 1.2]}}, 11),
    "door_circle": ("door_circle", {}, 0),
    "door_square_numpy": ("door_square", {"kernels": "numpy"}, 1),
    "tunnel_ring": ("tunnel_ring", {}, 2),
    "events": ("tunnel_ellipse", {"num_robots": 40, "events": [
        {"time": 0.1, "kind": "leave", "robot": 3}, {"time": 0.2, "kind": "join", "position": [0.0, 0.5]}]}, 3),
    "random_actions": ("door_circle", {"num_robots": 20, "scale_geometry": True}, 4),
}


def digest(scenario: str, overrides: dict, seed: int, steps: int = 300) -> str:
    env = make(scenario, **overrides)
    obs = env.reset_arrays(seed=seed)
    ctrl = AnalyticController()
    ctrl.reset(env)
    rng = np.random.default_rng(seed)
    h = hashlib.sha256()
    for _ in range(steps):
        if not env.agents:
            break
        if scenario == "door_circle" and overrides.get("scale_geometry"):
            action = rng.uniform(-1, 1, (len(env.agents), 2))
        else:
            action = ctrl.act(obs, env.agent_indices)
        res = env.step_arrays(action)
        obs = res.observations[~res.terminated]
        for a in (env.positions, env.velocities, res.observations, res.rewards):
            h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


if __name__ == "__main__":
    for name, (scenario, overrides, seed) in CASES.items():
        print(name, digest(scenario, overrides, seed), flush=True)
