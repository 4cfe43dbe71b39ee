"""swarm-region-env: a PettingZoo benchmark of dynamic region following for robot swarms
(Hou, Cheah and Slotine, ICRA 2009)."""

from __future__ import annotations

from typing import Any

from swarm_region_env.config import SwarmConfig, add_scenario_dir, list_scenarios, load_config
from swarm_region_env.env import StepResult, SwarmRegionEnv
from swarm_region_env.errors import ConfigError, NonFiniteStateError, SwarmRegionError
from swarm_region_env.vector import SwarmVectorEnv, VectorStep, make_vector

__version__ = "0.1.0"


def make(scenario: str = "door_circle", **kwargs: Any) -> SwarmRegionEnv:
    """Build the parallel environment for a scenario; same keywords as ``swarm_region_v0.parallel_env``."""
    return SwarmRegionEnv(scenario=scenario, **kwargs)


__all__ = [
    "ConfigError",
    "NonFiniteStateError",
    "StepResult",
    "SwarmConfig",
    "SwarmRegionEnv",
    "SwarmRegionError",
    "SwarmVectorEnv",
    "VectorStep",
    "add_scenario_dir",
    "list_scenarios",
    "load_config",
    "make",
    "make_vector",
]


def _register_with_pettingzoo() -> None:
    """Register ``swarm_region/swarm_region-v0`` in PettingZoo's registry where the installed version has one."""
    try:
        from pettingzoo import aec_registry, parallel_registry, register
    except ImportError:
        return
    env_id = "swarm_region/swarm_region-v0"
    if env_id not in parallel_registry:
        register("parallel", env_id, entry_point="swarm_region_env.swarm_region_v0:parallel_env")
    if env_id not in aec_registry:
        register("aec", env_id, entry_point="swarm_region_env.swarm_region_v0:env")


_register_with_pettingzoo()


GYMNASIUM_ID = "swarm_region/SwarmRegion-v0"


def _register_with_gymnasium() -> None:
    """Register :data:`GYMNASIUM_ID` for ``gymnasium.make_vec``: its ``num_envs`` robot slots are whole swarms
    (:func:`vector.make_vec`), so it has a vector entry point only (a single robot is no environment)."""
    import gymnasium

    if GYMNASIUM_ID not in gymnasium.registry:
        gymnasium.register(GYMNASIUM_ID, entry_point=None, vector_entry_point="swarm_region_env.vector:make_vec")


_register_with_gymnasium()
