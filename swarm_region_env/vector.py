"""Many swarms in one step: :func:`make_vector` and :class:`SwarmVectorEnv`.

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
``final_observations``, and its episode summary in ``summaries``.

It is also a :class:`gymnasium.vector.VectorEnv` whose sub-environments are the K·P robot slots
(``num_envs``, ``single_observation_space``, ``single_action_space``; ``reset`` and ``step`` in
Gymnasium's types: float32 observations, infos as arrays with their ``_key`` masks), whose
``metadata["autoreset_mode"]`` is Gymnasium's own default, NEXT_STEP (``gymnasium.vector.SyncVectorEnv``'s,
and what its observation wrappers need): a slot done in a step (its robot left, was lost, or its swarm's
time is up) returns its last observation in the step itself, and spends its next step on its reset
(action ignored, reward 0, the next episode's first observation); a swarm whose episode ended is not
stepped then. ``autoreset_mode="SameStep"`` returns the next episode's first observation in the step that
ends one, the last one in ``infos["final_obs"]``. ``DISABLED`` returns the last observation and waits for
``reset(options={"reset_mask": ...})``. A slot without
a robot (it left, or has not joined yet) runs an empty episode of zero observations and rewards,
which ends (truncated) when its swarm's episode ends or a robot joins into it, so that every real
episode of a slot starts at a boundary Gymnasium can see.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from swarm_region_env import actions as act
from swarm_region_env.arguments import checked_options, checked_seed
from swarm_region_env.config import SwarmConfig, load_config
from swarm_region_env.core import INFO_KEYS, SwarmBatch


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


class SwarmVectorEnv(VectorEnv):
    """K swarms of one scenario as fixed rows, and a Gymnasium ``VectorEnv`` over the rows (see the module
    docstring).

    Args:
        config: the validated scenario. num_swarms: K. auto_reset: :meth:`step_arrays` resets a swarm when
            its episode ends. autoreset_mode: Gymnasium's :meth:`step`'s, NEXT_STEP (Gymnasium's default),
            SAME_STEP or DISABLED.
    """

    metadata: ClassVar[dict[str, Any]] = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, config: SwarmConfig, num_swarms: int, auto_reset: bool = True,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP) -> None:
        if not isinstance(auto_reset, (bool, np.bool_)):
            raise TypeError(f"auto_reset: expected True or False, got {auto_reset!r}")
        mode = _autoreset_mode(autoreset_mode)
        self.metadata = {**type(self).metadata, "autoreset_mode": mode}
        self.config = config
        self.core = SwarmBatch(config, num_swarms)
        self.num_swarms = num_swarms
        self.slots = self.core.slots
        self.num_rows = num_swarms * self.slots
        self.num_envs = self.num_rows
        self.auto_reset = auto_reset
        self.single_observation_space: gymnasium.spaces.Box = self.core.interface.observation_space
        self.single_action_space: gymnasium.spaces.Box = act.space(config.action)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.obs_dim = self.single_observation_space.shape[0]
        self._active = np.zeros(self.num_rows, dtype=bool)
        self._all_active = False
        self._gym_active: np.ndarray | None = None
        self._last_obs: np.ndarray | None = None  # the last observations Gymnasium got (float64), for a masked reset
        # slots and swarms whose episodes ended in the last Gymnasium step, not reset since (NEXT_STEP resets them
        # in the next step, DISABLED waits for a masked reset)
        self._resetting = np.zeros(self.num_rows, dtype=bool)
        self._resetting_swarms = np.zeros(num_swarms, dtype=bool)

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

    # ----- Gymnasium's VectorEnv -----------------------------------------------------------------

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Gymnasium's reset: every swarm at the start; observations (K·P, D) float32 and an empty info.
        ``seed`` as :meth:`reset_arrays`: an int seeds swarm k with seed + k·P, a list gives each swarm
        its first slot's. ``options={"reset_mask": mask}`` (K·P,) bool, as Gymnasium's vector envs take it,
        resets only the slots of the mask, which must have ended their episodes: a swarm whose episode
        ended starts its next one (seeded as above), a slot in a swarm that goes on starts its next
        episode where it stands (zeros when it holds no robot); the other slots keep their last
        observation."""
        if "reset_mask" in checked_options(options):
            return self._reset_masked(options["reset_mask"], seed)
        obs = self.reset_arrays(seed=seed, options=options)
        self._gym_active = self._active.copy()
        self._resetting[:], self._resetting_swarms[:] = False, False
        self._last_obs = obs
        return obs.astype(self.single_observation_space.dtype), {}

    def _reset_masked(self, mask: Any, seed: int | list[int] | None) -> tuple[np.ndarray, dict[str, Any]]:
        if self._gym_active is None:
            raise RuntimeError("reset with a reset_mask before reset(): call reset() first")
        if not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (self.num_rows,)):
            got = f"shape {mask.shape} of dtype {mask.dtype}" if isinstance(mask, np.ndarray) else type(mask).__name__
            raise ValueError(f"options['reset_mask']: expected a numpy bool array of shape ({self.num_rows},), "
                             f"got {got}")
        going_on = mask & self._active & ~self._resetting
        if going_on.any():
            raise ValueError(f"options['reset_mask']: slots {np.flatnonzero(going_on)[:5].tolist()} hold robots whose "
                             "episodes go on; a slot is reset after its episode ended (terminated or truncated)")
        seeds = self._swarm_seeds(seed)
        swarms = self._resetting_swarms & mask.reshape(self.num_swarms, self.slots).any(axis=1)
        obs = self._last_obs.copy()
        if swarms.any():
            chosen = np.flatnonzero(swarms)
            now = self.reset_swarms(chosen, None if seeds is None else [seeds[k] for k in chosen])
            self._activate_live_swarms()  # the swarms that ended and were not reset wait
        else:
            now = self._scatter(self.core.interface.observe(self.core.snapshot), self._rows())
        rows = mask | np.repeat(swarms, self.slots)
        obs[rows] = np.where(self._active[rows, None], now[rows], 0.0)
        self._resetting &= ~rows
        self._resetting_swarms &= ~swarms
        self._gym_active = self._active.copy()
        self._last_obs = obs
        return obs.astype(self.single_observation_space.dtype), {}

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Gymnasium's step over the K·P slots, autoreset as ``metadata["autoreset_mode"]`` says (see the
        module docstring); ``auto_reset`` is :meth:`step_arrays`' and plays no part here."""
        before = self._gym_active
        if before is None:
            raise RuntimeError("step before reset(): call reset() first")
        if self.metadata["autoreset_mode"] is not AutoresetMode.SAME_STEP:
            return self._step_then_reset(np.asarray(actions), before)
        res = self._step(np.asarray(actions), reset_ended=True)
        terminated, truncated = self._gym_flags(res, before)
        done = terminated | truncated
        dtype = self.single_observation_space.dtype
        infos = self._gym_infos(res, before)
        if done.any():
            infos["final_obs"] = res.final_observations.astype(dtype)  # zeros for the empty episodes
            infos["_final_obs"] = done
            infos["final_info"] = {"robot_present": before & done, "_robot_present": done}
        self._gym_active = res.active.copy()
        self._last_obs = res.observations
        return res.observations.astype(dtype), res.rewards.copy(), terminated, truncated, infos

    def _step_then_reset(self, a: np.ndarray, before: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """NEXT_STEP and DISABLED: the step that ends a slot's episode returns its last observation. Under
        NEXT_STEP the slot spends its next step on its reset (its action ignored, reward 0), and a swarm
        whose episode ended starts its next one then, not stepped; under DISABLED the caller resets them
        (``reset(options={"reset_mask": ...})``) before the next step."""
        resetting, swarms = self._resetting, self._resetting_swarms
        dtype = self.single_observation_space.dtype
        self._checked_shape(a)
        if self.metadata["autoreset_mode"] is AutoresetMode.DISABLED and resetting.any():
            raise RuntimeError(f"slots {np.flatnonzero(resetting)[:5].tolist()} ended their episodes: reset them with "
                               "reset(options={'reset_mask': terminated | truncated}) before the next step "
                               "(autoreset_mode Disabled)")
        if resetting.any():
            a = np.where(resetting[:, None], 0, a)
        if swarms.all():
            obs = self.reset_swarms(np.arange(self.num_swarms))
            zeros = np.zeros(self.num_rows, dtype=bool)
            self._after_next_step(zeros, zeros, np.zeros(self.num_swarms, dtype=bool), obs)
            return obs.astype(dtype), np.zeros(self.num_rows), zeros, zeros.copy(), {}
        res = self._step(a, reset_ended=False)
        terminated, truncated = self._gym_flags(res, before)
        done = terminated | truncated
        obs = np.where(done[:, None], res.final_observations, res.observations) if done.any() else res.observations
        rewards = np.where(resetting, 0.0, res.rewards)
        infos = self._gym_infos(res, before)
        if swarms.any():
            fresh = self.reset_swarms(np.flatnonzero(swarms))
            rows = np.repeat(swarms, self.slots)
            obs = np.where(rows[:, None], fresh, obs)
            rewards[rows], terminated[rows], truncated[rows] = 0.0, False, False
            self._activate_live_swarms()  # the swarms that ended and were not reset wait
            done = terminated | truncated
        if done.any():
            infos["robot_present"], infos["_robot_present"] = before & done, done
        self._after_next_step(terminated, truncated, res.ended, obs)
        return obs.astype(dtype), rewards, terminated, truncated, infos

    def _after_next_step(self, terminated: np.ndarray, truncated: np.ndarray, ended: np.ndarray,
                         obs: np.ndarray) -> None:
        self._resetting = terminated | truncated
        self._resetting_swarms = ended.copy()
        self._gym_active = self._active.copy()
        self._last_obs = obs

    def _gym_flags(self, res: VectorStep, before: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Gymnasium's terminated and truncated (K·P,): the robots' own, and the empty episodes', which end
        with their swarm's or when a robot joins into the slot."""
        ended = np.repeat(res.ended, self.slots)
        joined = res.active & ~before & ~ended
        return res.terminated.copy(), res.truncated | (ended & ~before) | joined

    def _gym_infos(self, res: VectorStep, before: np.ndarray) -> dict[str, Any]:
        """The per-row info columns, each masked to the slots that held a robot in the step."""
        active = before | res.active
        infos: dict[str, Any] = {}
        for key, column in res.infos.items():
            if key == "reward_terms":  # a nested dict of columns, one per term, as Gymnasium nests infos
                column = {name: column[:, j] for j, name in enumerate(self.core.reward_terms)}
                for name in self.core.reward_terms:
                    column[f"_{name}"] = active
            infos[key], infos[f"_{key}"] = column, active
        return infos

    def to_slots(self, values: np.ndarray) -> np.ndarray:
        """Values (R, ...) of the core's rows (robots now present, in the core's order) as (K·P, ...) rows
        of the slots they hold, zeros in empty slots."""
        return self._scatter(np.asarray(values), self._rows())

    def paper_observations(self) -> np.ndarray:
        """(K·P, D) the paper interface's observation of every row (for the analytic controller)."""
        return self._scatter(self.core.paper_observations(), self._rows())

    def episode_returns(self) -> np.ndarray:
        """(K·P,) each row's return in its swarm's current episode."""
        return self.core.episodes.returns.ravel().copy()

    def close(self) -> None:
        """Nothing to release (no renderer)."""


def make_vector(scenario: str = "door_circle", num_swarms: int = 16, config: Any = None, auto_reset: bool = True,
                autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, **overrides: Any) -> SwarmVectorEnv:
    """K swarms of a scenario stepped as one array program; same config keywords as ``parallel_env``.
    ``autoreset_mode`` is Gymnasium's (``step``): NEXT_STEP (Gymnasium's default, which its observation
    wrappers need), SAME_STEP or DISABLED. ``step_arrays`` resets as ``auto_reset`` says, whatever the mode."""
    return SwarmVectorEnv(load_config(scenario, config, **overrides), num_swarms, auto_reset, autoreset_mode)


def make_vec(num_envs: int, scenario: str = "door_circle", **kwargs: Any) -> SwarmVectorEnv:
    """``gymnasium.make_vec("swarm_region/SwarmRegion-v0", num_envs=K·P, scenario=..., **overrides)``: the
    ``num_envs`` sub-environments are robot slots, so they must fill whole swarms of P slots (the scenario's
    robots plus its joining ones); the other keywords are :func:`make_vector`'s.

    Raises:
        ValueError: a ``num_envs`` that is not a positive multiple of P, naming P and the nearest counts.
    """
    config = load_config(scenario, kwargs.pop("config", None), **{k: v for k, v in kwargs.items()
                                                                  if k not in ("auto_reset", "autoreset_mode")})
    slots = config.num_robots + sum(e.kind == "join" for e in config.events)
    if not isinstance(num_envs, (int, np.integer)) or num_envs < slots or num_envs % slots:
        low = max(slots, (int(num_envs) // slots) * slots) if isinstance(num_envs, (int, np.integer)) else slots
        raise ValueError(f"num_envs: the sub-environments are robot slots, {slots} per swarm of {scenario}; "
                         f"expected a positive multiple of {slots} (e.g. {low} or {low + slots}), got {num_envs!r}")
    return SwarmVectorEnv(config, int(num_envs) // slots, kwargs.get("auto_reset", True),
                          kwargs.get("autoreset_mode", AutoresetMode.NEXT_STEP))


def _autoreset_mode(value: AutoresetMode | str) -> AutoresetMode:
    """The mode ``value`` names (an :class:`AutoresetMode` or its value, as Gymnasium's vector envs take it)."""
    allowed = (AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP, AutoresetMode.DISABLED)
    try:
        mode = AutoresetMode(value)
    except (ValueError, TypeError):
        mode = None
    if mode not in allowed:
        raise ValueError(f"autoreset_mode: expected one of {', '.join(repr(m.value) for m in allowed)} "
                         f"(gymnasium.vector.AutoresetMode), got {value!r}")
    return mode


__all__ = ["INFO_KEYS", "SwarmVectorEnv", "VectorStep", "make_vec", "make_vector"]
