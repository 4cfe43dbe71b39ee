"""Permutation-invariant policy inputs for Stable-Baselines3: Deep Sets, and one round of graph attention,
over the neighbour slots.

The learner's observation holds the robot's own fields and K neighbour slots (relative position,
relative velocity, a mask; :func:`swarm_region_env.interfaces.learner.learner_layout`). An MLP over
the flat vector reads slot k as "the k-th nearest" and learns the density of the swarm it was
trained on. :class:`NeighborSetExtractor` instead encodes every occupied slot with one shared
network φ and pools the codes (mean and max over the occupied slots), so the features do not
depend on the slots' order or on how many are occupied (Zaheer et al. 2017, "Deep Sets"; the mean
embedding of Hüttenrauch et al., JMLR 2019). The robot's own fields are passed on beside the pooled
code, and SB3's MLP (``net_arch``) runs on top.

The mask must reach the extractor as 0/1: train it without observation normalisation
(``normalize_obs: false``; the learner's observation is already of order one and bounded).
"""

from __future__ import annotations

import math

import gymnasium
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from swarm_region_env.interfaces.learner import learner_layout

# the learner's own (non-neighbour) fields and each neighbour slot's, in layout order
OWN_FIELDS = ("position", "velocity", "outside", "phase", "wall_vector", "wall_distance")
SLOT_FEATURES = 5  # relative position (2), relative velocity (2), mask (1)


def own_size(k: int = 1) -> int:
    """How many values the robot's own fields take (13)."""
    return sum(math.prod(learner_layout(k)[f][1]) for f in OWN_FIELDS)


def slots_of(observation_size: int) -> int:
    """K, the neighbour slots of a learner observation of this size (13 own values + 5 per slot)."""
    k, rest = divmod(observation_size - own_size(), SLOT_FEATURES)
    if rest or k < 1:
        raise ValueError(f"observation size {observation_size} is not a learner observation (13 + 5·K values)")
    return k


class NeighborSetExtractor(BaseFeaturesExtractor):
    """Own fields (13) ⊕ mean and max over occupied slots of φ(slot) (2 × ``hidden``): 13 + 2·hidden features.

    Args:
        observation_space: the learner interface's Box (13 + 5K,).
        hidden: width of φ's layers and of the code.
        layers: φ's depth (Linear + Tanh each).
    """

    def __init__(self, observation_space: gymnasium.spaces.Box, hidden: int = 64, layers: int = 2) -> None:
        size = int(observation_space.shape[0])
        k = slots_of(size)
        super().__init__(observation_space, features_dim=own_size(k) + 2 * hidden)
        layout = learner_layout(k)
        own_index = torch.cat([torch.arange(layout[f][0].start, layout[f][0].stop) for f in OWN_FIELDS])
        self.register_buffer("own_index", own_index, persistent=False)
        self.k = k
        self.positions = layout["neighbor_position"][0]
        self.velocities = layout["neighbor_velocity"][0]
        self.mask = layout["neighbor_mask"][0]
        blocks, width = [], SLOT_FEATURES
        for _ in range(layers):
            blocks += [nn.Linear(width, hidden), nn.Tanh()]
            width = hidden
        self.phi = nn.Sequential(*blocks)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        n = observations.shape[0]
        own = observations.index_select(1, self.own_index)
        pos = observations[:, self.positions].reshape(n, self.k, 2)
        vel = observations[:, self.velocities].reshape(n, self.k, 2)
        mask = (observations[:, self.mask] > 0.5).to(observations.dtype)  # (n, K)
        codes = self.phi(torch.cat([pos, vel, mask[..., None]], dim=-1))  # (n, K, hidden)
        weights = mask[..., None]
        count = weights.sum(dim=1).clamp(min=1.0)
        mean = (codes * weights).sum(dim=1) / count
        # empty slots never win the max; a robot with no neighbour gets zeros
        masked = codes.masked_fill(weights == 0, float("-inf")).amax(dim=1)
        maximum = torch.where(torch.isfinite(masked), masked, torch.zeros_like(masked))
        return torch.cat([own, mean, maximum], dim=1)


class NeighborGraphExtractor(NeighborSetExtractor):
    """One round of message passing over the robot's neighbour graph (a graph-attention layer on the star
    of edges the observation holds): the robot's own fields are embedded, h_i = ψ(own); each occupied slot j
    sends m_ij = φ(h_i ⊕ slot_j), weighted by a softmax over the occupied slots of a learned score a(m_ij);
    the features are h_i ⊕ Σ_j α_ij m_ij ⊕ max_j m_ij (3·``hidden``).

    A robot observes only its own neighbours, so one hop is what a per-robot policy can compute; what it
    adds to Deep Sets is messages conditioned on the receiver (where it stands in the region, how fast the
    region turns) and attention, as GNN swarm policies use (Gama et al. 2020; Khan et al. 2019).

    Args:
        observation_space: the learner interface's Box (13 + 5K,).
        hidden: the width of ψ, φ and the messages.
        layers: φ's depth (Linear + Tanh each).
    """

    def __init__(self, observation_space: gymnasium.spaces.Box, hidden: int = 64, layers: int = 2) -> None:
        super().__init__(observation_space, hidden, layers)
        self._features_dim = 3 * hidden
        own = own_size(self.k)
        self.psi = nn.Sequential(nn.Linear(own, hidden), nn.Tanh())
        blocks, width = [], hidden + SLOT_FEATURES
        for _ in range(layers):
            blocks += [nn.Linear(width, hidden), nn.Tanh()]
            width = hidden
        self.phi = nn.Sequential(*blocks)
        self.score = nn.Linear(hidden, 1)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        n = observations.shape[0]
        h = self.psi(observations.index_select(1, self.own_index))  # (n, hidden)
        pos = observations[:, self.positions].reshape(n, self.k, 2)
        vel = observations[:, self.velocities].reshape(n, self.k, 2)
        mask = observations[:, self.mask] > 0.5  # (n, K)
        slots = torch.cat([pos, vel, mask[..., None].to(observations.dtype)], dim=-1)
        messages = self.phi(torch.cat([h[:, None, :].expand(n, self.k, h.shape[1]), slots], dim=-1))
        scores = self.score(messages).squeeze(-1).masked_fill(~mask, float("-inf"))
        alpha = torch.softmax(scores, dim=1)
        alpha = torch.where(mask, alpha, torch.zeros_like(alpha))  # a robot with no neighbour: all-NaN rows → 0
        pooled = (alpha[..., None] * messages).sum(dim=1)
        masked = messages.masked_fill(~mask[..., None], float("-inf")).amax(dim=1)
        maximum = torch.where(torch.isfinite(masked), masked, torch.zeros_like(masked))
        return torch.cat([h, pooled, maximum], dim=1)


EXTRACTORS = {"flat": None, "neighbor_set": NeighborSetExtractor, "neighbor_graph": NeighborGraphExtractor}

__all__ = ["EXTRACTORS", "NeighborGraphExtractor", "NeighborSetExtractor", "slots_of"]
