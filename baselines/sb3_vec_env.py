"""The robots of one or more swarm environments as one Stable-Baselines3 ``VecEnv``.

Parameter sharing: one policy, every robot a sub-environment (a "slot"). Each environment
owns ``len(possible_agents)`` consecutive slots, so the batch size never changes.
What SuperSuit 3.11 gets wrong and this adapter does right (each is tested):

- the end of an episode by time is reported as truncation: ``done`` with
  ``info["TimeLimit.truncated"] = True`` and ``info["terminal_observation"]``, so SB3
  bootstraps from the value of the last state; a robot that leaves is a true termination;
- ``seed(s)`` (and so ``PPO(seed=s)``) seeds environment k with ``s + k`` (its first slot's
  seed) at the next reset, and runs repeat bit for bit;
- every slot gets its own fresh info dict each step;
- a robot that leaves mid-episode reports ``done`` once, then its slot returns zero
  observations and rewards until the episode ends ("black death"); a robot that joins
  fills its reserved slot from its first step;
- environments can live in this process or in worker processes (``subprocess=True``).

It steps the environments' array path; ``residual=True`` adds the analytic controller's
action to the learned one (``residual_scale`` × learned, clipped to the action box).
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper, VecEnvIndices

from baselines.analytic import AnalyticController, residual_action
from swarm_region_env.env import SwarmRegionEnv

EnvFn = Callable[[], SwarmRegionEnv]


class SwarmRunner:
    """One environment and its slots, stepped on the array path (runs in a worker or here)."""

    def __init__(self, env: SwarmRegionEnv, residual: bool = False, residual_scale: float = 0.25) -> None:
        self.env = env
        self.slots = len(env.possible_agents)
        self.obs_dim = env.observation_space(env.possible_agents[0]).shape[0]
        self.residual = AnalyticController() if residual else None
        self.residual_scale = residual_scale
        space = env.action_space(env.possible_agents[0])
        self.low, self.high = space.low.astype(float), space.high.astype(float)

    def reset(self, seed: int | None) -> np.ndarray:
        obs = self.env.reset_arrays(seed=seed)
        if self.residual is not None:
            self.residual.reset(self.env)
        self._obs, self._returns, self._lengths = obs, np.zeros(self.slots), np.zeros(self.slots, dtype=int)
        return self._scatter(obs, self.env.agent_indices)

    def _scatter(self, rows: np.ndarray, indices: np.ndarray) -> np.ndarray:
        out = np.zeros((self.slots, self.obs_dim), dtype=np.float32)
        out[indices] = rows
        return out

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        """actions (slots, 2) → obs (slots, D), rewards (slots,), dones (slots,), infos (slots dicts)."""
        env = self.env
        acting = env.agent_indices
        a = np.asarray(actions, dtype=float)[acting]
        if self.residual is not None:
            a = residual_action(self.residual, self._obs, acting, a, self.residual_scale, self.low, self.high)
        res = env.step_arrays(a)
        obs = self._scatter(res.observations, res.indices)
        rewards = np.zeros(self.slots, dtype=np.float32)
        rewards[res.indices] = res.rewards
        self._returns[res.indices] += res.rewards
        self._lengths[res.indices] += 1
        dones = np.zeros(self.slots, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(self.slots)]
        columns = {k: v.tolist() for k, v in res.infos.items()}
        for row, k in enumerate(res.indices.tolist()):
            info = infos[k]
            for key, values in columns.items():
                info[key] = values[row]
            if res.terminated[row] or res.truncated[row]:
                dones[k] = True
                info["terminal_observation"] = obs[k].copy()
                info["TimeLimit.truncated"] = bool(res.truncated[row] and not res.terminated[row])
                info["episode"] = {"r": float(self._returns[k]), "l": int(self._lengths[k]), "t": env.time}
                obs[k] = 0.0  # until the swarm's episode ends, a robot that left is a zero slot
        self._obs = res.observations[~res.terminated]
        if not env.agents:
            swarm = env.episode_metrics.summary()
            for k in res.indices.tolist():
                infos[k]["swarm"] = dict(swarm)
            obs = self.reset(seed=None)
        return obs, rewards, dones, infos

    def call(self, name: str, *args: Any, **kwargs: Any) -> Any:
        return getattr(self.env, name)(*args, **kwargs)

    def get(self, name: str) -> Any:
        return getattr(self.env, name)

    def set(self, name: str, value: Any) -> None:
        setattr(self.env, name, value)


def _worker(remote, parent_remote, fn_wrapper: CloudpickleWrapper, residual: bool, residual_scale: float) -> None:
    parent_remote.close()
    runner = SwarmRunner(fn_wrapper.var(), residual, residual_scale)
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
            elif cmd == "call":
                name, args, kwargs = data
                remote.send(runner.call(name, *args, **kwargs))
            elif cmd == "info":
                remote.send((runner.slots, runner.env.observation_space(runner.env.possible_agents[0]),
                             runner.env.action_space(runner.env.possible_agents[0]), runner.env.render_mode))
    except (EOFError, KeyboardInterrupt):
        pass


class _Remote:
    """A runner in a worker process, with the runner's interface."""

    def __init__(self, fn: EnvFn, ctx, residual: bool, residual_scale: float) -> None:
        self.pipe, child = ctx.Pipe()
        self.process = ctx.Process(target=_worker, args=(child, self.pipe, CloudpickleWrapper(fn), residual,
                                                         residual_scale), daemon=True)
        self.process.start()
        child.close()
        self.pipe.send(("info", None))
        self.slots, self.observation_space, self.action_space, self.render_mode = self.pipe.recv()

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
    """Robots of ``len(env_fns)`` environments as one SB3 VecEnv (see the module docstring).

    Args:
        env_fns: callables building a :class:`SwarmRegionEnv` each.
        subprocess: run each environment in its own worker process.
        start_method: multiprocessing start method for the workers (default: forkserver/spawn-safe "spawn").
        residual: add the analytic controller's action (learned action scaled by ``residual_scale``).
    """

    def __init__(self, env_fns: Sequence[EnvFn], subprocess: bool = False, start_method: str | None = None,
                 residual: bool = False, residual_scale: float = 0.25) -> None:
        if not env_fns:
            raise ValueError("env_fns: give at least one function that builds a SwarmRegionEnv")
        self.subprocess = subprocess
        if subprocess:
            ctx = mp.get_context(start_method or "spawn")
            self.runners: list[Any] = [_Remote(fn, ctx, residual, residual_scale) for fn in env_fns]
            first = self.runners[0]
            obs_space, act_space, render_mode = first.observation_space, first.action_space, first.render_mode
        else:
            self.runners = [SwarmRunner(fn(), residual, residual_scale) for fn in env_fns]
            env = self.runners[0].env
            agent = env.possible_agents[0]
            obs_space, act_space, render_mode = env.observation_space(agent), env.action_space(agent), env.render_mode
        self.offsets = np.cumsum([0] + [r.slots for r in self.runners])
        self._render_mode = render_mode
        super().__init__(int(self.offsets[-1]), obs_space, act_space)
        self._actions: np.ndarray | None = None

    def _split(self, actions: np.ndarray) -> list[np.ndarray]:
        return [actions[self.offsets[k] : self.offsets[k + 1]] for k in range(len(self.runners))]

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
            return [self._render_mode for _ in self._get_indices(indices)]
        return [self.runners[k].get(attr_name) for k in self._runner_of(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for k in sorted(set(self._runner_of(indices))):
            self.runners[k].set(attr_name, value)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        return [self.runners[k].call(method_name, *method_args, **method_kwargs) for k in self._runner_of(indices)]

    def env_is_wrapped(self, wrapper_class, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def render(self, mode: str | None = None) -> np.ndarray | None:
        """The first environment's frame (every robot of it), not a tile of per-robot images."""
        return self.runners[0].call("render")
