"""What agents observe and are rewarded with, one module per interface; the config's ``interface`` picks one.

An interface holds its observation layout and space and three functions of a
:class:`~swarm_region_env.snapshot.Snapshot`: ``observe(snap) -> (R, D)``,
``reward(snap, prev, forces) -> (R,)`` and ``lost(snap) -> (R,) bool`` (robots it ends).
A new interface is a new module here and a name in :data:`INTERFACES`; the engine does not change.
"""

from __future__ import annotations

from swarm_region_env.backend import NumpyBackend
from swarm_region_env.config import SwarmConfig
from swarm_region_env.interfaces.learner import LearnerInterface
from swarm_region_env.interfaces.paper import PaperInterface

INTERFACES = {"paper": PaperInterface, "learner": LearnerInterface}


def make_interface(cfg: SwarmConfig, backend: NumpyBackend) -> PaperInterface | LearnerInterface:
    """The interface the config names."""
    return INTERFACES[cfg.interface](cfg, backend)


__all__ = ["INTERFACES", "LearnerInterface", "PaperInterface", "make_interface"]
