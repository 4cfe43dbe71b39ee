"""Many swarms in one step as fixed rows of arrays: :class:`SwarmArrays` (the array env under
:class:`~swarm_region_env.vector.SwarmVectorEnv`, and what the SB3 and TorchRL adapters step).

K independent swarms of one scenario, each with its own seed and start phase, stepped as one
array program (:class:`core.SwarmBatch`: one pymunk space, one batched body read and write per
physics step, one neighbour kernel over all robots with a swarm index). Rows are fixed: K swarms
× P slots (P = ``num_robots`` plus joining robots), swarm-major, so row ``k·P + i`` is robot_i of
swarm k. A slot whose robot has left, or has not joined yet, is inactive: its observation and
reward are zero and its action is ignored.

    venv = make_vector("door_circle", num_swarms=64, num_robots=10, scale_geometry=True)
    obs = venv.reset_arrays(seed=0)                    # (K·P, D); swarm k is seeded with seed + k·P
    out = venv.step_arrays(np.zeros((venv.num_rows, 2)))

A swarm whose episode ends (its time is up, or every robot left) is reset at once by default
(``auto_reset``): that step returns its new episode's first observations, its last ones in
``final_observations``, and its episode summary in ``summaries``. Nothing here knows Gymnasium's
autoreset modes: :mod:`swarm_region_env.vector` builds them on this.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import gymnasium
import numpy as np

from swarm_region_env import actions as act
from swarm_region_env.arguments import checked_options, checked_seed
from swarm_region_env.config import SwarmConfig
from swarm_region_env.core import SwarmBatch


@dataclass
class VectorStep:
    """One step of every swarm; arrays over the K·P rows unless said."""

    observations: np.ndarray  # (K·P, D) float64: the next observation (a reset swarm's first)
    rewards: np.ndarray  # (K·P,)
    terminated: np.ndarray  # (K·P,) bool: the robot left or was lost in this step
    truncated: np.ndarray  # (K·P,) bool: its swarm's time ran out in this step
    active: np.ndarray  # (K·P,) bool: the row holds a robot in ``observations``
    done_rows: np.ndarray  # (Q,) int: the rows done (terminated or truncated) in this step
    done_observations: np.ndarray  # (Q, D): their last observations
    ended: np.ndarray  # (K,) bool: the swarm's episode ended in this step
    summaries: dict[int, dict[str, Any]] = field(default_factory=dict)  # ended swarm → episode summary
    infos: dict[str, np.ndarray] = field(default_factory=dict)  # per-row columns (:data:`core.INFO_KEYS`)

    @cached_property
    def final_observations(self) -> np.ndarray:
        """(K·P, D): the last observation of the rows done in this step, zeros elsewhere (built when read:
        most steps end nothing, and zeroing every row each step would be a large share of the step)."""
        out = np.zeros_like(self.observations)
        out[self.done_rows] = self.done_observations
        return out


class SwarmArrays:
    """K swarms of one scenario as fixed rows (see the module docstring).

    Args:
        config: the validated scenario. num_swarms: K. auto_reset: :meth:`step_arrays` resets a swarm when
            its episode ends.
    """

    def __init__(self, config: SwarmConfig, num_swarms: int, auto_reset: bool = True) -> None:
        if not isinstance(auto_reset, (bool, np.bool_)):
            raise TypeError(f"auto_reset: expected True or False, got {auto_reset!r}")
        self.config = config
        self.core = SwarmBatch(config, num_swarms)
        self.num_swarms = num_swarms
        self.slots = self.core.slots
        self.num_rows = num_swarms * self.slots
        self.auto_reset = auto_reset
        self.single_observation_space: gymnasium.spaces.Box = self.core.interface.observation_space
        self.single_action_space: gymnasium.spaces.Box = act.space(config.action)
        self.obs_dim = self.single_observation_space.shape[0]
        self._active = np.zeros(self.num_rows, dtype=bool)
        self._all_active = False

    def _rows(self) -> np.ndarray:
        """The global row (k·P + slot) of each core row."""
        return self.core.world.swarm * self.slots + self.core.slot

    def _scatter(self, values: np.ndarray, rows: np.ndarray) -> np.ndarray:
        out = np.zeros((self.num_rows, *values.shape[1:]), dtype=values.dtype)
        out[rows] = values
        return out

    def reset_arrays(self, seed: int | list[int | None] | None = None, options: dict | None = None) -> np.ndarray:
        """Every swarm at the start of an episode; observations (K·P, D) float64.

        Args:
            seed: an int: swarm k is seeded with ``seed + k·P`` (the index of its first row); one seed per
                slot (K·P, Gymnasium's one per sub-environment): swarm k takes its first slot's,
                ``seed[k·P]``; None continues each swarm's generator.

        Raises:
            ValueError: a seed that is not an int ≥ 0 or None, or a list of the wrong length (nothing is reset).
        """
        checked_options(options)  # no key of its own: Gymnasium's rule, unknown keys are ignored
        obs = self.core.reset(self._swarm_seeds(seed))
        rows = self._rows()
        self._set_active(self._scatter(np.ones(len(rows), dtype=bool), rows))
        return self._scatter(obs, rows)

    def _swarm_seeds(self, seed: int | list[int | None] | None) -> list[int | None] | None:
        """Each swarm's seed from :meth:`reset_arrays`' ``seed`` (checked); None to continue the generators."""
        if isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != self.num_rows:
                raise ValueError(f"seed: expected one seed per sub-environment ({self.num_rows}), got {len(seed)}")
            return [checked_seed(seed[k * self.slots], f"seed[{k * self.slots}]") for k in range(self.num_swarms)]
        seed = checked_seed(seed)
        return None if seed is None else [seed + k * self.slots for k in range(self.num_swarms)]

    def reset_swarms(self, swarms: np.ndarray, seeds: list[int | None] | None = None) -> np.ndarray:
        """New episodes for these swarms only (TorchRL's partial reset); observations (K·P, D)."""
        self.core.reset_swarms(np.asarray(swarms, dtype=int), seeds)
        return self._observe_all()

    def _observe_all(self) -> np.ndarray:
        rows = self._rows()
        self._set_active(self._scatter(np.ones(len(rows), dtype=bool), rows))
        return self._scatter(self.core.interface.observe(self.core.snapshot), rows)

    @property
    def active(self) -> np.ndarray:
        """(K·P,) bool: rows holding a robot now."""
        return self._active.copy()

    @property
    def done(self) -> np.ndarray:
        """(K,) bool: swarms whose episode is over and not yet reset (only without auto_reset)."""
        return self.core.done.copy()

    @property
    def view(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max), m: a box holding a swarm's region over the episode and the walls."""
        return self.core.view

    @property
    def state_space(self) -> gymnasium.spaces.Box:
        """Box (S,) float32 holding each swarm's row of :meth:`state`."""
        return self.core.state_space

    def state(self) -> np.ndarray:
        """(K, S) float32: each swarm's global state for centralised critics, in
        :mod:`swarm_region_env.global_state`'s layout (the PettingZoo env's ``state()`` per swarm); each row
        in :attr:`state_space`."""
        if self.core.snapshot is None:
            raise RuntimeError("state() before reset_arrays(): call reset_arrays() or reset() first")
        return self.core.global_state()

    def step_arrays(self, actions: np.ndarray) -> VectorStep:
        """Act for one control period: actions (K·P, 2), rows of inactive slots ignored.

        Raises:
            ValueError: wrong shape, non-numeric or non-finite actions of active rows (state untouched).
        """
        return self._step(np.asarray(actions), self.auto_reset)

    def _checked_shape(self, a: np.ndarray) -> None:
        if a.shape != (self.num_rows, 2):
            raise ValueError(f"actions: expected shape ({self.num_rows}, 2) (K·P = {self.num_swarms}·{self.slots} "
                             f"rows, one 2-D action each), got {a.shape}")

    def _step(self, a: np.ndarray, reset_ended: bool) -> VectorStep:
        core = self.core
        if core.world is None:
            raise RuntimeError("step before reset_arrays(): call reset_arrays() first")
        self._checked_shape(a)
        if np.all(core.done):
            raise RuntimeError("every swarm's episode is over: call reset_arrays() or reset_swarms()")
        rows_before = self._rows()
        dense = len(rows_before) == self.num_rows  # every slot holds a robot, in row order
        if not dense:
            a = a[rows_before]
        if a.dtype.kind in "fiu" and not (dense and self._all_active):
            a = a.astype(float)
            a[~self._active[rows_before]] = 0.0  # inactive rows: ignored, whatever they hold
        res = core.step(a)
        rows = res.swarm * self.slots + res.slot
        # rows are sorted and unique: all of them present means the identity, and nothing to scatter
        scatter = (lambda v: v) if len(rows) == self.num_rows else (lambda v: self._scatter(v, rows))
        done = res.terminated | res.truncated
        done_rows = rows[done]
        done_obs = res.observations[done]
        obs = scatter(res.observations)  # the snapshot's read-only array where nothing is scattered
        left = res.any_left
        if left:
            obs = obs if obs.flags.writeable else obs.copy()
            obs[rows[res.terminated]] = 0.0  # robots that left hold no row from now on
        summaries = {int(k): core.summary(int(k)) for k in np.flatnonzero(res.ended)} if res.any_ended else {}
        infos = {key: scatter(v) for key, v in res.infos.items()}
        if reset_ended and res.any_ended:
            obs = self.reset_swarms(np.flatnonzero(res.ended))
        elif left or res.any_ended or not (self._all_active and len(rows) == self.num_rows):
            self._activate_live_swarms()
            obs = obs if obs.flags.writeable else obs.copy()
            obs[~self._active] = 0.0
        return VectorStep(obs, scatter(res.rewards), scatter(res.terminated), scatter(res.truncated),
                          self._active.copy(), done_rows, done_obs, res.ended, summaries, infos)

    def _activate_live_swarms(self) -> None:
        """Every row holding a robot is active, except in swarms that ended without a reset: they keep none."""
        self._set_active(self._scatter(np.ones(self.core.world.num_robots, dtype=bool), self._rows())
                         & ~np.repeat(self.core.done, self.slots))

    def _set_active(self, active: np.ndarray) -> None:
        self._active = active
        self._all_active = bool(active.all())
