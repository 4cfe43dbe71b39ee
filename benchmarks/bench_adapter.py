"""Cost of the SB3 adapter over stepping the environment's array path directly.

    python -m benchmarks.bench_adapter [--robots 100] [--steps 2000]

Both step the default door_circle with zero actions; the adapter adds per-slot info dicts,
episode bookkeeping and the float32 batch SB3 consumes. Median of 5 repeats.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from baselines.sb3_vec_env import SwarmVecEnv
from swarm_region_env import make


def _per_step(step, steps: int) -> float:
    step()
    t = time.perf_counter()
    for _ in range(steps):
        step()
    return (time.perf_counter() - t) / steps


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robots", type=int, default=100)
    p.add_argument("--steps", type=int, default=2000)
    args = p.parse_args(argv)
    n = args.robots
    kw = {"num_robots": n, "region": {"radius": 1.5 * np.sqrt(n / 100)}}
    env = make(**kw)
    env.reset_arrays(seed=0)
    venv = SwarmVecEnv([lambda: make(**kw)])
    venv.seed(0)
    venv.reset()
    zeros = np.zeros((n, 2))

    def env_step():
        if not env.agents:
            env.reset_arrays(seed=0)
        env.step_arrays(zeros)

    direct = np.median([_per_step(env_step, args.steps) for _ in range(5)])
    adapted = np.median([_per_step(lambda: venv.step(zeros), args.steps) for _ in range(5)])
    print(f"N = {n}: array path {direct * 1e6:.0f} µs/step, SwarmVecEnv {adapted * 1e6:.0f} µs/step, "
          f"overhead {(adapted - direct) * 1e6:.0f} µs ({adapted / direct - 1:.0%}); "
          f"{n / adapted:,.0f} agent-steps/s through the adapter")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
