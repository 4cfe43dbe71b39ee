"""The imitation+ppo curve's drop at the start of PPO: the DAgger model's score with and without PPO's
exploration noise (std 0.2 on the normalised action), on validation seeds, full episodes and 4 s windows.

    python scripts/curve_drop_probe.py        # docs/results/curve_drop.md
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from baselines.learned import LearnedPolicy
from baselines.rollout import run_episode
from swarm_region_env import SwarmRegionEnv, load_config


class Noisy:
    """The policy's deterministic action plus Gaussian noise of ``std`` (PPO's sampled action), clipped."""

    def __init__(self, base, std, seed):
        self.base, self.std, self.rng, self.name = base, std, np.random.default_rng(seed), f"noisy{std}"
    def reset(self, env, seed=None):
        self.base.reset(env, seed)
    def act(self, obs, idx):
        a = self.base.act(obs, idx)
        return np.clip(a + self.rng.normal(0, self.std, a.shape), -1, 1) if self.std else a
    def diagnostics(self, env):
        return {}

model = LearnedPolicy.load("docs/leaderboard/models/level3_door_n100_imitation_half.zip")
for window in (None, 4.0):
    for std in (0.0, 0.2):
        scores = []
        for seed in (500, 501, 502):
            over = {"num_robots": 100}
            if window:
                over.update(duration=window, start_time=float(np.random.default_rng(seed).uniform(0, 12)))
            env = SwarmRegionEnv(None, config=load_config("level3_door", **over))
            s = run_episode(env, Noisy(model, std, seed), seed=seed).summary
            scores.append((s["time_avg_fraction_in_formation"], s["collisions_per_robot"]))
        f, c = np.mean(scores, axis=0)
        print(f"window {window or 'full 16 s'}, std {std}: in formation (0.9) {f:.3f}, collisions/robot {c:.2f}",
              flush=True)
