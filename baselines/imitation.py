"""Imitation of the analytic controller: behaviour cloning and DAgger, a short torch loop.

The expert is the controller's velocity field, flow + κ (ẋ_r − flow) with ẋ_r of eq. 11 and κ = k_p /
the P loop's gain = 5, commanded as the level's own ``flow_velocity`` action
(:class:`baselines.analytic.ReferenceVelocityPolicy`), computed from the paper's observation of the
same state. The student is the policy network
of an SB3 PPO model (the same ``MlpPolicy``, extractor and ``net_arch`` as PPO), so the result is
saved as a PPO ``model.zip`` that ``swarm-region evaluate --model`` runs and that PPO could go on
training. (The ``imitation`` package 1.0.1 pins Stable-Baselines3 2.2, gymnasium 0.29 and pygame,
which clash with this project's SB3 2.9, gymnasium 1.x and pygame-ce.)

DAgger (Ross, Gordon, Bagnell 2011): ``rounds`` rounds; in round i each swarm acts with the expert
with probability β = ``beta``ⁱ for the whole round's window and with the student otherwise, and
every visited state of every robot is labelled with the expert's action; the student is refit on
everything gathered so far (``epochs`` passes, mean squared error between its mean action and the
label). ``beta: 1`` is behaviour cloning (the expert drives throughout). Agent-steps count every
robot's visited states, as PPO's timesteps do, so both families get the same budget.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from baselines.analytic import AnalyticController, reference_velocity_actions


class ImitationSettings(BaseModel):
    """DAgger's settings (``imitation:`` in a training YAML)."""

    model_config = ConfigDict(extra="forbid")
    rounds: int = Field(10, ge=1, description="rounds of gathering and refitting")
    beta: float = Field(0.5, ge=0, le=1, description="round i drives with the expert with probability beta^i "
                        "(1: behaviour cloning)")
    epochs: int = Field(2, ge=1, description="passes over all gathered data after each round")
    batch_size: int = Field(2048, ge=1)
    learning_rate: float = Field(1e-3, gt=0)
    max_updates: int = Field(4000, ge=1, description="at most this many gradient steps per round")


class Expert:
    """The reference-velocity expert over one :class:`~swarm_region_env.vector.SwarmVectorEnv`'s slots."""

    def __init__(self, venv) -> None:
        from baselines.analytic import analytic_config

        self.venv = venv
        self.controller = AnalyticController()
        self.controller.configure(analytic_config(venv.config, None), venv.num_rows)

    def actions(self) -> np.ndarray:
        """(K·P, 2) the expert's action of every slot (zeros in empty slots)."""
        return self.venv.to_slots(reference_velocity_actions(self.controller, self.venv.core))


def _actor_mean(policy, obs):
    """The policy's mean action (the deterministic one) for a batch of observations (a torch tensor)."""
    features = policy.extract_features(obs, policy.pi_features_extractor)
    return policy.action_net(policy.mlp_extractor.forward_actor(features))


def mse(policy, X: np.ndarray, Y: np.ndarray, rng: np.random.Generator, sample: int = 16384) -> float:
    """The mean squared error of the policy's mean action against the labels, on up to ``sample`` rows."""
    import torch

    rows = rng.choice(len(X), size=min(sample, len(X)), replace=False)
    with torch.no_grad():
        return float(torch.mean((_actor_mean(policy, torch.as_tensor(X[rows])) - torch.as_tensor(Y[rows])) ** 2))


def fit(policy, optimizer, X: np.ndarray, Y: np.ndarray, settings: ImitationSettings, rng: np.random.Generator
        ) -> float:
    """``settings.epochs`` passes (at most ``max_updates`` steps) of MSE between the policy's mean action on X
    (M, D) and the labels Y (M, 2); returns the mean loss of the last pass."""
    import torch

    n, batch = len(X), min(settings.batch_size, len(X))
    steps = min(settings.max_updates, settings.epochs * math.ceil(n / batch))
    losses = []
    for step in range(steps):
        if step % math.ceil(n / batch) == 0:
            order = rng.permutation(n)
        part = order[(step % math.ceil(n / batch)) * batch:][:batch]
        obs, target = torch.as_tensor(X[part]), torch.as_tensor(Y[part])
        loss = torch.mean((_actor_mean(policy, obs) - target) ** 2)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(float(loss.detach()))
    last = max(1, min(len(losses), math.ceil(n / batch)))
    return float(np.mean(losses[-last:]))


def train_imitation(cfg, out: Path, venv, model, progress: bool = False, report: str | None = None) -> dict[str, Any]:
    """DAgger on ``venv`` (a :class:`~baselines.sb3_vec_env.SwarmVecEnv` of in-process runners) into the
    policy of ``model`` (an SB3 PPO); writes ``curve.csv`` (one row per swarm episode) and ``imitation.csv``
    (one row per round: agent-steps, β, the share of swarms the expert drove, samples, and the mean squared
    error on all gathered data before and after the round's fit); returns the last round's numbers."""
    import torch
    from tqdm import tqdm

    from baselines.results import CURVE_KEYS
    from baselines.splits import training_seeds

    settings: ImitationSettings = cfg.imitation
    rng = np.random.default_rng(cfg.seed)
    torch.manual_seed(cfg.seed)
    policy = model.policy
    optimizer = torch.optim.Adam(policy.parameters(), lr=settings.learning_rate)
    experts = [Expert(runner.env) for runner in venv.runners]
    slots = [runner.slots for runner in venv.runners]
    P = [runner.env.slots for runner in venv.runners]
    per_round = max(1, math.ceil(cfg.total_timesteps / settings.rounds / venv.num_envs))
    venv.seed(training_seeds(cfg.seed))  # the training split: no evaluation seed among the swarms'
    obs = venv.reset()
    X, Y = [], []
    steps = 0
    with open(out / "curve.csv", "w", newline="") as cf, open(out / "imitation.csv", "w", newline="") as rf:
        curve, rounds = csv.writer(cf), csv.writer(rf)
        curve.writerow(["timesteps", *CURVE_KEYS])
        rounds.writerow(["round", "timesteps", "beta", "expert_share", "samples", "loss_before", "loss"])
        bar = tqdm(total=settings.rounds * per_round * venv.num_envs, disable=not progress, unit="agent-step")
        for r in range(settings.rounds):
            beta = settings.beta**r
            # which swarms the expert drives this round, one draw per swarm (a whole window each)
            drive = [np.repeat(rng.random(s // p) < beta, p) for s, p in zip(slots, P, strict=True)]
            driven = np.concatenate(drive)
            for _ in range(per_round):
                expert = np.concatenate([e.actions() for e in experts])
                active = np.concatenate([runner.env.active for runner in venv.runners])
                X.append(obs[active])
                Y.append(expert[active].astype(np.float32))
                action = expert
                if not driven.all():
                    with torch.no_grad():
                        student = _actor_mean(policy, torch.as_tensor(obs)).numpy()
                    action = np.where(driven[:, None], expert, np.clip(student, -1.0, 1.0))
                obs, _, _, infos = venv.step(action)
                steps += int(active.sum())
                bar.update(venv.num_envs)
                for info in infos:
                    if info.get("swarm_episode_end"):
                        s = info["swarm"]
                        curve.writerow([steps, *(f"{s.get(k, float('nan')):.6g}" for k in CURVE_KEYS)])
            data_x, data_y = np.concatenate(X), np.concatenate(Y)
            X, Y = [data_x], [data_y]
            before = mse(policy, data_x, data_y, rng)
            fit(policy, optimizer, data_x, data_y, settings, rng)
            loss = mse(policy, data_x, data_y, rng)
            rounds.writerow([r, steps, f"{beta:.6g}", f"{driven.mean():.4g}", len(data_x), f"{before:.6g}",
                             f"{loss:.6g}"])
            rf.flush()
            if report:
                print(f"{report}: DAgger round {r + 1} of {settings.rounds}, {steps / 1e6:.2f} M agent-steps, "
                      f"loss {loss:.4g}", flush=True)
        bar.close()
    return {"timesteps": steps, "loss": loss, "samples": len(data_x)}


__all__ = ["Expert", "ImitationSettings", "fit", "train_imitation"]
