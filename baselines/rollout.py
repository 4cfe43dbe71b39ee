"""Run a policy through an episode on the array path, recording what the figures and tables need."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from tqdm.auto import tqdm

from baselines.policy import Policy
from swarm_region_env.env import SwarmRegionEnv


@dataclass
class Rollout:
    """One episode: per-step series, snapshots at requested times, frames and the summary."""

    times: list[float] = field(default_factory=list)
    series: dict[str, list[float]] = field(default_factory=dict)
    snapshots: dict[float, Any] = field(default_factory=dict)
    frames: list[np.ndarray] = field(default_factory=list)
    theta_hat: list[np.ndarray] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    policy: str = ""
    view: tuple[float, float, float, float] = (-5.0, 15.0, -5.0, 5.0)  # what the figures show, m
    seed: int | None = None  # the episode's seed (the figures' titles say it)
    num_robots: int = 0

    def add(self, key: str, value: float) -> None:
        self.series.setdefault(key, []).append(float(value))


# Per-step metrics of the environment's episode record copied into the rollout (figures, metrics.json).
STEP_SERIES = ("fraction_inside", "fraction_strictly_inside", "min_pair_distance_over_rs", "max_outside_distance",
               "max_force", "mean_force", "centroid_lag", "collisions_began")


# Seconds at the end of an episode over which the windowed metrics take their maximum.
WINDOW = 2.0


def frame_stride(env: SwarmRegionEnv, seconds: float = 0.1) -> int:
    """Env steps between two GIF frames so that each frame is ``seconds`` of simulated time."""
    return max(1, round(seconds / env.config.control_dt))


def run_episode(
    env: SwarmRegionEnv,
    policy: Policy,
    seed: int | None = 0,
    snapshot_times: tuple[float, ...] = (),
    gif_every: int = 0,
    progress: bool = False,
) -> Rollout:
    """Run one full episode of ``policy`` on ``env`` from ``env.reset_arrays(seed)``.

    Args:
        snapshot_times: times (s) at which to keep the rendered state (:class:`~swarm_region_env.render.Frame`).
        gif_every: keep an rgb frame every this many steps (0: none; needs render_mode="rgb_array").
        progress: show a tqdm progress bar.

    The policy's :meth:`~baselines.policies.Policy.diagnostics` are recorded at every step as series
    (an array under ``theta_hat`` goes to ``Rollout.theta_hat``).
    """
    obs = env.reset_arrays(seed=seed)
    policy.reset(env, seed=seed)
    out = Rollout(policy=policy.name, view=env.view, seed=seed, num_robots=env.config.num_robots)
    pending = sorted(snapshot_times)
    dt = env.config.control_dt
    bar = tqdm(total=env.max_cycles, desc=f"{env.config.name} · {policy.name}", disable=not progress, leave=False,
               mininterval=1.0)

    def record(step: int) -> None:
        while pending and env.time >= pending[0] - 0.5 * dt:
            out.snapshots[pending.pop(0)] = env.frame()
        if gif_every and step % gif_every == 0:
            out.frames.append(env.render())

    record(0)
    step = 0
    while env.agents:
        indices = env.agent_indices
        actions = policy.act(obs, indices)
        for key, value in policy.diagnostics(env).items():
            if key == "theta_hat":
                out.theta_hat.append(value)
            else:
                out.add(key, value)
        res = env.step_arrays(actions)
        obs = res.observations[~res.terminated]
        step += 1
        record(step)
        bar.update(1)
    bar.close()
    episode = env.episode_metrics
    out.times = list(episode.times)
    for key in STEP_SERIES:
        out.series[key] = episode.series(key).tolist()
    out.summary = env.summary()
    if "max_s" in out.series:
        out.summary["final_max_s"] = out.series["max_s"][-1]
        out.summary["final_max_delta_eps"] = out.series["max_delta_eps"][-1]
        # a late rearrangement shows as what it is: the worst of the last WINDOW seconds
        tc = np.asarray(out.series["control_time"])
        late = tc >= tc[-1] - WINDOW + 0.5 * dt
        out.summary["window_max_s"] = float(np.max(np.asarray(out.series["max_s"])[late]))
        out.summary["window_max_delta_eps"] = float(np.max(np.asarray(out.series["max_delta_eps"])[late]))
    out.summary["last_clear_time"] = _last_clear_time(env, out)
    return out


def _last_clear_time(env: SwarmRegionEnv, out: Rollout) -> float | None:
    """Time the last robot passed the obstacle's far side: None without an obstacle, inf if some never did."""
    if not env.walls:
        return None
    before = env.episode_metrics.series("robots_before_obstacle")
    if before.size == 0 or before[-1] > 0:
        return float("inf")
    return float(out.times[int(np.argmax(before == 0))])
