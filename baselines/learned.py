"""A saved SB3 model as a policy on the array path (the :class:`~baselines.policies.Policy` interface)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from baselines.algorithms import algorithm
from baselines.analytic import AnalyticController, residual_action
from baselines.policy import Policy
from swarm_region_env.config import SwarmConfig, load_config, load_yaml


class LearnedPolicy(Policy):
    """Loads ``model.zip`` with its ``train_config.yaml`` and ``obs_rms.npz`` from the same folder.

    Actions are deterministic, from one forward pass of the policy network for all robots per step
    (no gradients, one torch thread); in residual mode the analytic controller's action is added,
    exactly as during training.
    """

    def __init__(self, model, train_config: dict[str, Any], obs_rms: dict | None, name: str = "learned") -> None:
        self.model = model
        self.train_config = train_config
        self.obs_rms = obs_rms
        self.name = name
        self.residual = AnalyticController() if train_config.get("residual") else None
        self.residual_scale = float(train_config.get("residual_scale", 0.25))

    @staticmethod
    def files(path: str | Path) -> tuple[Path, Path, str]:
        """The training config and the observation statistics of a saved model, and its name: beside a
        shipped ``<name>.zip`` they are ``<name>.yaml`` and ``<name>.obs_rms.npz``; beside a training run's
        ``model.zip`` (``swarm-region train``'s output) ``train_config.yaml`` and ``obs_rms.npz``, and the
        name is the run's folder."""
        path = Path(path)
        own = path.with_suffix(".yaml")
        if path.stem != "model" and own.is_file():
            return own, path.with_suffix(".obs_rms.npz"), path.stem
        return path.parent / "train_config.yaml", path.parent / "obs_rms.npz", path.parent.name

    @classmethod
    def load(cls, path: str | Path) -> LearnedPolicy:
        import torch

        torch.set_num_threads(1)
        path = Path(path)
        cfg_path, rms_path, name = cls.files(path)
        cfg = load_yaml(cfg_path.read_text()) if cfg_path.is_file() else {}
        model = algorithm(cfg.get("algo", "ppo")).load(path, device="cpu")
        rms = dict(np.load(rms_path)) if rms_path.is_file() else None
        return cls(model, cfg, rms, name=name)

    def task_config(self, **overrides: Any) -> SwarmConfig:
        """The task the model was trained for (its scenario and ``env``), without the training-only keys."""
        tc = self.train_config
        return load_config(tc.get("scenario", "door_circle"), **{**tc.get("env", {}), **overrides})

    def reset(self, env, seed: int | None = None) -> None:
        space = env.action_space(env.possible_agents[0])
        self._low, self._high = space.low.astype(float), space.high.astype(float)
        self._env = env
        if self.residual is not None:
            self.residual.configure(env.config, len(env.possible_agents))

    def _forward(self, obs):
        """The deterministic action of every row in one forward pass. For PPO's Gaussian policy that is
        the actor network's mean (SB3's predict builds a distribution object per call, which costs
        more than the network at these sizes); other algorithms go through their ``_predict``."""
        policy = self.model.policy
        if self.train_config.get("algo", "ppo") in ("ppo", "imitation") and hasattr(policy, "mlp_extractor"):
            features = policy.extract_features(obs, policy.pi_features_extractor)
            return policy.action_net(policy.mlp_extractor.forward_actor(features))
        return policy._predict(obs, deterministic=True)

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        if self.obs_rms is None:
            return obs.astype(np.float32)
        o = (obs - self.obs_rms["mean"]) / np.sqrt(self.obs_rms["var"] + self.obs_rms["epsilon"])
        return np.clip(o, -self.obs_rms["clip"], self.obs_rms["clip"]).astype(np.float32)

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        import torch

        # The adapter hands SB3 float32 observations; cast the same way before normalising.
        obs32 = obs.astype(np.float32).astype(np.float64)
        with torch.no_grad():
            tensor = torch.as_tensor(self.normalize(obs32))
            action = self._forward(tensor).numpy()
        action = np.clip(np.asarray(action, dtype=float).reshape(len(obs), -1), self._low, self._high)
        if self.residual is not None:
            paper = self._env.core.paper_observations()
            action = residual_action(self.residual, paper, agent_indices, action, self.residual_scale, self._low,
                                     self._high)
        return action
