"""RLlib's multi-agent env over the PettingZoo parallel env, with robots that join (needs ``ray[rllib]``).

RLlib's own ``ParallelPettingZooEnv`` builds its spaces from ``env.agents`` at reset, so a robot
that joins later raises ``KeyError``; this subclass builds them over ``possible_agents``, keeps
``agents`` current, and ends the episode (``__all__``) once no agent is left.

    from ray.tune.registry import register_env
    from swarm_region_env.rllib_env import rllib_env
    register_env("swarm_region_v0", rllib_env)          # env_config: any swarm_region_v0 keyword
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

from swarm_region_env import swarm_region_v0


class SwarmRLlibEnv(ParallelPettingZooEnv):
    """:class:`ParallelPettingZooEnv` with spaces for every possible agent (robots may leave and join)."""

    def __init__(self, env: Any) -> None:
        super().__init__(env)
        self.possible_agents = list(env.possible_agents)
        self._agent_ids = set(self.possible_agents)
        self.agents = list(env.agents)
        self.observation_space = gym.spaces.Dict({a: env.observation_space(a) for a in self.possible_agents})
        self.action_space = gym.spaces.Dict({a: env.action_space(a) for a in self.possible_agents})

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        obs, info = super().reset(seed=seed, options=options)
        self.agents = list(self.par_env.agents)
        return obs, info

    def step(self, action_dict):
        obs, rew, term, trunc, infos = self.par_env.step(action_dict)
        self.agents = list(self.par_env.agents)
        over = not self.agents
        term["__all__"] = over and all(term.values())
        trunc["__all__"] = over and not term["__all__"]
        return obs, rew, term, trunc, infos


def rllib_env(env_config: dict) -> SwarmRLlibEnv:
    """What ``ray.tune.registry.register_env`` needs: the env from an ``env_config`` of swarm_region_v0 keywords."""
    return SwarmRLlibEnv(swarm_region_v0.parallel_env(**dict(env_config)))
