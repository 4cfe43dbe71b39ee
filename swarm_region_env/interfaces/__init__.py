"""What agents observe and are rewarded with, one module per interface; the config's ``interface`` picks one.

An interface is a class implementing :class:`Interface` (its settings model, its observation layout
and space, and functions of a :class:`~swarm_region_env.snapshot.Snapshot`: ``observe``, ``reward``,
``potential``, ``lost``), registered by name in :data:`INTERFACES` (:func:`register_interface`). The
config's ``interface`` is the union of the registered settings models, tagged by ``name``
(``interface: {name: learner, clip: 4.0}``, or the bare name for the defaults): the registry is the
union's one list. The engine reads only the protocol: a new interface, with settings or without, is a
new module and its registration line; neither the engine nor the config changes.
"""

from __future__ import annotations

from typing import ClassVar, Literal, Protocol, runtime_checkable

import gymnasium
import numpy as np
from pydantic import create_model

from swarm_region_env.backend import Backend
from swarm_region_env.config import InterfaceSettings, SwarmConfig
from swarm_region_env.interfaces.learner import LearnerInterface
from swarm_region_env.interfaces.paper import PaperInterface
from swarm_region_env.registry import INTERFACES
from swarm_region_env.rewards import Reward


@runtime_checkable
class Interface(Protocol):
    """What the engine needs of an interface. ``R`` is the number of robot rows of a step, ``D`` ``size``."""

    name: str
    Settings: ClassVar[type[InterfaceSettings]]  # its member of the config's interface union; cfg.interface is one
    layout: dict[str, tuple[slice, tuple[int, ...]]]  # field → (slice of the observation, its shape)
    size: int  # D
    observation_space: gymnasium.spaces.Box  # one robot's, (D,) float32
    can_lose: bool  # lost() may be True; when False the engine skips the check
    lost_penalty: float  # paid once by a lost robot
    # The snapshot's compiled pass computes the observation array itself (the paper interface's, which
    # the controller reads); otherwise observe() builds it from the snapshot's fields.
    fused_observation: bool
    # reward() is the paper's cost, so the info's paper_reward is a copy of it instead of a second pass.
    reward_is_paper: bool

    def __init__(self, cfg: SwarmConfig, backend: Backend) -> None: ...

    def observe(self, snap) -> np.ndarray:
        """(R, D) float observations of the snapshot's robots."""

    def potential(self, snap) -> np.ndarray:
        """(R,) the shaping potential Φ (zeros when the interface has no shaping)."""

    def reward(self, snap, prev_potential: np.ndarray | None, forces: np.ndarray) -> Reward | np.ndarray:
        """Each robot's reward for the control period that ended at the snapshot: a :class:`Reward` (the total
        (R,) and its named terms), or the total alone (R,) (then the infos' terms are one ``total``)."""

    def lost(self, snap) -> np.ndarray:
        """(R,) bool: robots the interface ends (terminated) at the snapshot."""


INTERFACES.update(paper=PaperInterface, learner=LearnerInterface)


def register_interface(name: str, cls: type[Interface]) -> None:
    """Make ``interface: <name>`` select ``cls`` (a class implementing :class:`Interface`).

    ``cls.Settings``, a subclass of :class:`~swarm_region_env.config.InterfaceSettings` whose ``name``
    is ``Literal[<name>]``, validates the interface's settings. A class that does not define one gets
    its parent's settings under its own name (a subclass of :class:`LearnerInterface` takes the
    learner's), or none (its config is ``{name: <name>}``)."""
    missing = [a for a in ("observe", "reward", "lost", "potential") if not callable(getattr(cls, a, None))]
    if missing:
        raise TypeError(f"{cls.__name__} does not implement the Interface protocol: missing {', '.join(missing)}")
    settings = cls.__dict__.get("Settings")
    base = getattr(cls, "Settings", InterfaceSettings)
    if settings is None and isinstance(base, type) and issubclass(base, InterfaceSettings):
        settings = create_model("Settings", __base__=base, __module__=cls.__module__, name=(Literal[name], name))
        settings.__qualname__ = f"{cls.__qualname__}.Settings"  # where pickle finds it
    if not (isinstance(settings, type) and issubclass(settings, InterfaceSettings)
            and settings.model_fields["name"].default == name):
        raise TypeError(f"{cls.__name__}.Settings must subclass InterfaceSettings with name: Literal[{name!r}] = "
                        f"{name!r}")
    cls.Settings = settings
    INTERFACES[name] = cls


def make_interface(cfg: SwarmConfig, backend: Backend) -> Interface:
    """The interface the config names."""
    return INTERFACES[cfg.interface.name](cfg, backend)


__all__ = ["INTERFACES", "Interface", "LearnerInterface", "PaperInterface", "make_interface", "register_interface"]
