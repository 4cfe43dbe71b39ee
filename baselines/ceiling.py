"""The kinematic ceiling of a learning level: how much of the region score any policy of its action
box could reach, from the real start positions.

    python -m baselines.ceiling --levels level1_translating level3_door level4_tunnel --sizes 10 100 \
        --out docs/leaderboard/ceiling.json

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


def main(argv: list[str] | None = None) -> int:
    """Each (level, N)'s ceiling over the held-out seeds, printed and written as JSON rows."""
    import argparse
    import json
    from concurrent.futures import ProcessPoolExecutor
    from pathlib import Path

    from swarm_region_env import list_scenarios

    p = argparse.ArgumentParser(description="The kinematic ceiling of the learning levels (see the module docstring).")
    p.add_argument("--levels", nargs="+", default=list_scenarios("level"))
    p.add_argument("--sizes", type=int, nargs="+", default=[10, 100], help="robots N (default 10 100)")
    p.add_argument("--episodes", type=int, default=20, help="the held-out seeds 1000.. (default 20)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("runs/ceiling.json"))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    from tqdm.auto import tqdm

    cases = [(lv, n) for lv in args.levels for n in args.sizes]
    seeds = list(range(1000, 1000 + args.episodes))
    bar = tqdm(total=len(cases) * len(seeds), desc="ceiling", unit="episode", disable=args.quiet, mininterval=1.0)
    with ProcessPoolExecutor(args.workers) as pool:
        futures = {c: [pool.submit(ceiling_episode, c[0], s, num_robots=c[1]) for s in seeds] for c in cases}
        for parts in futures.values():
            for f in parts:
                f.add_done_callback(lambda _: bar.update(1))
        rows = []
        for (level, n), parts in futures.items():
            bar.set_postfix_str(f"{level} N={n}")
            values = np.array([f.result() for f in parts])
            rows.append({"scenario": level, "num_robots": n, "episodes": len(values), "mean": float(values.mean()),
                         "min": float(values.min()), "max": float(values.max())})
            print(f"{level:20s} N = {n:4d}: ceiling {values.mean():.4f} [{values.min():.4f}, {values.max():.4f}]",
                  flush=True)
    bar.close()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


__all__ = ["ceiling", "ceiling_episode", "main"]

if __name__ == "__main__":
    raise SystemExit(main())
