"""What ``pymunk_native`` (an env step's physics steps as one compiled call through pymunk's C
functions) gains end to end: the env's array step with it and without it (pymunk's public
``Space.step`` and ``pymunk.batch``), timed in turn within each round, medians over rounds.

    python -m benchmarks.bench_native [--sizes 10 100 1000] [--swarms 64] [--repeats 5]

One swarm of N robots (door_circle at the paper's density, one 2 ms physics step per env step,
zero actions), and K swarms × 10 robots through ``make_vector``; then the same at the learning
levels' 20 physics steps per env step (level3_door, N = 100), where the compiled loop runs 20 times
per call.
"""

from __future__ import annotations

import argparse

import numpy as np

from baselines.bench import SCALED, _medians
from swarm_region_env import make, make_vector, pymunk_native


def _stepper(native: bool, factory):
    saved = pymunk_native.AVAILABLE
    pymunk_native.AVAILABLE = native and saved  # read when the world is built
    try:
        env = factory()
    finally:
        pymunk_native.AVAILABLE = saved
    env.reset_arrays(seed=0)
    if hasattr(env, "num_rows"):  # a batch resets its swarms itself
        zeros = np.zeros((env.num_rows, 2))
        return lambda: env.step_arrays(zeros)

    def step():  # a single swarm: one action per live robot (a level loses robots under zero actions)
        env.step_arrays(np.zeros((len(env.agents), 2)))
        if not env.agents:
            env.reset_arrays(seed=0)
    return step


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000])
    p.add_argument("--swarms", type=int, default=64)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--min-time", type=float, default=0.3, help="seconds per timing (default 0.3)")
    args = p.parse_args(argv)
    if not pymunk_native.AVAILABLE:
        raise SystemExit("pymunk_native is not available here (numba missing, or pymunk's layout moved)")
    cases = {}
    for n in args.sizes:
        def one(n=n):
            return make("door_circle", num_robots=n, **SCALED)
        cases[f"1 × {n}"] = one
    cases[f"{args.swarms} × 10"] = lambda: make_vector("door_circle", num_swarms=args.swarms, num_robots=10,
                                                        auto_reset=True, **SCALED)
    cases["level3_door 1 × 100, 20 physics steps"] = lambda: make("level3_door", num_robots=100)
    print("| case | with pymunk_native (µs/step) | pymunk's public path (µs/step) | gain |")
    print("|---|---|---|---|")
    for name, factory in cases.items():
        t = _medians({"native": _stepper(True, factory), "public": _stepper(False, factory)}, args.repeats,
                     args.min_time)
        print(f"| {name} | {t['native'] * 1e6:,.0f} | {t['public'] * 1e6:,.0f} | {t['public'] / t['native']:.2f}× |",
              flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
