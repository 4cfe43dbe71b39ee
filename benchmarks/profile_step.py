"""Where one single-swarm step's time goes: cProfile self time grouped by kind.

    python -m benchmarks.profile_step [--robots 100] [--steps 5000]

The swarm of ``swarm-region bench`` (door_circle scaled to N robots, one 2 ms physics step per env
step, zero actions, numba backend). cProfile adds its own cost to every Python call, so the total
here is above the step's real time; the shares are what to read.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats

import numpy as np

from baselines.bench import SCALED
from swarm_region_env import make

GROUPS = (
    ("compiled kernels (numba, incl. their dispatch)",
     lambda f, name: "swarm_region_env/kernels/" in f),
    ("numba boxing of returned arrays", lambda f, name: "numba" in f),
    ("pymunk C (step, body and arbiter I/O)", lambda f, name: f == "~" and "pymunk" in name),
    ("pymunk's Python wrappers (cffi, enum flags)", lambda f, name: "/pymunk/" in f or "_cffi_backend" in name
     or f.endswith("enum.py")),
    ("numpy", lambda f, name: "numpy" in f or (f == "~" and ("numpy" in name or "ufunc" in name))),
    ("this package's Python (dataclasses included)", lambda f, name: "swarm_region_env/" in f or "baselines/" in f
     or f == "<string>"),
)


def profile(robots: int, steps: int) -> tuple[dict[str, float], float]:
    """Self time per step (µs) of each group, and the profiled total per step."""
    env = make("door_circle", num_robots=robots, **SCALED)
    env.reset_arrays(seed=0)
    zeros = np.zeros((robots, 2))

    def run(n: int) -> None:
        for _ in range(n):
            if not env.agents:
                env.reset_arrays(seed=0)
            env.step_arrays(zeros)

    run(200)
    prof = cProfile.Profile()
    prof.runcall(run, steps)
    stats = pstats.Stats(prof).stats
    out = {name: 0.0 for name, _ in GROUPS}
    out["other"] = 0.0
    for (filename, _, funcname), (_, _, tottime, _, _) in stats.items():
        group = next((name for name, match in GROUPS if match(filename, funcname)), "other")
        out[group] += tottime / steps * 1e6
    return out, sum(out.values())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, default=100, help="swarm size N (default 100)")
    parser.add_argument("--steps", type=int, default=5000, help="steps profiled (default 5000)")
    args = parser.parse_args(argv)
    groups, total = profile(args.robots, args.steps)
    print(f"N = {args.robots}: {total:.0f} µs per step under cProfile, self time by kind")
    print("| kind | µs/step | share |\n|---|---|---|")
    for name, us in sorted(groups.items(), key=lambda kv: -kv[1]):
        print(f"| {name} | {us:.1f} | {us / total:.0%} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
