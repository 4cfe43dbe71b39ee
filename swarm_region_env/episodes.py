"""K swarms' episode bookkeeping as one object beside the clocks (:mod:`swarm_region_env.clock`): what
each episode has earned and lost so far, and the events still to come. The step adds to it (the returns
in place, through the ``account`` kernel, and the lost count); a swarm's new episode starts its row
afresh (:meth:`Episodes.start`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_region_env.config import EventConfig


@dataclass
class Episodes:
    """The episode of each of K swarms, with P robot slots each.

    Attributes:
        returns: (K, P) each slot's return of the interface's reward this episode.
        paper_returns: (K, P) the same of the paper's reward.
        lost: (K,) robots lost this episode (float, as the metrics divide by it).
        joined: (K,) int64 robots joined this episode; join j takes slot num_robots + j.
        next_event: (K,) the time of the earliest pending event, s (inf: none).
        pending: per swarm, its events not yet applied, by time.
        join_params: per swarm, the (mass, damping) of each join, drawn when the episode started.
        final: per swarm, the final state's full metrics once its episode ended, else None.
    """

    returns: np.ndarray
    paper_returns: np.ndarray
    lost: np.ndarray
    joined: np.ndarray
    next_event: np.ndarray
    pending: list[list[EventConfig]]
    join_params: list[list[tuple[float, float]]]
    final: list[dict[str, float] | None]

    @classmethod
    def empty(cls, num_swarms: int, slots: int) -> Episodes:
        """K swarms before any episode: nothing earned, nothing pending."""
        K = num_swarms
        return cls(np.zeros((K, slots)), np.zeros((K, slots)), np.zeros(K), np.zeros(K, dtype=np.int64),
                   np.full(K, np.inf), [[] for _ in range(K)], [[] for _ in range(K)], [None] * K)

    def start(self, k: int, events: list[EventConfig], join_params: list[tuple[float, float]]) -> None:
        """Swarm k's row at the start of a new episode with these events and the joins' parameters."""
        self.pending[k] = sorted(events, key=lambda e: e.time)
        self.next_event[k] = self.pending[k][0].time if self.pending[k] else np.inf
        self.join_params[k] = join_params
        self.joined[k] = 0
        self.lost[k] = 0.0
        self.returns[k] = 0.0
        self.paper_returns[k] = 0.0
        self.final[k] = None

    def due(self, k: int, kind: str, time: float) -> list[EventConfig]:
        """Swarm k's pending events of ``kind`` ("leave" or "join") due at ``time`` (s), taken off its list."""
        t = time + 1e-9
        due = [e for e in self.pending[k] if e.kind == kind and e.time <= t]
        if due:
            self.pending[k] = [e for e in self.pending[k] if e not in due]
            self.next_event[k] = min((e.time for e in self.pending[k]), default=np.inf)
        return due

    def next_join(self, k: int) -> tuple[int, float, float]:
        """Swarm k's next join, counted as joined: its index j among the joins, its mass and damping."""
        j = int(self.joined[k])
        mass, damping = self.join_params[k][j]
        self.joined[k] += 1
        return j, mass, damping

    def took_part(self, k: int, num_robots: int) -> int:
        """How many robots swarm k's episode has had: the ``num_robots`` it started with and those joined."""
        return num_robots + int(self.joined[k])
