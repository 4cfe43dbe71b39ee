"""Does a student lose at a size because its actions are too large there? Scale them and see.

    python scripts/action_scale_probe.py \
        docs/leaderboard/experiments/standard_mix/models/level3_door_mixed_imitation_ppo.zip \
        --robots 200 --scales 1.0 0.75 0.65

Runs the model at N robots on the held-out seeds 1000..1000+episodes−1 with its actions times each
factor and prints the mean formation score and collisions per robot (docs/benchmark.md, the transfer
section).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.learned import LearnedPolicy
from baselines.rollout import run_episode
from swarm_region_env.env import SwarmRegionEnv


def probe(model: str, robots: int, scales: list[float], episodes: int = 4) -> dict[float, tuple[float, float]]:
    """Scale → (mean formation score, mean collisions per robot) over the held-out episodes."""
    policy = LearnedPolicy.load(model)
    env = SwarmRegionEnv(None, config=policy.task_config(num_robots=robots))
    act = policy.act
    out = {}
    for scale in scales:
        policy.act = lambda obs, idx, s=scale: act(obs, idx) * s
        rows = [run_episode(env, policy, seed=1000 + k).summary for k in range(episodes)]
        out[scale] = (float(np.mean([r["time_avg_fraction_in_formation"] for r in rows])),
                      float(np.mean([r["collisions_per_robot"] for r in rows])))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("model")
    p.add_argument("--robots", type=int, default=200)
    p.add_argument("--scales", type=float, nargs="+", default=[1.0, 0.75])
    p.add_argument("--episodes", type=int, default=4)
    args = p.parse_args(argv)
    for scale, (score, collisions) in probe(args.model, args.robots, args.scales, args.episodes).items():
        print(f"N = {args.robots}, actions × {scale}: formation {score:.3f}, collisions per robot {collisions:.2f}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
