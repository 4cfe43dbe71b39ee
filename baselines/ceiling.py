"""The kinematic ceiling of a learning level: how much of the region score any policy of its action
box could reach, from the real start positions.

Every robot moves without inertia, collisions or walls, at the top speed its action allows: the
``flow_velocity`` action is the region's flow plus v_max·Rᵀa with a in the box [−1, 1]², so
relative to the region the robot moves at up to v_max per axis. A robot outside heads straight for
the boundary point it reaches soonest (the box's norm of the region-frame gap, at the current
scaling) and stops there; a robot inside stays on its point of the region (moving with the flow).
The fraction within ``inside_tolerance`` is counted after every control step, as
``time_avg_fraction_inside`` is, so the ceiling is what that metric would read for such robots:
an upper bound for a learner on the real level, which also has inertia (the P loop), neighbours
(spacing and contacts) and walls. The formation score cannot exceed it either.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from swarm_region_env import make
from swarm_region_env.metrics import outside_distances
from swarm_region_env.motion import inverse2, to_region_frame


def ceiling_episode(scenario: str | None, seed: int, config: Any = None, positions: np.ndarray | None = None,
                    **overrides: Any) -> float:
    """The kinematic ceiling of ``time_avg_fraction_inside`` for one episode (seed) of a level, from the
    start the seed places (or from ``positions`` (N, 2), m)."""
    env = make(scenario, config=config, **overrides)
    cfg = env.config
    if cfg.action.kind != "flow_velocity":
        raise ValueError(f"action.kind: the ceiling is for flow_velocity actions, got {cfg.action.kind!r}")
    env.reset_arrays(seed=seed, options=None if positions is None else {"positions": positions})
    region, motion = env.region, env.motion
    v, dt, tol = cfg.action.v_max, cfg.control_dt, cfg.inside_tolerance
    state = env.region_state
    y = to_region_frame(state, env.positions)
    vertices = np.concatenate(region.boundaries)  # (V, 2), dense polylines of every boundary curve
    t0 = state.t
    fractions = []
    for step in range(1, cfg.num_steps + 1):
        # The region-frame velocity of a = (a1, a2): ẏ = C Rᵀ a v (C = R S), here at the start of the step.
        C, _, _ = state.frame()
        c, s = np.cos(state.theta), np.sin(state.theta)
        M = C @ np.array([[c, -s], [s, c]]) * v
        M_inv = inverse2(M)
        outside = ~region.contains(y)
        if outside.any():
            gaps = vertices[None, :, :] - y[outside][:, None, :]  # (n, V, 2)
            need = np.einsum("ij,nvj->nvi", M_inv, gaps)  # the action-seconds each vertex takes
            cost = np.abs(need).max(axis=2)
            best = np.argmin(cost, axis=1)
            rows = np.arange(len(best))
            a = need[rows, best] / dt  # the action that gets there within this step
            a /= np.maximum(1.0, np.abs(a).max(axis=1))[:, None]  # clipped to the box, direction kept
            y[outside] += (a @ M.T) * dt
        state = motion(t0 + step * dt)
        C_inv = inverse2(state.frame()[0])[None]
        d = outside_distances(region, C_inv, np.zeros(len(y), dtype=np.int64), y, region.values(y))
        fractions.append(float(np.count_nonzero(d <= tol)) / max(len(y), 1))
    env.close()
    return float(np.mean(fractions))


def ceiling(scenario: str | None, seeds: list[int], config: Any = None, **overrides: Any) -> np.ndarray:
    """The ceiling of each seed's episode, (len(seeds),)."""
    return np.array([ceiling_episode(scenario, s, config, **overrides) for s in seeds])


__all__ = ["ceiling", "ceiling_episode"]
