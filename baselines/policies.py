"""Policies acting on the environment's array path: (N, D) observations in, (N, 2) actions out.

Every policy has ``reset(env, seed)`` (reads only what the scenario publishes: the config's
region, gains, spacing radius, action mode and u_max) and ``act(obs, agent_indices)``.
"""

from __future__ import annotations

import numpy as np

from swarm_region_env.env import SwarmRegionEnv


class Policy:
    """Interface shared by the analytic controller and the simple reference policies."""

    name = "policy"

    def reset(self, env: SwarmRegionEnv, seed: int | None = None) -> None:
        """Prepare for an episode of ``env`` (called after ``env.reset``)."""

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        """Actions (N, 2) in the env's action units for observations (N, D) of robots ``agent_indices`` (N,)."""
        raise TypeError(f"{type(self).__name__} must define act()")


class ZeroPolicy(Policy):
    """No force at all: the robots only coast and damp out."""

    name = "zero"

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        return np.zeros((obs.shape[0], 2))


class RandomPolicy(Policy):
    """Uniform random actions over the action box, from its own seeded generator."""

    name = "random"

    def reset(self, env: SwarmRegionEnv, seed: int | None = None) -> None:
        self._rng = np.random.default_rng(seed)
        space = env.action_space(env.possible_agents[0])
        self._low, self._high = space.low.astype(float), space.high.astype(float)

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        return self._rng.uniform(self._low, self._high, size=(obs.shape[0], 2))
