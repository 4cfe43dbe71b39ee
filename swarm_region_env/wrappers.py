"""PettingZoo wrappers for libraries that need every agent in every step.

Robots leave (an event, or lost by a learner) and join during an episode, so the env's ``agents``
change, as PettingZoo's parallel API allows. Some libraries keep one slot per possible agent and
fill a slot whose agent is absent with placeholders of their own: AgileRL 2.58's vectorised env
writes NaN rewards and dones there, which its IPPO feeds into its advantages (every action then
becomes NaN). :func:`all_agents` gives such a library finite values instead: every possible agent
is in every step's dicts, an absent one (departed, or not yet joined) with a zero observation,
reward 0 and ``terminated`` True, so that no value is bootstrapped through it. This is SuperSuit's
"black death", but it ends the episode when the wrapped env does (SuperSuit 3.11's ``black_death_v3``
tests ``terminations & truncations`` and never ends an episode at the time limit).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pettingzoo.utils.wrappers import BaseParallelWrapper


class AllAgentsWrapper(BaseParallelWrapper):
    """Every possible agent in every step's dicts while the episode runs (see the module docstring).

    Infos: a present agent's own dict with ``"active": True``; an absent one's ``{"active": False}``.
    Actions: one per possible agent may be sent; those of absent agents are dropped, a name that is not
    a possible agent is a KeyError.
    """

    def __init__(self, env) -> None:
        super().__init__(env)
        self._blank = {a: self._zero_observation(a) for a in self.env.possible_agents}
        self._possible = frozenset(self.env.possible_agents)

    def _zero_observation(self, agent: str) -> np.ndarray:
        space = self.env.observation_space(agent)
        return np.clip(np.zeros(space.shape, dtype=space.dtype), space.low, space.high)

    def _fill(self, obs: dict[str, Any], infos: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
        full_obs, full_infos = {}, {}
        for agent in self.possible_agents:
            if agent in obs:
                full_obs[agent] = obs[agent]
                full_infos[agent] = {**infos.get(agent, {}), "active": True}
            else:
                full_obs[agent] = self._blank[agent].copy()
                full_infos[agent] = {"active": False}
        return full_obs, full_infos

    def reset(self, seed: int | None = None, options: dict | None = None):
        obs, infos = self.env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._fill(obs, infos)

    def step(self, actions: dict[str, Any]):
        unknown = [a for a in actions if a not in self._possible]
        if unknown:  # an absent agent's action is dropped; a name that is no agent is an error, as in the env
            raise KeyError(f"actions: unknown agents {unknown[:5]}; agents are robot_k in possible_agents")
        live = self.env.agents
        obs, rewards, terminated, truncated, infos = self.env.step({a: actions[a] for a in live if a in actions})
        over = not self.env.agents
        full_obs, full_infos = self._fill(obs, infos)
        full_rewards = {a: float(rewards.get(a, 0.0)) for a in self.possible_agents}
        full_terminated = {a: bool(terminated.get(a, True)) for a in self.possible_agents}
        full_truncated = {a: bool(truncated.get(a, over)) for a in self.possible_agents}
        if over:
            self.agents = []
        return full_obs, full_rewards, full_terminated, full_truncated, full_infos


def all_agents(env) -> AllAgentsWrapper:
    """``env`` (a PettingZoo parallel env) with every possible agent in every step; see :class:`AllAgentsWrapper`."""
    return AllAgentsWrapper(env)


__all__ = ["AllAgentsWrapper", "all_agents"]
