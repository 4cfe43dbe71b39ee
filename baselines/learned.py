"""A saved SB3 model as a policy on the array path (same interface as the analytic controller)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from baselines.analytic import AnalyticController, residual_action
from baselines.policies import Policy
from swarm_region_env.env import SwarmRegionEnv


class LearnedPolicy(Policy):
    """Loads ``model.zip`` with its ``train_config.yaml`` and ``obs_rms.npz`` from the same folder.

    Actions are deterministic; in residual mode the analytic controller's action is added,
    exactly as during training.
    """

    def __init__(self, model, train_config: dict, obs_rms: dict | None, name: str = "learned") -> None:
        self.model = model
        self.train_config = train_config
        self.obs_rms = obs_rms
        self.name = name
        self.residual = AnalyticController() if train_config.get("residual") else None
        self.residual_scale = float(train_config.get("residual_scale", 0.25))

    @classmethod
    def load(cls, path: str | Path) -> LearnedPolicy:
        from stable_baselines3 import PPO, SAC, TD3

        path = Path(path)
        folder = path.parent
        cfg_path = folder / "train_config.yaml"
        cfg = yaml.safe_load(cfg_path.read_text()) if cfg_path.is_file() else {}
        algo = {"ppo": PPO, "sac": SAC, "td3": TD3}[cfg.get("algo", "ppo")]
        model = algo.load(path, device="cpu")
        rms_path = folder / "obs_rms.npz"
        rms = dict(np.load(rms_path)) if rms_path.is_file() else None
        return cls(model, cfg, rms, name=f"learned:{folder.name}")

    def reset(self, env: SwarmRegionEnv, seed: int | None = None) -> None:
        space = env.action_space(env.possible_agents[0])
        self._low, self._high = space.low.astype(float), space.high.astype(float)
        if self.residual is not None:
            self.residual.reset(env)

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        if self.obs_rms is None:
            return obs.astype(np.float32)
        o = (obs - self.obs_rms["mean"]) / np.sqrt(self.obs_rms["var"] + self.obs_rms["epsilon"])
        return np.clip(o, -self.obs_rms["clip"], self.obs_rms["clip"]).astype(np.float32)

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        # The adapter hands SB3 float32 observations; cast the same way before normalising.
        obs32 = obs.astype(np.float32).astype(np.float64)
        action, _ = self.model.predict(self.normalize(obs32), deterministic=True)
        action = np.clip(np.asarray(action, dtype=float), self._low, self._high)
        if self.residual is not None:
            action = residual_action(self.residual, obs, agent_indices, action, self.residual_scale, self._low,
                                     self._high)
        return action
