"""Cost of the SB3 adapter over stepping the vector env's array path directly.

    python -m benchmarks.bench_adapter [--swarms 32] [--robots 10] [--steps 500]

Both step level 0 (K swarms of N robots, learner interface) with zero actions; the adapter adds the
float32 batch SB3 consumes, episode bookkeeping and a fresh info dict per slot. Median of 5 repeats.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from baselines.sb3_vec_env import make_sb3_env
from swarm_region_env import make_vector


def _per_step(step, steps: int) -> float:
    step()
    t = time.perf_counter()
    for _ in range(steps):
        step()
    return (time.perf_counter() - t) / steps


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--swarms", type=int, default=32)
    p.add_argument("--robots", type=int, default=10)
    p.add_argument("--steps", type=int, default=500)
    args = p.parse_args(argv)
    kw = {"num_robots": args.robots, "duration": 4.0}
    venv = make_vector("level0_static", args.swarms, **kw)
    venv.reset_arrays(seed=0)
    sb3 = make_sb3_env("level0_static", args.swarms, **kw)
    sb3.seed(0)
    sb3.reset()
    zeros = np.zeros((venv.num_rows, 2))
    direct = np.median([_per_step(lambda: venv.step_arrays(zeros), args.steps) for _ in range(5)])
    adapted = np.median([_per_step(lambda: sb3.step(zeros), args.steps) for _ in range(5)])
    rows = venv.num_rows
    print(f"K = {args.swarms} × N = {args.robots}: array path {direct * 1e6:.0f} µs/step, SwarmVecEnv "
          f"{adapted * 1e6:.0f} µs/step, overhead {(adapted - direct) * 1e6:.0f} µs ({adapted / direct - 1:.0%}); "
          f"{rows / adapted:,.0f} agent-steps/s through the adapter")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
