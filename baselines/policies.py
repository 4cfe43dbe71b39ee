"""Policies acting on the environment's array path: (N, D) observations in, (N, 2) actions out.

Every policy has ``reset(env, seed)`` (it reads only what the scenario publishes: the config's
region, gains, spacing radius, action settings), ``act(obs, agent_indices)`` and, optionally,
``diagnostics(env)``: values the rollout records at each step (the analytic controller's ‖s‖, ‖Δε‖,
V and θ̂; none for the others).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from baselines.analytic import AnalyticController, ReferenceVelocityPolicy
from baselines.external import is_external, load_policy
from baselines.learned import LearnedPolicy
from baselines.policy import Policy
from baselines.tuned import LevelPeriodTunedController, TunedController, TunedVelocityPolicy
from swarm_region_env.errors import UsageError


class ZeroPolicy(Policy):
    """No action at all: forces of zero (the robots coast and damp out), or zero commanded velocity."""

    name = "zero"

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        return np.zeros((obs.shape[0], 2))


class RandomPolicy(Policy):
    """Uniform random actions over the action box, from its own seeded generator."""

    name = "random"

    def reset(self, env, seed: int | None = None) -> None:
        self._rng = np.random.default_rng(seed)
        space = env.action_space(env.possible_agents[0])
        self._low, self._high = space.low.astype(float), space.high.astype(float)

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        return self._rng.uniform(self._low, self._high, size=(obs.shape[0], 2))


POLICIES = ("analytic", "analytic-tuned", "analytic-tuned@level", "analytic-velocity", "analytic-velocity-tuned",
            "zero", "random")


def make_policy(name: str) -> Policy:
    """A built-in policy by name (:data:`POLICIES`; the ``-tuned`` ones read the gains tuned for the episode's
    level and size, :mod:`baselines.tuned`), or a saved model (a path to a .zip).

    Raises:
        UsageError: (a ValueError) an unknown name or a missing model file.
    """
    if name == "analytic":
        return AnalyticController()
    if name == "analytic-tuned":
        return TunedController()
    if name == "analytic-tuned@level":
        return LevelPeriodTunedController()
    if name == "analytic-velocity":
        return ReferenceVelocityPolicy()
    if name == "analytic-velocity-tuned":
        return TunedVelocityPolicy()
    if name == "zero":
        return ZeroPolicy()
    if name == "random":
        return RandomPolicy()
    if is_external(name):
        return load_policy(name)
    if name.endswith(".zip"):
        if not Path(name).is_file():
            raise UsageError(f"model file {name!r} not found")
        return LearnedPolicy.load(name)
    raise UsageError(f"unknown policy {name!r}; allowed: {', '.join(POLICIES)}, a saved model .zip, a torch module "
                     "(.pt, .pth, .ts) or an outside policy MODULE:ATTR / file.py:ATTR")
