"""Train a shared policy for all robots with Stable-Baselines3 (PPO by default; SAC, TD3).

    swarm-region train --scenario door_circle --timesteps 200000 --seed 0 --out runs/ppo [--config train.yaml]
    python -m baselines.train --config configs/train/door_circle_ppo.yaml --out runs/ppo

Writes ``model.zip``, ``train_config.yaml`` (the config it was trained on), ``obs_rms.npz`` (the
VecNormalize statistics, when normalising), ``checkpoints/`` and ``tb/`` (tensorboard).
Timesteps count agent-steps: one env step of N robots is N timesteps.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from swarm_region_env import ConfigError, load_config


class Stage(BaseModel):
    """One curriculum stage: environment overrides for a share of the timesteps."""

    model_config = ConfigDict(extra="forbid")
    fraction: float = Field(gt=0, le=1, description="share of total_timesteps")
    overrides: dict[str, Any] = Field(default_factory=dict)


class TrainConfig(BaseModel):
    """A training run. ``env`` holds environment overrides (any SwarmConfig key)."""

    model_config = ConfigDict(extra="forbid")
    scenario: str = "door_circle"
    algo: Literal["ppo", "sac", "td3"] = "ppo"
    total_timesteps: int = Field(200_000, ge=1)
    seed: int = 0
    n_envs: int = Field(1, ge=1, description="environments (each with all its robots)")
    subprocess: bool = False
    env: dict[str, Any] = Field(default_factory=dict)
    curriculum: list[Stage] = Field(default_factory=list)
    normalize: bool = True
    residual: bool = False
    residual_scale: float = Field(0.25, gt=0)
    hyperparams: dict[str, Any] = Field(default_factory=dict)
    checkpoint_every: int = Field(50_000, ge=1, description="agent-steps between checkpoints")
    policy_net: list[int] = Field(default_factory=lambda: [64, 64])

    @classmethod
    def from_sources(cls, path: Path | None = None, overrides: dict[str, Any] | None = None,
                     **fields: Any) -> TrainConfig:
        """From a YAML file, then non-None ``fields``; ``overrides`` are merged into ``env``."""
        data: dict[str, Any] = {}
        if path is not None:
            if not Path(path).is_file():
                raise ConfigError(f"--config: file {str(path)!r} not found")
            data = yaml.safe_load(Path(path).read_text()) or {}
        data.update({k: v for k, v in fields.items() if v is not None})
        if overrides:
            data["env"] = {**data.get("env", {}), **overrides}
        try:
            cfg = cls.model_validate(data)
        except ValidationError as err:
            msgs = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in err.errors())
            raise ConfigError(f"invalid training config: {msgs}") from None
        load_config(cfg.scenario, **cfg.env)  # fail now, not after the first stage
        for stage in cfg.curriculum:
            load_config(cfg.scenario, **{**cfg.env, **stage.overrides})
        return cfg


def make_vec_env(cfg: TrainConfig, env_overrides: dict[str, Any]):
    from baselines.sb3_vec_env import SwarmVecEnv

    kw = {**cfg.env, **env_overrides}
    fns = [_EnvFactory(cfg.scenario, kw) for _ in range(cfg.n_envs)]
    return SwarmVecEnv(fns, subprocess=cfg.subprocess, residual=cfg.residual, residual_scale=cfg.residual_scale)


class _EnvFactory:
    """A picklable env builder (for worker processes)."""

    def __init__(self, scenario: str, overrides: dict[str, Any]) -> None:
        self.scenario, self.overrides = scenario, overrides

    def __call__(self):
        from swarm_region_env import make

        return make(self.scenario, **self.overrides)


def build_model(cfg: TrainConfig, venv, tb_dir: Path | None):
    from stable_baselines3 import PPO, SAC, TD3

    algo = {"ppo": PPO, "sac": SAC, "td3": TD3}[cfg.algo]
    params = dict(cfg.hyperparams)
    params.setdefault("policy_kwargs", {"net_arch": list(cfg.policy_net)})
    if cfg.algo == "ppo":
        params.setdefault("n_steps", 64)
        params.setdefault("batch_size", 2048)
    return algo("MlpPolicy", venv, seed=cfg.seed, tensorboard_log=str(tb_dir) if tb_dir else None, verbose=0,
                device="cpu", **params)


def train(cfg: TrainConfig, out: Path, progress: bool = True) -> Path:
    """Train and save; returns the path of ``model.zip``."""
    from stable_baselines3.common.callbacks import CheckpointCallback
    from stable_baselines3.common.vec_env import VecNormalize

    out.mkdir(parents=True, exist_ok=True)
    stages = cfg.curriculum or [Stage(fraction=1.0)]
    venv = make_vec_env(cfg, stages[0].overrides)
    if cfg.normalize:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, gamma=cfg.hyperparams.get("gamma", 0.99))
    model = build_model(cfg, venv, out / "tb")
    checkpoint = CheckpointCallback(max(1, cfg.checkpoint_every // venv.num_envs), str(out / "checkpoints"),
                                    name_prefix="model")
    for i, stage in enumerate(stages):
        if i > 0:
            new = make_vec_env(cfg, stage.overrides)
            if cfg.normalize:
                stats = venv
                new = VecNormalize(new, norm_obs=True, norm_reward=True, gamma=stats.gamma)
                new.obs_rms, new.ret_rms = stats.obs_rms, stats.ret_rms
            venv.close()
            venv = new
            model.set_env(venv)
        steps = max(1, round(stage.fraction * cfg.total_timesteps))
        model.learn(steps, callback=checkpoint, progress_bar=progress, reset_num_timesteps=(i == 0),
                    tb_log_name=f"{cfg.algo}")
    path = out / "model.zip"
    model.save(path)
    (out / "train_config.yaml").write_text(yaml.safe_dump(cfg.model_dump(), sort_keys=False))
    if cfg.normalize:
        np.savez(out / "obs_rms.npz", mean=venv.obs_rms.mean, var=venv.obs_rms.var, clip=venv.clip_obs,
                 epsilon=venv.epsilon)
    venv.close()
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", type=Path, default=None)
    p.add_argument("--scenario", default=None)
    p.add_argument("--timesteps", type=int, default=None)
    p.add_argument("--seed", type=int, default=None)
    p.add_argument("--algo", choices=("ppo", "sac", "td3"), default=None)
    p.add_argument("--out", type=Path, default=Path("runs/train"))
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    try:
        cfg = TrainConfig.from_sources(args.config, scenario=args.scenario, total_timesteps=args.timesteps,
                                       seed=args.seed, algo=args.algo)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"wrote {train(cfg, args.out, progress=not args.quiet)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
