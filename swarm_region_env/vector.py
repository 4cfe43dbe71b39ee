"""Many swarms as a Gymnasium ``VectorEnv``: :func:`make_vector` and :class:`SwarmVectorEnv`.

:class:`SwarmVectorEnv` is the array env (:class:`~swarm_region_env.arrays.SwarmArrays`: K swarms × P robot
slots as fixed rows, ``reset_arrays``/``step_arrays``) and a :class:`gymnasium.vector.VectorEnv` whose
sub-environments are the K·P robot slots (``num_envs``, ``single_observation_space``,
``single_action_space``; ``reset`` and ``step`` in Gymnasium's types: float32 observations, infos as
arrays with their ``_key`` masks). This module holds Gymnasium's autoreset, and its state: one mask of
the slots whose episode ended and awaits its reset (as ``SyncVectorEnv``'s ``_autoreset_envs``), and the
last observations it returned. ``metadata["autoreset_mode"]`` is Gymnasium's own default, NEXT_STEP
(``gymnasium.vector.SyncVectorEnv``'s, and what its observation wrappers need): a slot done in a step (its
robot left, was lost, or its swarm's time is up) returns its last observation in the step itself, and
spends its next step on its reset (action ignored, reward 0, the next episode's first observation); a
swarm whose episode ended is not stepped then. ``autoreset_mode="SameStep"`` returns the next episode's
first observation in the step that ends one, the last one in ``infos["final_obs"]``. ``DISABLED``
returns the last observation and waits for ``reset(options={"reset_mask": ...})``. A slot without a
robot (it left, or has not joined yet) runs an empty episode of zero observations and rewards, which
ends (truncated) when its swarm's episode ends or a robot joins into it, so that every real episode of
a slot starts at a boundary Gymnasium can see.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from swarm_region_env.arguments import checked_options
from swarm_region_env.arrays import SwarmArrays, VectorStep
from swarm_region_env.config import SwarmConfig, load_config
from swarm_region_env.core import INFO_KEYS


class SwarmVectorEnv(SwarmArrays, VectorEnv):
    """K swarms of one scenario as fixed rows (:class:`SwarmArrays`), and a Gymnasium ``VectorEnv`` over the
    rows (see the module docstring).

    Args:
        config: the validated scenario. num_swarms: K. auto_reset: :meth:`step_arrays` resets a swarm when
            its episode ends. autoreset_mode: Gymnasium's :meth:`step`'s, NEXT_STEP (Gymnasium's default),
            SAME_STEP or DISABLED.
    """

    metadata: ClassVar[dict[str, Any]] = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, config: SwarmConfig, num_swarms: int, auto_reset: bool = True,
                 autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP) -> None:
        mode = _autoreset_mode(autoreset_mode)
        super().__init__(config, num_swarms, auto_reset)
        self.metadata = {**type(self).metadata, "autoreset_mode": mode}
        self.num_envs = self.num_rows
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        # Gymnasium's autoreset state, all of it: the slots whose episodes ended in the last step and are not
        # reset since (NEXT_STEP resets them in the next step, DISABLED waits for a masked reset; a swarm whose
        # episode ended is the core's done), and the observations last returned (None before reset()).
        self._autoreset = np.zeros(self.num_rows, dtype=bool)
        self._last_obs: np.ndarray | None = None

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
        self._autoreset[:] = False
        self._last_obs = obs
        return obs.astype(self.single_observation_space.dtype), {}

    def _reset_masked(self, mask: Any, seed: int | list[int] | None) -> tuple[np.ndarray, dict[str, Any]]:
        if self._last_obs is None:
            raise RuntimeError("reset with a reset_mask before reset(): call reset() first")
        if not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (self.num_rows,)):
            got = f"shape {mask.shape} of dtype {mask.dtype}" if isinstance(mask, np.ndarray) else type(mask).__name__
            raise ValueError(f"options['reset_mask']: expected a numpy bool array of shape ({self.num_rows},), "
                             f"got {got}")
        going_on = mask & self._active & ~self._autoreset
        if going_on.any():
            raise ValueError(f"options['reset_mask']: slots {np.flatnonzero(going_on)[:5].tolist()} hold robots whose "
                             "episodes go on; a slot is reset after its episode ended (terminated or truncated)")
        seeds = self._swarm_seeds(seed)
        swarms = self.core.done & mask.reshape(self.num_swarms, self.slots).any(axis=1)
        obs = self._last_obs.copy()
        if swarms.any():
            chosen = np.flatnonzero(swarms)
            now = self.reset_swarms(chosen, None if seeds is None else [seeds[k] for k in chosen])
            self._activate_live_swarms()  # the swarms that ended and were not reset wait
        else:
            now = self._scatter(self.core.interface.observe(self.core.snapshot), self._rows())
        rows = mask | np.repeat(swarms, self.slots)
        obs[rows] = np.where(self._active[rows, None], now[rows], 0.0)
        self._autoreset &= ~rows
        self._last_obs = obs
        return obs.astype(self.single_observation_space.dtype), {}

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Gymnasium's step over the K·P slots, autoreset as ``metadata["autoreset_mode"]`` says (see the
        module docstring); ``auto_reset`` is :meth:`step_arrays`' and plays no part here."""
        if self._last_obs is None:
            raise RuntimeError("step before reset(): call reset() first")
        before = self._active.copy()  # the slots that held a robot as the last reset or step left them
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
        self._last_obs = res.observations
        return res.observations.astype(dtype), res.rewards.copy(), terminated, truncated, infos

    def _step_then_reset(self, a: np.ndarray, before: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """NEXT_STEP and DISABLED: the step that ends a slot's episode returns its last observation. Under
        NEXT_STEP the slot spends its next step on its reset (its action ignored, reward 0), and a swarm
        whose episode ended starts its next one then, not stepped; under DISABLED the caller resets them
        (``reset(options={"reset_mask": ...})``) before the next step."""
        resetting, swarms = self._autoreset, self.core.done.copy()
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
            self._after_next_step(zeros, zeros, obs)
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
        self._after_next_step(terminated, truncated, obs)
        return obs.astype(dtype), rewards, terminated, truncated, infos

    def _after_next_step(self, terminated: np.ndarray, truncated: np.ndarray, obs: np.ndarray) -> None:
        self._autoreset = terminated | truncated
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


__all__ = ["INFO_KEYS", "SwarmArrays", "SwarmVectorEnv", "VectorStep", "make_vec", "make_vector"]
