"""K swarms' episode clocks, as one explicit value: the engine replaces it, never edits it in place."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np


class Tick(NamedTuple):
    """What one control period did to the clocks."""

    clock: Clocks  # the clocks after it
    time: np.ndarray  # (K,) each swarm's schedule time after it, s
    time_up: np.ndarray  # (K,) bool: live swarms that reached max_steps with it
    any_time_up: bool


@dataclass(frozen=True, slots=True)
class Clocks:
    """Schedule time t0 + steps · dt of K swarms, and which swarms' episodes are over.

    Attributes:
        t0: (K,) each episode's start on the schedule, s.
        steps: (K,) int64 control periods since it.
        done: (K,) bool, the episode ended (or none started): the clock no longer advances.
        dt: the control period, s.
        max_steps: the time limit, control periods.
    """

    t0: np.ndarray
    steps: np.ndarray
    done: np.ndarray
    dt: float
    max_steps: int

    @classmethod
    def stopped(cls, num_swarms: int, dt: float, max_steps: int) -> Clocks:
        """K clocks before any episode: all done."""
        return cls(np.zeros(num_swarms), np.zeros(num_swarms, dtype=np.int64), np.ones(num_swarms, dtype=bool),
                   float(dt), int(max_steps))

    @property
    def time(self) -> np.ndarray:
        """(K,) each swarm's schedule time, s."""
        return self.t0 + self.steps * self.dt

    def started(self, k: int, t0: float) -> Clocks:
        """Swarm k's clock at the start of a new episode at schedule time t0 (s)."""
        starts, steps, done = self.t0.copy(), self.steps.copy(), self.done.copy()
        starts[k], steps[k], done[k] = t0, 0, False
        return replace(self, t0=starts, steps=steps, done=done)

    def ended(self, ending: np.ndarray) -> Clocks:
        """The clocks with the swarms of ``ending`` (K,) bool done."""
        return replace(self, done=self.done | ending)

    def tick(self, backend) -> Tick:
        """One control period: every live swarm's clock advances by one step (``backend.tick``)."""
        steps, time, time_up, any_up = backend.tick(self.steps, self.done, self.t0, self.dt, self.max_steps)
        # the constructor, not dataclasses.replace: this runs every step, and replace inspects the fields each time
        return Tick(Clocks(self.t0, steps, self.done, self.dt, self.max_steps), time, time_up, any_up)
