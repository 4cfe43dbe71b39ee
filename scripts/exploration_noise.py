"""Learned models scored with the exploration noise PPO trains them with, beside their deterministic score.

    python scripts/exploration_noise.py docs/leaderboard/models/level3_door_n100_imitation_half.zip \
        --std 0.2019 --episodes 8 --split validation [--window 4]
    python scripts/exploration_noise.py runs/curves/<run>/seed0/checkpoints/*/model.zip --std own --window 2 \
        --json runs/late_fall.json

A training curve (``curve.csv``) records the episodes PPO collects, whose actions are drawn from its
Gaussian around the network's mean; an evaluation takes the mean. This evaluates each model both ways on
the same seeds: deterministically, and with N(0, std²) added to each normalised action component before
the clip to the box (``init_log_std: -1.6`` is std 0.2019; ``--std own`` is the model's own learned std,
per component, as its last rollouts drew). The noise is seeded per episode. ``--window W``: episodes of W
seconds starting anywhere in the level's episode they fit in (drawn by each seed), as the training windows
of a family's ``train_env: {duration: W}`` are, instead of the level's full episodes.

Each line: the formation score and its phases (full episodes only: a window's schedule time does not start
at 0), in formation at 0.9 r·s, collisions per robot and the return per robot of the learner's own reward
(what PPO maximises), IQMs over the episodes; and ``mean_outside_box``, the share of the network's mean action
components outside the action box over all steps (a Gaussian policy whose mean leaves the box acts at its
bound however wide its noise, since the sample is clipped).
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from baselines.evaluate import evaluate_policy
from baselines.leaderboard import collect
from baselines.learned import LearnedPolicy
from baselines.results import iqm
from swarm_region_env import load_config

KEYS = ("formation_score", "formation_score_gathering", "formation_score_manoeuvre", "formation_score_holding",
        "time_avg_fraction_in_formation", "collisions_per_robot", "return_per_robot")
WINDOW_KEYS = ("formation_score", "time_avg_fraction_in_formation", "collisions_per_robot", "return_per_robot")


class NoisyPolicy(LearnedPolicy):
    """A learned policy whose mean action gets seeded Gaussian noise of ``std`` (a scalar, or one per action
    component) per component."""

    std: float | np.ndarray = 0.0
    _rng = np.random.default_rng(0)
    outside = 0  # components of the network's mean action outside the box (they act at its bound), so far
    components = 0

    def reset(self, env, seed: int | None = None) -> None:
        super().reset(env, seed)
        self._rng = np.random.default_rng(seed)

    def _forward(self, obs):
        import torch

        mean = super()._forward(obs)
        m = mean.detach().cpu().numpy()
        self.outside += int(((m < self._low) | (m > self._high)).sum())
        self.components += m.size
        noise = self._rng.normal(0.0, 1.0, tuple(mean.shape)) * self.std
        return mean + torch.as_tensor(noise, dtype=mean.dtype)

    def own_std(self) -> np.ndarray:
        """(A,) the model's learned std per normalised action component (a Gaussian PPO policy's
        ``exp(log_std)``)."""
        log_std = getattr(self.model.policy, "log_std", None)
        if log_std is None:
            raise SystemExit("--std own: this model has no learned log_std (not a Gaussian PPO policy); "
                             "give a number")
        return np.exp(log_std.detach().cpu().numpy().astype(float))


def parse_std(text: str) -> str | float:
    if text == "own":
        return text
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a std ≥ 0 or 'own', got {text!r}") from None
    if not np.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"expected a std ≥ 0 or 'own', got {text!r}")
    return value


def score(model: str, std: str | float, episodes: int, split: str, window: float | None) -> dict:
    """One model's IQMs with noise ``std`` (0: deterministic) on ``episodes`` seeds of ``split``."""
    policy = NoisyPolicy.load(model)
    policy.std = policy.own_std() if std == "own" else float(std)
    policy.name = "std=" + "/".join(f"{s:.4g}" for s in np.atleast_1d(policy.std))
    scenario, overrides = policy.train_config["scenario"], dict(policy.train_config.get("env") or {})
    if window is not None:
        length = load_config(scenario, **overrides).duration
        if not 0 < window <= length:
            raise SystemExit(f"--window: expected seconds in (0, {length:g}] (the level's episode), got {window}")
        overrides.update(duration=window, start_time=[0.0, length - window])
    with tempfile.TemporaryDirectory() as tmp:
        evaluate_policy(policy, scenario, split=split, episodes=episodes, overrides=overrides, out=Path(tmp))
        rows = collect(Path(tmp))
    keys = WINDOW_KEYS if window is not None else KEYS
    # the IQM over episodes of every key, the return too (the board's rows leave the learner's own reward out)
    values = {k: iqm(np.array([r[k] for r in rows], dtype=float)) for k in keys
              if all(r.get(k) is not None for r in rows)}
    if policy.components == 0:
        raise RuntimeError("the evaluation did not run this process's policy; the box share cannot be counted")
    values["mean_outside_box"] = policy.outside / policy.components
    return {"model": model, "std": policy.name.removeprefix("std="), "window": window, **values}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("models", nargs="+", help="model.zip files (each with its train_config.yaml and obs_rms.npz)")
    p.add_argument("--std", type=parse_std, default=float(np.exp(-1.6)),
                   help="noise std per normalised component, or 'own' (the model's learned std)")
    p.add_argument("--episodes", type=int, default=8)
    p.add_argument("--split", default="validation", choices=("validation", "test"))
    p.add_argument("--window", type=float, default=None, help="seconds: training-like windows, not full episodes")
    p.add_argument("--json", type=Path, default=None, help="also write the lines as a JSON list here")
    args = p.parse_args()

    lines = []
    for model in args.models:
        for std in (0.0, args.std):
            line = score(model, std, args.episodes, args.split, args.window)
            lines.append(line)
            print(json.dumps(line), flush=True)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(lines, indent=1) + "\n")


if __name__ == "__main__":
    main()
