"""swarm_region_v0: the versioned entry point, in the style of PettingZoo's own environments.

    from swarm_region_env import swarm_region_v0
    env = swarm_region_v0.parallel_env(scenario="door_circle", render_mode="rgb_array")
"""

from __future__ import annotations

from typing import Any

from pettingzoo.utils import wrappers
from pettingzoo.utils.conversions import parallel_to_aec

from swarm_region_env.env import SwarmRegionEnv


def parallel_env(**kwargs: Any) -> SwarmRegionEnv:
    """The parallel environment; keyword arguments as :class:`SwarmRegionEnv`."""
    return SwarmRegionEnv(**kwargs)


def raw_env(**kwargs: Any):
    """The AEC version of :func:`parallel_env`, without wrappers."""
    return parallel_to_aec(parallel_env(**kwargs))


def env(**kwargs: Any):
    """The AEC version with PettingZoo's usual wrappers (bounds assertion and order enforcing).

    The action space is continuous, so the clip wrapper of PettingZoo replaces
    assert-out-of-bounds: SB3-style policies emit unclipped Gaussian actions.
    """
    aec = raw_env(**kwargs)
    aec = wrappers.ClipOutOfBoundsWrapper(aec)
    return wrappers.OrderEnforcingWrapper(aec)


__all__ = ["env", "parallel_env", "raw_env"]
