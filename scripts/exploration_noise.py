"""A learned model scored with the exploration noise PPO trains it with, beside its deterministic score.

    python scripts/exploration_noise.py docs/leaderboard/models/level3_door_n100_imitation_half.zip \
        --std 0.2019 --episodes 8 --split validation [--window 4]

A training curve (``curve.csv``) records the episodes PPO collects, whose actions are drawn from its
Gaussian around the network's mean; an evaluation takes the mean. This evaluates one model both ways on
the same seeds: deterministically, and with N(0, std²) added to each normalised action component before
the clip to the box (``init_log_std: -1.6`` is std 0.2019). The noise is seeded per episode. ``--window W``:
episodes of W seconds starting anywhere in the level's episode they fit in (drawn by each seed), as the
training windows of a family's ``train_env: {duration: W}`` are, instead of the level's full episodes.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from baselines.evaluate import evaluate_policy
from baselines.learned import LearnedPolicy
from swarm_region_env import load_config

KEYS = ("formation_score", "time_avg_fraction_in_formation", "collisions_per_robot")


class NoisyPolicy(LearnedPolicy):
    """A learned policy whose mean action gets seeded Gaussian noise of ``std`` per component."""

    std = 0.0
    _rng = np.random.default_rng(0)

    def reset(self, env, seed: int | None = None) -> None:
        super().reset(env, seed)
        self._rng = np.random.default_rng(seed)

    def _forward(self, obs):
        import torch

        mean = super()._forward(obs)
        return mean + torch.as_tensor(self._rng.normal(0.0, self.std, tuple(mean.shape)), dtype=mean.dtype)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("model", help="a model.zip (its train_config.yaml and obs_rms.npz beside it)")
    p.add_argument("--std", type=float, default=float(np.exp(-1.6)), help="noise std per normalised component")
    p.add_argument("--episodes", type=int, default=8)
    p.add_argument("--split", default="validation", choices=("validation", "test"))
    p.add_argument("--window", type=float, default=None, help="seconds: training-like windows, not full episodes")
    args = p.parse_args()

    for std in (0.0, args.std):
        policy = NoisyPolicy.load(args.model)
        policy.std, policy.name = std, f"std={std:.4g}"
        scenario, overrides = policy.train_config["scenario"], dict(policy.train_config.get("env") or {})
        if args.window is not None:
            length = load_config(scenario, **overrides).duration
            if not 0 < args.window <= length:
                raise SystemExit(f"--window: expected seconds in (0, {length:g}] (the level's episode), "
                                 f"got {args.window}")
            overrides.update(duration=args.window, start_time=[0.0, length - args.window])
        row = evaluate_policy(policy, scenario, split=args.split, episodes=args.episodes, overrides=overrides)
        scores = {k: row[k]["iqm"] if isinstance(row.get(k), dict) else row.get(k) for k in KEYS}
        print(policy.name, f"window {args.window:g} s" if args.window else "full episodes", json.dumps(scores),
              flush=True)


if __name__ == "__main__":
    main()
