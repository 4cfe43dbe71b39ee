"""The step's phases' named results: what each phase of :meth:`core.SwarmBatch.step` hands the next.

    act → integrate → tick → events (:class:`Arrivals`) → observe → reward (:class:`Paid`)
        → account (:class:`Ends`) → view (:class:`CoreStep`)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from swarm_region_env.physics import Contacts
from swarm_region_env.rewards import Reward

INFO_KEYS = ("region_violation", "spacing_violation", "contacts", "wall_contacts", "inside", "outside_distance",
             "paper_reward")


@dataclass
class CoreStep:
    """One step of the core; rows are the robots acted on plus any that joined, before any left."""

    swarm: np.ndarray  # (R,) swarm of each row
    slot: np.ndarray  # (R,) robot index within the swarm
    observations: np.ndarray  # (R, D) float64: a robot that stays sees the swarm without those that left
    rewards: np.ndarray  # (R,)
    terminated: np.ndarray  # (R,) bool: the robot left (an event) or was lost
    truncated: np.ndarray  # (R,) bool: the swarm's time is up
    lost: np.ndarray  # (R,) bool: terminated because it was lost
    ended: np.ndarray  # (K,) bool: the swarm's episode ended in this step
    infos: dict[str, np.ndarray] = field(default_factory=dict)  # per-row columns, INFO_KEYS
    any_left: bool = False  # terminated.any()
    any_ended: bool = False  # ended.any()
    any_truncated: bool = False  # truncated.any()


class Arrivals(NamedTuple):
    """What the events phase did."""

    acted: np.ndarray | None  # (R,) bool: the rows that were there before this step's joins (None: no join)
    leaving: np.ndarray | None  # (R,) bool: the robots whose leave is due now (None: no event due)

    def spread(self, contacts: Contacts, potential: np.ndarray | None) -> tuple[Contacts, np.ndarray | None]:
        """The integration's per-row contacts and forces and Φ before the step, on the rows after the joins
        (zeros for the robots that joined)."""
        if self.acted is None:
            return contacts, potential
        acted = self.acted
        forces = spread(contacts.mean_force, acted)
        contacts = Contacts(spread(contacts.robot, acted), spread(contacts.wall, acted), contacts.new_robot_pairs,
                            contacts.new_wall_hits, forces)
        return contacts, None if potential is None else spread(potential, acted)


NO_ARRIVALS = Arrivals(None, None)


class Paid(NamedTuple):
    """What the reward phase decided."""

    reward: Reward  # the interface's reward (the lost penalty in it) and its terms
    paper: np.ndarray  # (R,) the paper's cost, negated
    lost: np.ndarray  # (R,) bool: robots the interface ended
    leaving: np.ndarray  # (R,) bool: robots that leave in this step (their leave was due, or they were lost)
    any_leaving: bool


class Ends(NamedTuple):
    """What the account phase decided."""

    truncated: np.ndarray  # (R,) bool
    ended: np.ndarray  # (K,) bool: the swarm's episode ended in this step
    any_ended: bool
    any_truncated: bool
    contacts: np.ndarray  # (R,) contacts of each robot with robots and walls
    inside: np.ndarray  # (R,) bool: within the inside tolerance


def spread(values: np.ndarray, acted: np.ndarray) -> np.ndarray:
    """Rows of ``values`` placed at the True entries of ``acted`` (R_new,), zeros elsewhere."""
    out = np.zeros((len(acted), *values.shape[1:]), dtype=values.dtype)
    out[acted] = values
    return out
