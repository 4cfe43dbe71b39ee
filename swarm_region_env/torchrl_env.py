"""A TorchRL ``EnvBase`` over :class:`~swarm_region_env.vector.SwarmVectorEnv`: batch size K, one agent
group ``robots`` of P slots (the optional ``torchrl`` extra).

    from swarm_region_env.torchrl_env import SwarmTorchEnv
    env = SwarmTorchEnv("level1_translating", num_swarms=32)
    td = env.rollout(100)                     # ("robots", "observation") is (100, 32, P, D) ...

Keys, as TorchRL's VMAS and PettingZoo wrappers lay out multi-agent data:
``("robots", "observation")`` (K, P, D), ``("robots", "action")`` (K, P, 2), ``("robots", "reward")``,
``("robots", "done" | "terminated" | "truncated")`` (K, P, 1), ``("robots", "mask")`` (K, P) (a
slot holds a robot), root ``done``/``terminated``/``truncated`` (K, 1) (the swarm's episode is
over) and ``state`` (K, S) for centralised critics (:mod:`swarm_region_env.global_state`, the layout
of the PettingZoo env's ``state()``). A swarm that is done waits for a
reset (TorchRL's collectors send ``_reset`` for it); actions of empty slots are ignored.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from swarm_region_env.arguments import checked_seed
from swarm_region_env.global_state import state_size
from swarm_region_env.vector import SwarmVectorEnv, make_vector

GROUP = "robots"


class SwarmTorchEnv(EnvBase):
    """K swarms of a scenario as a batched TorchRL env (see the module docstring).

    Args:
        scenario, num_swarms, overrides: as :func:`swarm_region_env.make_vector`.
        device: torch device of the tensors (the simulation runs on the CPU).
    """

    def __init__(self, scenario: str = "level1_translating", num_swarms: int = 16, device: str = "cpu",
                 **overrides: Any) -> None:
        self.vector: SwarmVectorEnv = make_vector(scenario, num_swarms, auto_reset=False, **overrides)
        K, P = num_swarms, self.vector.slots
        super().__init__(batch_size=torch.Size([K]), device=device)
        self.K, self.P = K, P
        obs = self.vector.single_observation_space
        act = self.vector.single_action_space
        self.state_dim = state_size(P)
        self.observation_spec = Composite(
            {GROUP: Composite(
                observation=Bounded(torch.as_tensor(obs.low).expand(K, P, -1),
                                    torch.as_tensor(obs.high).expand(K, P, -1), (K, P, obs.shape[0]),
                                    dtype=torch.float32, device=device),
                mask=Categorical(2, (K, P), dtype=torch.bool, device=device),
                shape=(K, P)),
             "state": Unbounded((K, self.state_dim), dtype=torch.float32, device=device)},
            shape=(K,))
        self.action_spec = Composite(
            {GROUP: Composite(action=Bounded(float(act.low[0]), float(act.high[0]), (K, P, 2), dtype=torch.float32,
                                             device=device), shape=(K, P))}, shape=(K,))
        self.reward_spec = Composite(
            {GROUP: Composite(reward=Unbounded((K, P, 1), dtype=torch.float32, device=device), shape=(K, P))},
            shape=(K,))
        done = {key: Categorical(2, (K, 1), dtype=torch.bool, device=device)
                for key in ("done", "terminated", "truncated")}
        agent_done = {key: Categorical(2, (K, P, 1), dtype=torch.bool, device=device)
                      for key in ("done", "terminated", "truncated")}
        self.done_spec = Composite({**done, GROUP: Composite(agent_done, shape=(K, P))}, shape=(K,))
        self._seed_value: int | None = None
        self._started = False  # the vector env has been reset once

    # ----- helpers ------------------------------------------------------------------------

    def _t(self, a: np.ndarray, *shape: int) -> torch.Tensor:
        return torch.as_tensor(np.asarray(a, dtype=np.float32).reshape(*shape), device=self.device)

    def _observation_td(self, obs: np.ndarray) -> dict:
        K, P = self.K, self.P
        group = TensorDict({"observation": self._t(obs, K, P, -1),
                            "mask": torch.as_tensor(self.vector.active.reshape(K, P), device=self.device)},
                           batch_size=(K, P), device=self.device)
        return {GROUP: group, "state": self._t(self.vector.state(), K, -1)}

    # ----- EnvBase ---------------------------------------------------------------------------

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        K, P = self.K, self.P
        which = None if tensordict is None else tensordict.get("_reset", None)
        if which is None or bool(which.all()) or not self._started:
            obs = self.vector.reset_arrays(seed=self._seed_value)
            self._seed_value, self._started = None, True
        else:
            swarms = np.flatnonzero(which.reshape(K).cpu().numpy())
            obs = self.vector.reset_swarms(swarms)
        zeros = torch.zeros((K, 1), dtype=torch.bool, device=self.device)
        zeros_a = torch.zeros((K, P, 1), dtype=torch.bool, device=self.device)
        data = self._observation_td(obs)
        data.update({"done": zeros, "terminated": zeros.clone(), "truncated": zeros.clone()})
        data[GROUP].update({"done": zeros_a, "terminated": zeros_a.clone(), "truncated": zeros_a.clone()})
        return TensorDict(data, batch_size=self.batch_size, device=self.device)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        K, P = self.K, self.P
        action = tensordict.get((GROUP, "action"), None)
        if action is None:
            raise KeyError(f"({GROUP!r}, 'action'): the tensordict has no actions; put ({K}, {P}, 2) there (a policy "
                           "writes them under env.action_key)")
        if tuple(action.shape) != (K, P, 2):
            raise ValueError(f"({GROUP!r}, 'action'): expected shape ({K}, {P}, 2), one action per robot slot of each "
                             f"swarm, got {tuple(action.shape)}")
        actions = action.detach().cpu().numpy().reshape(K * P, 2)
        out = self.vector.step_arrays(actions.astype(np.float64))
        term, trunc = out.terminated.reshape(K, P, 1), out.truncated.reshape(K, P, 1)
        done_swarm = self.vector.done.reshape(K, 1)  # a copy: torch.as_tensor would share a live array
        # a swarm is over when its time is up or every robot left; the robots that left are done too
        trunc_swarm = done_swarm & trunc.any(axis=1)
        data = self._observation_td(out.observations)
        data.update({"done": torch.as_tensor(done_swarm, device=self.device),
                     "terminated": torch.as_tensor(done_swarm & ~trunc_swarm, device=self.device),
                     "truncated": torch.as_tensor(trunc_swarm, device=self.device)})
        gone = ~out.active.reshape(K, P, 1)
        data[GROUP].update({"reward": self._t(out.rewards, K, P, 1),
                            "done": torch.as_tensor(term | trunc | gone | done_swarm[:, :, None], device=self.device),
                            "terminated": torch.as_tensor(term | (gone & ~trunc), device=self.device),
                            "truncated": torch.as_tensor(trunc, device=self.device)})
        return TensorDict(data, batch_size=self.batch_size, device=self.device)

    def _set_seed(self, seed: int | None):
        self._seed_value = checked_seed(seed)  # refused here, not at the next reset
        return seed
