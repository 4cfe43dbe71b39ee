"""The state after a step, computed once and read by observations, rewards, infos and metrics.

:meth:`Observer.take` is the step's observation pass: from the bodies' positions and velocities and
the regions' states it computes, for every robot of every swarm, the region frame, the constraint
values and penalties, the neighbour table, the spacing pairs, the outside distance and the wall
vector, through the backend's kernels. Nothing reads a value another method wrote earlier.
Shapes: R robots (rows, ordered by swarm), K swarms, M constraints, K_nb neighbour slots.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_region_env.backend import Backend
from swarm_region_env.config import SwarmConfig
from swarm_region_env.motion import RegionMotion, RegionStates
from swarm_region_env.physics import World
from swarm_region_env.regions import Region


@dataclass(slots=True)
class Snapshot:
    """One state of K swarms (see the module docstring); units m, m/s, s. Read-only by contract,
    not frozen: a frozen dataclass's ``__init__`` sets each of these fields through
    ``object.__setattr__``, which costs a visible share of a step (docs/performance.md)."""

    region: RegionStates  # K regions at their swarms' times
    swarm: np.ndarray  # (R,) swarm of each row
    slot: np.ndarray  # (R,) k of robot_k within its swarm
    x: np.ndarray  # (R, 2) positions, each swarm's frame
    v: np.ndarray  # (R, 2) velocities
    rel: np.ndarray  # (R, 2) x − x_o
    y: np.ndarray  # (R, 2) region-frame positions C (x − x_o)
    f: np.ndarray  # (R, M) constraint values
    region_penalty: np.ndarray  # (R,) Σ_l k_l f_l⁺²
    neighbors: np.ndarray  # (R, K_nb) rows of the nearest robots of the same swarm, −1 empty
    neighbor_distance: np.ndarray  # (R, K_nb), inf empty
    spacing_pairs: np.ndarray  # (Q, 2) rows with ‖y_i − y_j‖ < r
    spacing_d2: np.ndarray  # (Q,) their ‖y_i − y_j‖²
    spacing_penalty: np.ndarray  # (R,) Σ_j k_ij g_ij⁺²
    outside: np.ndarray  # (R,) distance outside the region (world frame), 0 inside
    wall_vector: np.ndarray  # (R, 2) to the nearest wall point, 0 if none in range
    wall_distance: np.ndarray  # (R,) its length, the wall range if none
    contacts_robot: np.ndarray  # (R,) robot–robot contacts during the last step
    contacts_wall: np.ndarray  # (R,) robot–wall contacts during the last step
    # the paper interface's observation (R, D) where the compiled pass built it, else None; read-only,
    # so that every reader of the snapshot (the agents, the controller's paper_observations) sees the same
    # values and none can change them under another
    observation: np.ndarray | None = None

    @property
    def t(self) -> np.ndarray:
        """(K,) each swarm's time, s."""
        return self.region.t

    @property
    def num_rows(self) -> int:
        return len(self.swarm)

    def rows_of(self, k: int) -> slice:
        """The rows of swarm k (a contiguous block)."""
        lo, hi = np.searchsorted(self.swarm, [k, k + 1])
        return slice(int(lo), int(hi))


class Observer:
    """The observation pass of one scenario, set up once: :meth:`take` gives the :class:`Snapshot`
    of a world's robots (rows) of K swarms whose regions are at ``time`` (K,), s.

    The regions' states and the whole pass are one call of the backend's fused pass from pymunk's
    body records (the scenario's constants bound here, not per step), which hands back the pieces it
    gives way on: a swarm too sparse for the grid, spacing pairs beyond the sensed ones, regions
    without a closed-form outside distance. With ``paper_observation`` (the agents read the paper's
    interface) the call also builds that observation (:attr:`Snapshot.observation`).
    """

    def __init__(self, cfg: SwarmConfig, region: Region, motion: RegionMotion, backend: Backend,
                 paper_observation: bool = False) -> None:
        self.cfg, self.region, self.motion, self.backend = cfg, region, motion, backend
        self._fused = backend.fused_pass(cfg, region, motion, paper_observation)
        self._closed_form = region.closed_form is not None

    def take(self, time: np.ndarray, world: World, slot: np.ndarray, contacts_robot: np.ndarray,
             contacts_wall: np.ndarray) -> Snapshot:
        """Raises:
            NonFiniteState: a robot's position or velocity is not finite.
        """
        states, out, in_sensed, obs = self._fused(time, world)
        x, v, y, f, idx, dist, sensed = out.x, out.v, out.y, out.f, out.neighbors, out.neighbor_distance, out.sensed
        pairs, d2, spacing_pen, outside = out.spacing_pairs, out.spacing_d2, out.spacing_penalty, out.outside
        status = out.status
        if status >= 0:
            _check_finite(x, v)
        if status == -2 or not in_sensed or not self._closed_form:
            cfg, backend, swarm, K = self.cfg, self.backend, world.swarm, len(states)
            if status == -2:  # too sparse for the grid: the tree senses
                sensed, idx, dist = backend.sense(x, cfg.sensing.radius, cfg.sensing.k_neighbors, swarm, K)
            if status == -2 or not in_sensed:
                candidates = sensed if in_sensed else backend.pairs_within(y, cfg.spacing_radius, swarm, K)
                pairs, d2, spacing_pen = backend.spacing(candidates, y, cfg.spacing_radius, cfg.k_spacing)
            if not self._closed_form:
                outside = backend.outside(self.region, states.C_inv, swarm, y, f)
        if obs.shape[0]:
            obs.flags.writeable = False
        return Snapshot(states, world.swarm, slot, x, v, out.rel, y, f, out.region_penalty, idx, dist, pairs, d2,
                        spacing_pen, outside, out.wall_vector, out.wall_distance, contacts_robot, contacts_wall,
                        obs if obs.shape[0] else None)


def _check_finite(x: np.ndarray, v: np.ndarray) -> None:
    ok = np.isfinite(x).all(axis=1) & np.isfinite(v).all(axis=1)
    if not ok.all():
        raise NonFiniteState(int(np.flatnonzero(~ok)[0]))


class NonFiniteState(FloatingPointError):
    """A robot's position or velocity is not finite; ``row`` is the first such row (the caller
    names the robot, the step and what to change)."""

    def __init__(self, row: int) -> None:
        super().__init__(f"non-finite state at row {row}")
        self.row = row
