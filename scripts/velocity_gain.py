"""The gain κ of the controller's velocity field as a level's action (the imitation expert), swept on
training seeds (not the held-out evaluation seeds 1000..).

    python scripts/velocity_gain.py --level level3_door --num-robots 100 --gains 1 2 3 4 5 6 10 --seeds 0 1 2 3

Each row: the mean over the seeds of the formation score, the fraction within 2 cm and collisions per
robot of :class:`baselines.analytic.ReferenceVelocityPolicy` with that κ (the default is k_p / the P
loop's gain = 5).
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.analytic import ReferenceVelocityPolicy
from baselines.rollout import run_episode
from swarm_region_env import make

KEYS = ("time_avg_fraction_in_formation", "time_avg_fraction_inside", "collisions_per_robot")


def episode(job: tuple[str, int, float, int]) -> tuple[float, ...]:
    level, n, gain, seed = job
    summary = run_episode(make(level, num_robots=n), ReferenceVelocityPolicy(gain), seed=seed).summary
    return tuple(summary[k] for k in KEYS)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--level", default="level3_door")
    p.add_argument("--num-robots", type=int, default=100)
    p.add_argument("--gains", type=float, nargs="+", default=[1, 2, 3, 4, 5, 6, 10])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args()
    jobs = [(args.level, args.num_robots, g, s) for g in args.gains for s in args.seeds]
    with ProcessPoolExecutor(args.workers) as pool:
        values = np.array(list(pool.map(episode, jobs))).reshape(len(args.gains), len(args.seeds), len(KEYS))
    print(f"| κ | in formation | within 2 cm | collisions/robot |  ({args.level}, N = {args.num_robots}, "
          f"seeds {args.seeds})\n|---|---|---|---|")
    for g, rows in zip(args.gains, values.mean(axis=1), strict=True):
        print(f"| {g:g} | {rows[0]:.3f} | {rows[1]:.3f} | {rows[2]:.2f} |")


if __name__ == "__main__":
    main()
