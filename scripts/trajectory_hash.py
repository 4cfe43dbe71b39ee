"""SHA-256 of controlled trajectories at fixed seeds: the check that a refactor changed no number.

    python scripts/trajectory_hash.py            # one line per case: name, digest

Each case steps the analytic controller (or fixed random actions) 300 times and hashes positions,
velocities, observations and rewards after every step. ``door_square_numpy`` runs the engine and the
controller on the numpy references of tests/oracles.py. ``learner_levels`` steps the PettingZoo dict
API of the five levels at N = 10 and 100 with random actions in 1.2× the box (so the clip is in it),
a robot leaving and one joining on level 3, and hashes observations, rewards, both flags and the infos;
``vector`` does the same through ``make_vector``'s Gymnasium step and ``step_arrays`` on levels 1 and 3.
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import sys
import tempfile
from pathlib import Path

# Compile every kernel afresh: numba's on-disk cache does not see a change in a callee defined in another
# file, so a kernel cached before the change can run with its callee's old code (or a mix) and give other
# numbers. A digest is only worth taking from a fresh compile.
if "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="trajectory_hash_numba_")
    atexit.register(shutil.rmtree, os.environ["NUMBA_CACHE_DIR"], True)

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


LEVELS = ("level0_static", "level1_translating", "level2_scaling", "level3_door", "level4_tunnel")
EVENTS = [{"time": 0.2, "kind": "leave", "robot": 3}, {"time": 0.4, "kind": "join", "position": [0.0, 0.1]}]


def _update(h, *arrays) -> None:
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())


def learner_digest(steps: int = 40) -> str:
    from swarm_region_env import swarm_region_v0

    h = hashlib.sha256()
    for level in LEVELS:
        for n in (10, 100):
            env = swarm_region_v0.parallel_env(scenario=level, num_robots=n,
                                               events=EVENTS if level == "level3_door" else [])
            obs, _ = env.reset(seed=n)
            rng = np.random.default_rng(n)
            for _ in range(steps):
                acts = {a: rng.uniform(-1.2, 1.2, 2) for a in env.agents}
                obs, rew, term, trunc, infos = env.step(acts)
                for a in sorted(obs):
                    _update(h, obs[a], np.float64(rew[a]), np.bool_(term[a]), np.bool_(trunc[a]))
                    _update(h, *(np.float64(v) for k, v in sorted(infos[a].items()) if np.isscalar(v)))
            env.close()
    return h.hexdigest()


def vector_digest(steps: int = 40) -> str:
    from swarm_region_env import make_vector

    h = hashlib.sha256()
    for level in ("level1_translating", "level3_door"):
        venv = make_vector(level, num_swarms=3, num_robots=10, events=EVENTS, autoreset_mode="SameStep")
        venv.reset(seed=7)
        rng = np.random.default_rng(7)
        for i in range(2 * steps):
            a = rng.uniform(-1.2, 1.2, (venv.num_envs, 2))
            if i < steps:
                obs, rew, term, trunc, infos = venv.step(a)
                _update(h, obs, rew, term, trunc, *(np.asarray(infos[k]) for k in sorted(infos)
                                                    if not k.startswith("_") and np.asarray(infos[k]).dtype != object))
            else:
                res = venv.step_arrays(a)
                _update(h, res.observations, res.rewards, res.terminated, res.truncated, res.active,
                        *(res.infos[k] for k in sorted(res.infos)))
        venv.close()
    return h.hexdigest()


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
    print("learner_levels", learner_digest(), flush=True)
    print("vector", vector_digest(), flush=True)
