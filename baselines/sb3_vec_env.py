"""The robot slots of one or more vector envs (K swarms × P slots each) as one Stable-Baselines3 ``VecEnv``.

Parameter sharing: one policy, every robot slot a sub-environment. Each runner steps a
:class:`~swarm_region_env.vector.SwarmVectorEnv` (one array program for its K swarms), so the
batch never changes size and no Python runs per swarm. What SuperSuit 3.11 gets wrong and this
adapter does right (each is tested):

- the end of an episode by time is reported as truncation: ``done`` with
  ``info["TimeLimit.truncated"] = True`` and ``info["terminal_observation"]``, so SB3
  bootstraps from the value of the last state; a robot that leaves (or is lost) is a true termination;
- ``seed(s)`` (and so ``PPO(seed=s)``) seeds swarm j of the runner whose first slot is o with
  ``s + o + j·P`` (its first slot's index) at the next reset, and runs repeat bit for bit;
- every slot gets its own fresh info dict each step;
- a robot that leaves reports ``done`` once, then its slot returns zero observations and rewards
  until its swarm's episode ends ("black death"); a robot that joins fills its reserved slot;
- a swarm whose episode ends is reset at once, in the same array program;
- runners can live in this process or in worker processes (``subprocess=True``);
- ``stagger=True`` spreads the swarms' episodes over the episode's length: swarm j of the K in all runners has
  its first episode cut after j/K of the time limit (truncated, bootstrapped, not logged as an episode), so
  that from then on every rollout holds swarms in every phase of the episode. Without it swarms of one
  length that reset together stay in step, and each rollout of ``n_steps`` sees one phase of the episode only.

``residual=True`` adds the analytic controller's action to the learned one (``residual_scale`` ×
learned, clipped to the action box).
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper, VecEnvIndices

from baselines.analytic import AnalyticController, residual_action
from swarm_region_env import SwarmRegionEnv, SwarmVectorEnv, make_vector
from swarm_region_env.arguments import checked_seed, checked_swarms

EnvFn = Callable[[], SwarmVectorEnv | SwarmRegionEnv]


def as_vector(env: SwarmVectorEnv | SwarmRegionEnv) -> SwarmVectorEnv:
    """A single env becomes the one-swarm vector env of its config."""
    return env if isinstance(env, SwarmVectorEnv) else SwarmVectorEnv(env.config, 1)


class SwarmRunner:
    """One vector env and its slots (runs in a worker or here)."""

    def __init__(self, env: SwarmVectorEnv | SwarmRegionEnv, residual: bool = False,
                 residual_scale: float = 0.25, info_terms: bool = False) -> None:
        self.env = venv = as_vector(env)
        self.info_terms = info_terms
        self.stagger: tuple[int, int] | None = None  # (its first swarm's index, the swarms of all runners)
        self._cuts = np.zeros(venv.num_swarms, dtype=np.int64)  # control periods; 0: no cut pending
        self._no_cut = np.zeros(venv.num_rows, dtype=bool)
        self.slots = venv.num_rows
        self.obs_dim = venv.obs_dim
        self.residual = AnalyticController() if residual else None
        self.residual_scale = residual_scale
        space = venv.single_action_space
        self.low, self.high = space.low.astype(float), space.high.astype(float)
        self._index = np.arange(self.slots)

    def reset(self, seed: int | None) -> np.ndarray:
        obs = self.env.reset_arrays(seed=seed)
        if self.residual is not None:
            self.residual.configure(self.env.config, self.slots)
        self._obs = self.env.paper_observations() if self.residual is not None else obs
        self._returns, self._lengths = np.zeros(self.slots), np.zeros(self.slots, dtype=int)
        if self.stagger is not None:
            first, total = self.stagger
            limit = self.env.core.clock.max_steps
            self._cuts = (first + np.arange(self.env.num_swarms, dtype=np.int64)) * limit // total  # 0: not cut
        return obs.astype(np.float32)

    def _cut(self, res) -> tuple[np.ndarray, np.ndarray]:
        """End the first episode of each swarm whose cut falls in this step (see the module docstring):
        its robots are truncated and the swarm reset. → (rows truncated so, the observations to return)."""
        venv, P = self.env, self.env.slots
        due = (self._cuts > 0) & (venv.core.steps == self._cuts) & ~res.ended
        self._cuts[res.ended | due] = 0
        if not due.any():
            return self._no_cut, res.observations
        swarm_rows = np.repeat(due, P)
        obs = venv.reset_swarms(np.flatnonzero(due))
        if self.residual is not None:  # θ̂ starts again with the swarm's new episode
            self.residual.theta_hat[swarm_rows] = np.asarray(self.residual.gains.theta_hat0)
        return swarm_rows & res.active, np.where(swarm_rows[:, None], obs, res.observations)

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """actions (slots, 2) → obs (slots, D), rewards (slots,), dones (slots,), infos (slots dicts)."""
        venv = self.env
        a = np.asarray(actions, dtype=float)
        if self.residual is not None:
            active = venv.active
            a = a.copy()
            a[active] = residual_action(self.residual, self._obs[active], self._index[active], a[active],
                                        self.residual_scale, self.low, self.high)
        res = venv.step_arrays(a)
        self._returns += res.rewards
        self._lengths += res.active | res.terminated | res.truncated
        cut, observations = self._cut(res) if self._cuts.any() else (self._no_cut, res.observations)
        dones = res.terminated | res.truncated
        if self.info_terms:
            columns = [(key, v.tolist()) for key, v in res.infos.items() if key != "reward_terms"]
            terms = venv.core.reward_terms
            rows = res.infos["reward_terms"].tolist()
            infos: list[dict[str, Any]] = [{**{key: v[k] for key, v in columns},
                                            "reward_terms": dict(zip(terms, rows[k], strict=True))}
                                           for k in range(self.slots)]
        else:
            infos = [{} for _ in range(self.slots)]
        P = venv.slots
        # the first done row of each swarm that ended carries the flag loggers count episodes by
        first_done = {int(j) * P + int(np.flatnonzero(dones[j * P:(j + 1) * P])[0]) for j in np.flatnonzero(res.ended)}
        final = res.final_observations if dones.any() else None
        if cut.any():
            for k in np.flatnonzero(cut):  # an episode cut short: SB3 bootstraps it; no episode is logged
                infos[k]["terminal_observation"] = res.observations[k].astype(np.float32)
                infos[k]["TimeLimit.truncated"] = True
                self._returns[k], self._lengths[k] = 0.0, 0
            dones = dones | cut
        for k in np.flatnonzero(dones & ~cut):
            info = infos[k]
            info["terminal_observation"] = final[k].astype(np.float32)
            info["TimeLimit.truncated"] = bool(res.truncated[k] and not res.terminated[k])
            info["episode"] = {"r": float(self._returns[k]), "l": int(self._lengths[k]),
                               "t": float(self._lengths[k] * venv.config.control_dt)}
            summary = res.summaries.get(int(k // P))
            if summary is not None:
                info["swarm"] = dict(summary)
                if k in first_done:
                    info["swarm_episode_end"] = True
            self._returns[k], self._lengths[k] = 0.0, 0
        if self.residual is not None and res.ended.any():  # θ̂ starts again with the swarm's new episode
            for k in np.flatnonzero(res.ended):
                rows = slice(k * venv.slots, (k + 1) * venv.slots)
                self.residual.theta_hat[rows] = np.asarray(self.residual.gains.theta_hat0)
        self._obs = venv.paper_observations() if self.residual is not None else observations
        return observations.astype(np.float32), res.rewards.astype(np.float32), dones, infos

    def call(self, name: str, *args: Any, **kwargs: Any) -> Any:
        return getattr(self.env, name)(*args, **kwargs)

    def get(self, name: str) -> Any:
        return getattr(self.env, name)

    def set(self, name: str, value: Any) -> None:
        setattr(self.env, name, value)


def _worker(remote, parent_remote, fn_wrapper: CloudpickleWrapper, residual: bool, residual_scale: float,
            info_terms: bool) -> None:
    parent_remote.close()
    runner = SwarmRunner(fn_wrapper.var(), residual, residual_scale, info_terms)
    try:
        while True:
            cmd, data = remote.recv()
            if cmd == "close":
                runner.env.close()
                remote.close()
                break
            if cmd == "reset":
                remote.send(runner.reset(data))
            elif cmd == "step":
                remote.send(runner.step(data))
            elif cmd == "get":
                remote.send(runner.get(data))
            elif cmd == "set":
                remote.send(runner.set(*data))
            elif cmd == "stagger":
                runner.stagger = data
                remote.send(None)
            elif cmd == "call":
                name, args, kwargs = data
                remote.send(runner.call(name, *args, **kwargs))
            elif cmd == "info":
                remote.send((runner.slots, runner.env.single_observation_space, runner.env.single_action_space))
    except (EOFError, KeyboardInterrupt):
        pass


class _Remote:
    """A runner in a worker process, with the runner's interface."""

    def __init__(self, fn: EnvFn, ctx, residual: bool, residual_scale: float, info_terms: bool) -> None:
        self.pipe, child = ctx.Pipe()
        self.process = ctx.Process(target=_worker, args=(child, self.pipe, CloudpickleWrapper(fn), residual,
                                                         residual_scale, info_terms), daemon=True)
        self.process.start()
        child.close()
        self._stagger: tuple[int, int] | None = None
        self.pipe.send(("info", None))
        self.slots, self.observation_space, self.action_space = self.pipe.recv()

    def send_step(self, actions: np.ndarray) -> None:
        self.pipe.send(("step", actions))

    def recv(self) -> Any:
        return self.pipe.recv()

    def reset(self, seed: int | None) -> np.ndarray:
        self.pipe.send(("reset", seed))
        return self.pipe.recv()

    def get(self, name: str) -> Any:
        self.pipe.send(("get", name))
        return self.pipe.recv()

    @property
    def stagger(self) -> tuple[int, int] | None:
        """The worker's runner's ``stagger``, as last set from here."""
        return self._stagger

    @stagger.setter
    def stagger(self, value: tuple[int, int] | None) -> None:
        self.pipe.send(("stagger", value))
        self.pipe.recv()
        self._stagger = value

    def set(self, name: str, value: Any) -> None:
        self.pipe.send(("set", (name, value)))
        self.pipe.recv()

    def call(self, name: str, *args: Any, **kwargs: Any) -> Any:
        self.pipe.send(("call", (name, args, kwargs)))
        return self.pipe.recv()

    def close(self) -> None:
        self.pipe.send(("close", None))
        self.process.join(timeout=10)


class SwarmVecEnv(VecEnv):
    """Robot slots of ``len(env_fns)`` vector envs as one SB3 VecEnv (see the module docstring).

    Args:
        env_fns: callables building a :class:`SwarmVectorEnv` (or a single env, one swarm) each.
        subprocess: run each in its own worker process (use about one per core).
        start_method: multiprocessing start method for the workers (default "spawn").
        residual: add the analytic controller's action (learned action scaled by ``residual_scale``).
        info_terms: also put each robot's reward terms (:data:`core.INFO_KEYS`) in its info every step
            (SB3 does not read them; they cost a dict per slot).
        stagger: cut the swarms' first episodes so that their episodes are spread over its length (see the
            module docstring).
    """

    def __init__(self, env_fns: Sequence[EnvFn], subprocess: bool = False, start_method: str | None = None,
                 residual: bool = False, residual_scale: float = 0.25, info_terms: bool = False,
                 stagger: bool = False) -> None:
        if not env_fns:
            raise ValueError("env_fns: give at least one function that builds a SwarmVectorEnv")
        self.subprocess = subprocess
        if subprocess:
            ctx = mp.get_context(start_method or "spawn")
            self.runners: list[Any] = [_Remote(fn, ctx, residual, residual_scale, info_terms) for fn in env_fns]
            obs_space, act_space = self.runners[0].observation_space, self.runners[0].action_space
        else:
            self.runners = [SwarmRunner(fn(), residual, residual_scale, info_terms) for fn in env_fns]
            obs_space = self.runners[0].env.single_observation_space
            act_space = self.runners[0].env.single_action_space
        self.offsets = np.cumsum([0] + [r.slots for r in self.runners])
        if stagger:
            swarms = np.cumsum([0] + [r.get("num_swarms") for r in self.runners])
            for r, first in zip(self.runners, swarms[:-1], strict=True):
                r.stagger = (int(first), int(swarms[-1]))
        super().__init__(int(self.offsets[-1]), obs_space, act_space)
        self._actions: np.ndarray | None = None

    def _split(self, actions: np.ndarray) -> list[np.ndarray]:
        return [actions[self.offsets[k] : self.offsets[k + 1]] for k in range(len(self.runners))]

    def seed(self, seed: int | None = None) -> list[int | None]:
        """SB3's ``seed``: slot i is seeded with seed + i at the next reset (see the module docstring).

        Raises:
            ValueError: a seed that is not an int ≥ 0 or None (SB3's own adds the index to it first).
        """
        return super().seed(checked_seed(seed))

    def reset(self):
        seeds = [self._seeds[int(self.offsets[k])] for k in range(len(self.runners))]
        obs = [r.reset(s) for r, s in zip(self.runners, seeds, strict=True)]
        self._reset_seeds()
        self._reset_options()
        return np.concatenate(obs)

    def step_async(self, actions: np.ndarray) -> None:
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs, *self.action_space.shape):
            raise ValueError(f"actions: expected shape ({self.num_envs}, 2), one per robot slot, got {actions.shape}")
        self._actions = actions

    def step_wait(self):
        parts = self._split(self._actions)
        if self.subprocess:
            for r, a in zip(self.runners, parts, strict=True):
                r.send_step(a)
            results = [r.recv() for r in self.runners]
        else:
            results = [r.step(a) for r, a in zip(self.runners, parts, strict=True)]
        obs, rew, done, infos = zip(*results, strict=True)
        return np.concatenate(obs), np.concatenate(rew), np.concatenate(done), [i for part in infos for i in part]

    def close(self) -> None:
        for r in self.runners:
            r.close() if self.subprocess else r.env.close()

    def _runner_of(self, indices: VecEnvIndices) -> list[int]:
        return [int(np.searchsorted(self.offsets, i, side="right") - 1) for i in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        if attr_name == "render_mode":
            return [None for _ in self._get_indices(indices)]
        return [self.runners[k].get(attr_name) for k in self._runner_of(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for k in sorted(set(self._runner_of(indices))):
            self.runners[k].set(attr_name, value)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        return [self.runners[k].call(method_name, *method_args, **method_kwargs) for k in self._runner_of(indices)]

    def env_is_wrapped(self, wrapper_class, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]


class VectorFactory:
    """A picklable builder of one vector env (for worker processes)."""

    def __init__(self, scenario: str, num_swarms: int, overrides: dict[str, Any]) -> None:
        self.scenario, self.num_swarms, self.overrides = scenario, num_swarms, overrides

    def __call__(self) -> SwarmVectorEnv:
        return make_vector(self.scenario, self.num_swarms, **self.overrides)


def make_sb3_env(scenario: str, num_swarms: int, workers: int = 1, residual: bool = False,
                 residual_scale: float = 0.25, stagger: bool = False, **overrides: Any) -> SwarmVecEnv:
    """``num_swarms`` swarms of a scenario as one SB3 VecEnv, split over ``workers`` processes (1: in process)."""
    num_swarms = checked_swarms(num_swarms)
    if not isinstance(workers, int) or workers < 1 or num_swarms < workers:
        raise ValueError(f"workers: expected 1 ≤ workers ≤ num_swarms ({num_swarms}), got {workers}")
    sizes = [num_swarms // workers + (i < num_swarms % workers) for i in range(workers)]
    fns = [VectorFactory(scenario, k, overrides) for k in sizes]
    return SwarmVecEnv(fns, subprocess=workers > 1, residual=residual, residual_scale=residual_scale, stagger=stagger)
