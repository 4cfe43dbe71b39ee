"""A step's reward per robot with its named terms (highway-env's ``info["rewards"]``, per robot).

Each interface's ``reward`` returns a :class:`Reward`: the total (R,) and the terms (R, T) that sum to it,
in ``names`` order, so that a user can see which term cost a robot what. The engine adds the lost penalty
to the ``lost`` term where the interface has one, and the infos carry the terms (``reward_terms``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from swarm_region_env.kernels import LEARNER_TERMS, PAPER_TERMS


class Reward(NamedTuple):
    """One control period's reward per robot and its signed terms."""

    total: np.ndarray  # (R,)
    terms: np.ndarray  # (R, T): each term's share of total, columns in ``names`` order
    names: tuple[str, ...]

    @classmethod
    def unnamed(cls, total: np.ndarray) -> Reward:
        """A reward without named terms (an interface whose ``reward`` returns an array): one ``total`` term."""
        total = np.asarray(total, dtype=float)
        return cls(total, total[:, None].copy(), ("total",))

    def scaled(self, factor: float) -> Reward:
        """factor × the reward, term by term."""
        return Reward(factor * self.total, factor * self.terms, self.names)

    def shared(self, neighbors: np.ndarray, share: float) -> Reward:
        """The reward with ``share`` β of each robot's replaced by the mean of its neighbours': row i gets
        (1 − β) r_i + β mean_j r_j over the valid entries j of ``neighbors[i]`` (R, K_nb) rows, −1 empty, and
        keeps its own where it has none; term by term, so the terms still sum to the total."""
        if share == 0.0 or len(self.total) == 0:
            return self
        valid = neighbors >= 0
        count = valid.sum(axis=1)
        rows = np.where(valid, neighbors, 0)
        weight = valid / np.maximum(count, 1)[:, None]  # (R, K_nb): 1 / count on the valid slots, else 0
        own = np.where(count > 0, 1.0 - share, 1.0)

        def mix(x: np.ndarray) -> np.ndarray:  # (R,) or (R, T)
            flat = x.reshape(len(x), -1)
            out = own[:, None] * flat + share * np.einsum("rk,rkt->rt", weight, flat[rows])
            return out.reshape(x.shape)

        return Reward(mix(self.total), mix(self.terms), self.names)


__all__ = ["LEARNER_TERMS", "PAPER_TERMS", "Reward"]
