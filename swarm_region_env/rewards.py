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


__all__ = ["LEARNER_TERMS", "PAPER_TERMS", "Reward"]
