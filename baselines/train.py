"""Train a shared policy for all robots with Stable-Baselines3 (PPO by default; SAC, TD3).

    swarm-region train --config configs/train/smoke.yaml --seed 0 --out runs/smoke
    python -m baselines.train --config configs/train/level1_ppo.yaml --seed 3 --out runs/l1/ppo/seed3

Writes ``model.zip``, ``train_config.yaml`` (the config it was trained on, with the seed), ``provenance.json``
(the commit, command line, package versions and the first seed of the training split it reset with),
``obs_rms.npz`` (the VecNormalize statistics, when normalising), ``curve.csv`` (one row per swarm
episode: the agent-steps so far and the episode's metrics), ``checkpoints/<agent-steps>/`` (each a loadable
run: model, config and observation statistics, every ``checkpoint_every`` agent-steps) and ``tb/`` (tensorboard).
Timesteps count agent-steps: one step of K swarms of N robots is K·N timesteps. ``env`` holds the
overrides that define the task (kept when the model is evaluated); ``train_env`` those for training
only, such as a random start phase and short episodes.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from baselines.algorithms import ALGORITHMS, algorithm
from baselines.callbacks import (
    checkpoint_callback,
    curve_callback,
    freeze_normalization_callback,
    lr_schedule_callback,
    report_callback,
    std_schedule_callback,
)
from baselines.imitation import ImitationSettings
from baselines.splits import training_seeds
from swarm_region_env.config import ConfigError, deep_merge, load_config, load_yaml, scenario_names


class Stage(BaseModel):
    """One curriculum stage: training-only environment overrides for a share of the timesteps, and the swarms
    it trains on. SB3 keeps one rollout buffer through a run, so every stage has the same number of robots
    stepped together: a stage at a smaller ``num_robots`` takes more swarms (10 × 80, 20 × 40, …, 100 × 8)."""

    model_config = ConfigDict(extra="forbid")
    fraction: float = Field(gt=0, le=1, description="share of total_timesteps")
    overrides: dict[str, Any] = Field(default_factory=dict, description="task keys for this stage (num_robots, …)")
    num_swarms: int | None = Field(None, ge=1, description="swarms in this stage (None: the run's num_swarms)")


class StdSchedule(BaseModel):
    """PPO's action std set by a schedule instead of learnt: linear in agent-steps from the policy's initial
    std (``policy_kwargs.log_std_init``, or ``init_log_std``) to ``final``, reached after ``fraction`` of
    ``total_timesteps``, then held: for a policy whose learnt std moves too slowly to shrink (ppo-tuned's goes
    from 0.82 to 0.77 in 10 M agent-steps), while evaluation takes its mean alone. What it changed there:
    docs/results/late_fall.md."""

    model_config = ConfigDict(extra="forbid")
    final: float = Field(gt=0, description="the std at the schedule's end, on the normalised action")
    fraction: float = Field(1.0, gt=0, le=1, description="share of total_timesteps over which the std goes there")


class LearningRateSchedule(BaseModel):
    """The learning rate annealed: linear in agent-steps from ``hyperparams.learning_rate`` (the algorithm's
    default without it) to ``final``, reached after ``fraction`` of ``total_timesteps``, then held (CleanRL's
    PPO anneals to 0 over the run by default; SB3 keeps it constant unless given a schedule)."""

    model_config = ConfigDict(extra="forbid")
    final: float = Field(ge=0, description="the learning rate at the schedule's end")
    fraction: float = Field(1.0, gt=0, le=1, description="share of total_timesteps over which it goes there")


class TrainConfig(BaseModel):
    """A training run; every key is documented by its description (``swarm-region train --help``)."""

    model_config = ConfigDict(extra="forbid")
    scenario: str = Field("level0_static", description="a scenario name (swarm-region scenarios)")
    algo: Literal["ppo", "sac", "td3", "imitation"] = Field(
        "ppo", description="an SB3 algorithm, or imitation (behaviour cloning / DAgger of the analytic "
        "controller's reference velocity; baselines.imitation), saved as a PPO model")
    total_timesteps: int = Field(200_000, ge=1, description="agent-steps, met to within one rollout")
    seed: int = Field(0, ge=0)
    num_swarms: int = Field(16, ge=1, description="swarms stepped together (each robot a sample)")
    mixed_sizes: dict[int, int] | None = Field(
        None, description="train over mixed swarm sizes: {num_robots: swarms of that size}, e.g. {10: 16, 20: 8, "
        "50: 4, 100: 2}; each size a batch of its own geometry (scale_geometry), all in one VecEnv; replaces "
        "num_swarms, and env's num_robots is the size the model is evaluated at by default")
    workers: int = Field(1, ge=1, description="processes sharing the swarms (1: in this process)")
    env: dict[str, Any] = Field(default_factory=dict, description="task overrides, kept at evaluation")
    train_env: dict[str, Any] = Field(default_factory=dict, description="overrides for training only")
    stagger: bool = Field(
        False, description="spread the training swarms' episodes over the episode's length (swarm j of K has its "
        "first episode cut, truncated, after j/K of it; baselines.sb3_vec_env), so that each rollout holds every "
        "phase of the episode; false: swarms that reset together stay in step, and a rollout of n_steps shorter "
        "than the episode sees one phase of it")
    curriculum: list[Stage] = Field(
        default_factory=list, description="stages trained in order, each a share of total_timesteps with its own "
        "task keys and swarm count (the same robots stepped together in every stage); empty: one stage")
    normalize: bool = Field(True, description="VecNormalize observations and rewards")
    normalize_obs: bool | None = Field(None, description="VecNormalize the observations (None: as normalize); "
                                       "false for the neighbor_set extractor, which reads the mask as 0/1")
    normalize_until: int | None = Field(
        None, ge=0, description="with normalize: agent-steps after which VecNormalize's running statistics "
        "(observations and returns) stop updating, checked at each rollout's start, and are applied as they "
        "are from then on; None: they update for the whole run")
    extractor: Literal["flat", "neighbor_set", "neighbor_graph"] = Field(
        "flat", description="the policy's input: the flat observation (an MLP), Deep Sets over the neighbour "
        "slots (baselines.extractors.NeighborSetExtractor), or one round of graph attention over them "
        "(NeighborGraphExtractor), then the MLP of policy_net")
    extractor_kwargs: dict[str, Any] = Field(default_factory=dict, description="keywords of the extractor")
    residual: bool = Field(False, description="learn a correction added to the analytic controller's force")
    residual_scale: float = Field(0.25, gt=0, description="the learned action's share of the force bound")
    hyperparams: dict[str, Any] = Field(default_factory=dict, description="SB3 keyword arguments")
    checkpoint_every: int = Field(1_000_000, ge=1, description="agent-steps between checkpoints")
    policy_net: list[int] = Field(default_factory=lambda: [64, 64])
    imitation: ImitationSettings = Field(default_factory=ImitationSettings, description="algo imitation's settings")
    init_from: str | None = Field(
        None, description="start PPO from this saved model's policy (its actor, extractor and critic weights; "
        "the same policy_net, extractor and observation normalisation), e.g. an imitation run's model.zip: a "
        "path, relative to the training YAML's folder or the current one")
    init_log_std: float | None = Field(None, description="with init_from: set the policy's log std to this (a "
                                       "cloned policy's std is 1, which would bury what it learnt in noise)")
    std_schedule: StdSchedule | None = Field(None, description="algo ppo: set the action std by a schedule, not "
                                             "learnt ({final, fraction}; StdSchedule); None: learnt")
    lr_schedule: LearningRateSchedule | None = Field(
        None, description="anneal the learning rate ({final, fraction}; LearningRateSchedule); None: constant")
    family: str | None = Field(None, description="the family file this config was composed from "
                               "(configs/train/families/; baselines.families), which names its rows")
    tuning: dict[str, Any] | None = Field(
        None, description="the search on validation seeds that chose this config (baselines.tuning writes it: "
        "trials, agent_steps_per_trial, validation_seeds, score, study; a family adds ``probed``, the keys it "
        "changed after the search on one-seed validation probes); recorded in the run's rows, not used")

    @classmethod
    def from_family(cls, family: str, level: str, size: int | str, seed: int = 0, runs: Path | None = None,
                    overrides: dict[str, Any] | None = None) -> TrainConfig:
        """A family's config on a level at a size (:func:`baselines.families.compose`); a second stage starts
        from its first stage's run of the same level, size and seed under ``runs``
        (``runs/<level>_n<size>_<first>/seed<S>/model.zip``)."""
        from baselines.families import compose, run_name

        data, first = compose(family, level, size, seed)
        if first is not None:
            if runs is None:
                raise ConfigError(f"family {family!r} starts from {first!r}'s run: give the folder of runs it is in")
            data["init_from"] = str(Path(runs) / run_name(first, level, size) / f"seed{seed}" / "model.zip")
        return cls.from_sources(None, overrides, **data)

    @classmethod
    def from_sources(cls, path: Path | None = None, overrides: dict[str, Any] | None = None,
                     **fields: Any) -> TrainConfig:
        """From a YAML file, then non-None ``fields``, then ``overrides`` (``--set``), merged at any depth:
        a key whose first part names a training key (``num_swarms``, ``hyperparams.gamma``,
        ``train_env.duration``) sets that; any other (``num_robots``, ``region.radius``) is a task key,
        merged into ``env``."""
        data: dict[str, Any] = {}
        if path is not None:
            if not Path(path).is_file():
                raise ConfigError(f"--config: file {str(path)!r} not found")
            try:
                data = load_yaml(Path(path).read_text()) or {}
            except yaml.YAMLError as err:
                raise ConfigError(f"--config: {path} is not valid YAML: {str(err).splitlines()[0]}") from None
            if not isinstance(data, dict):
                raise ConfigError(f"--config: {path} must hold a mapping of training keys, got {type(data).__name__}")
        data.update({k: v for k, v in fields.items() if v is not None})
        if data.get("init_from"):  # "{seed}" in the path: the run of the same seed
            data["init_from"] = str(data["init_from"]).replace("{seed}", str(data.get("seed", 0)))
            if path is not None and not Path(data["init_from"]).is_absolute():
                beside = Path(path).parent / data["init_from"]
                if beside.is_file():
                    data["init_from"] = str(beside)
        for key, value in (overrides or {}).items():
            if key.split(".", 1)[0] in cls.model_fields:
                data = deep_merge(data, {key: value})
            else:
                data["env"] = deep_merge(data.get("env") or {}, {key: value})
        try:
            cfg = cls.model_validate(data)
        except ValidationError as err:
            msgs = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in err.errors())
            raise ConfigError(f"invalid training config: {msgs}") from None
        scenario_names(cfg.scenario)
        cfg.check_stages()
        for n, k in (cfg.mixed_sizes or {}).items():
            if n < 1 or k < 1:
                raise ConfigError(f"mixed_sizes: expected positive sizes and swarm counts, got {n}: {k}")
            load_config(cfg.scenario, **{**cfg.stage_env(), "num_robots": n})
        if cfg.algo == "imitation" and (cfg.norm_obs or cfg.workers > 1 or cfg.curriculum or cfg.residual):
            raise ConfigError("algo imitation: learns from raw observations in one process, without curriculum or "
                              "residual; set normalize_obs: false (or normalize: false), workers: 1")
        if cfg.mixed_sizes and cfg.workers > 1:
            raise ConfigError("workers: mixed_sizes runs its batches in one process; use workers: 1")
        if cfg.init_from is not None and (cfg.algo != "ppo" or not cfg.init_from.endswith(".zip")):
            raise ConfigError(f"init_from: {cfg.init_from!r} must be a saved model .zip to start PPO from "
                              f"(algo ppo; got algo {cfg.algo!r})")
        if cfg.std_schedule is not None and cfg.algo != "ppo":
            raise ConfigError(f"std_schedule: sets a Gaussian policy's std, for algo ppo only (got algo {cfg.algo!r}); "
                              "remove it")
        if cfg.lr_schedule is not None and cfg.algo == "imitation":
            raise ConfigError("lr_schedule: anneals an SB3 algorithm's hyperparams.learning_rate; algo 'imitation' "
                              "sets its own (imitation.learning_rate): remove lr_schedule")
        if cfg.normalize_until is not None and not cfg.normalize:
            raise ConfigError("normalize_until: freezes VecNormalize's statistics, and normalize is false; remove "
                              "normalize_until or set normalize: true")
        if cfg.workers > cfg.num_swarms:
            raise ConfigError(f"workers: {cfg.workers} workers need at least as many swarms (num_swarms = "
                              f"{cfg.num_swarms})")
        return cfg

    @property
    def gamma(self) -> float:
        """The discount the algorithm trains with (SB3's default 0.99 unless ``hyperparams.gamma``)."""
        return float(self.hyperparams.get("gamma", 0.99))

    def check_discount(self, task) -> None:
        """Refuse a training discount above the learner interface's ``interface.reward.gamma`` when the lost
        penalty is its default: that penalty, bound / (1 − γ), only makes being lost never pay for
        discounts up to γ."""
        learner = task.interface
        if task.interface.name != "learner" or learner.lost_penalty is not None or self.gamma <= learner.reward.gamma:
            return
        from swarm_region_env.interfaces.learner import lost_penalty_bound

        need = lost_penalty_bound(learner.reward, self.gamma)
        raise ConfigError(
            f"hyperparams.gamma: {self.gamma:g} exceeds the task's interface.reward.gamma ({learner.reward.gamma:g}), "
            f"for which the default lost penalty ({lost_penalty_bound(learner.reward, learner.reward.gamma):.4g}) "
            f"is set: being lost would pay. Set env.interface.reward.gamma to {self.gamma:g} (penalty {need:.4g}) "
            f"or env.interface.lost_penalty to at least {need:.4g}")

    @property
    def norm_obs(self) -> bool:
        """Whether VecNormalize normalises the observations."""
        return self.normalize and (self.normalize_obs if self.normalize_obs is not None else True)

    def check_stages(self) -> None:
        """Refuse, before training starts, a stage whose task does not load, whose discount
        :meth:`check_discount` refuses, or whose robots stepped together differ from the first stage's."""
        stages = self.curriculum or [Stage(fraction=1.0)]
        slots = []
        for i, stage in enumerate(stages):
            task = load_config(self.scenario, **self.stage_env(stage))
            self.check_discount(task)
            swarms = self.stage_swarms(stage)
            if self.curriculum and self.workers > swarms:
                raise ConfigError(f"curriculum[{i}].num_swarms: {self.workers} workers need at least as many swarms, "
                                  f"got {swarms}")
            slots.append((task.num_robots * swarms, task.num_robots, swarms))
        if self.curriculum and self.mixed_sizes:
            raise ConfigError("curriculum: a run over mixed_sizes has no curriculum (set one or the other)")
        first = slots[0][0]
        for i, (n_slots, n, k) in enumerate(slots[1:], start=1):
            if n_slots != first:
                fix = (f"set curriculum[{i}].num_swarms to {first // n}" if first % n == 0 else
                       f"no whole number of swarms of {n} makes {first}: change that stage's num_robots")
                raise ConfigError(
                    f"curriculum[{i}]: {n} robots × {k} swarms = {n_slots} robots stepped together, but the first "
                    f"stage steps {slots[0][1]} × {slots[0][2]} = {first}; SB3 keeps one rollout buffer, so {fix}")

    def stage_swarms(self, stage: Stage | None = None) -> int:
        """The swarms a stage trains on."""
        return stage.num_swarms if stage is not None and stage.num_swarms is not None else self.num_swarms

    def stage_env(self, stage: Stage | None = None) -> dict[str, Any]:
        """The environment overrides a stage trains on: task, then training-only, then the stage's."""
        return {**self.env, **self.train_env, **(stage.overrides if stage else {})}


def plan_rollout(total: int, slots: int, n_steps: int, batch_size: int) -> tuple[int, int, int]:
    """(n_steps, batch_size, timesteps) so that the run is whole rollouts of ``slots`` robots each
    within one rollout of ``total``, and the mini-batch divides the rollout."""
    n_steps = max(1, min(n_steps, math.ceil(total / slots)))
    rollout = n_steps * slots
    updates = max(1, round(total / rollout))
    batch = max(d for d in range(1, min(batch_size, rollout) + 1) if rollout % d == 0)
    return n_steps, batch, updates * rollout


def make_vec_env(cfg: TrainConfig, stage: Stage | None = None):
    """The VecEnv a stage trains on (None: the run without curriculum)."""
    from baselines.sb3_vec_env import SwarmVecEnv, VectorFactory, make_sb3_env

    env_overrides = cfg.stage_env(stage)
    if cfg.mixed_sizes:
        fns = [VectorFactory(cfg.scenario, k, {**env_overrides, "num_robots": n}) for n, k in cfg.mixed_sizes.items()]
        return SwarmVecEnv(fns, residual=cfg.residual, residual_scale=cfg.residual_scale, stagger=cfg.stagger)
    return make_sb3_env(cfg.scenario, cfg.stage_swarms(stage), cfg.workers, cfg.residual, cfg.residual_scale,
                        cfg.stagger, **env_overrides)


def build_model(cfg: TrainConfig, venv, tb_dir: Path | None, timesteps: int):
    params = dict(cfg.hyperparams)
    policy_kwargs = dict(params.pop("policy_kwargs", {}))
    policy_kwargs.setdefault("net_arch", list(cfg.policy_net))
    if cfg.extractor != "flat":
        from baselines.extractors import EXTRACTORS

        policy_kwargs.update(features_extractor_class=EXTRACTORS[cfg.extractor],
                             features_extractor_kwargs=dict(cfg.extractor_kwargs))
    planned = timesteps
    if cfg.algo == "imitation":  # only its policy network is trained (baselines.imitation): a small buffer
        params = {"n_steps": 2, "batch_size": 2 * venv.num_envs}
    if cfg.algo == "ppo":
        n_steps, batch, planned = plan_rollout(timesteps, venv.num_envs, params.pop("n_steps", 64),
                                               params.pop("batch_size", 2048))
        params.update(n_steps=n_steps, batch_size=batch)
    model = algorithm(cfg.algo)("MlpPolicy", venv, seed=cfg.seed, tensorboard_log=str(tb_dir) if tb_dir else None,
                                verbose=0, device="cpu", policy_kwargs=policy_kwargs, **params)
    if cfg.init_from is not None:
        import torch

        if not Path(cfg.init_from).is_file():
            raise ConfigError(f"init_from: model {cfg.init_from!r} not found (train the run it names first)")
        source = algorithm("ppo").load(cfg.init_from, device="cpu")
        model.policy.load_state_dict(source.policy.state_dict())
        if cfg.init_log_std is not None:
            with torch.no_grad():
                model.policy.log_std.fill_(cfg.init_log_std)
    return model, planned


def train(cfg: TrainConfig, out: Path, progress: bool = True, report: str | None = None) -> Path:
    """Train and save; returns the path of ``model.zip``. ``progress``: SB3's progress bar; ``report``: instead,
    a line of progress every 30 s under this label."""
    import torch
    from stable_baselines3.common.callbacks import CallbackList
    from stable_baselines3.common.vec_env import VecNormalize

    from baselines.results import provenance

    torch.set_num_threads(1)  # small MLPs: threads cost more than they give, and workers need the cores
    out.mkdir(parents=True, exist_ok=True)
    (out / "train_config.yaml").write_text(yaml.safe_dump(cfg.model_dump(), sort_keys=False))
    (out / "provenance.json").write_text(json.dumps({**provenance(), "training_seeds": training_seeds(cfg.seed)},
                                                    indent=1))
    curve = out / "curve.csv"
    curve.unlink(missing_ok=True)
    if cfg.algo == "imitation":
        from baselines.imitation import train_imitation

        venv = make_vec_env(cfg)
        model, _ = build_model(cfg, venv, None, cfg.total_timesteps)
        train_imitation(cfg, out, venv, model, progress, report)
        path = out / "model.zip"
        model.save(path)
        venv.close()
        return path
    stages = cfg.curriculum or [Stage(fraction=1.0)]
    venv = make_vec_env(cfg, stages[0])
    if cfg.normalize:
        venv = VecNormalize(venv, norm_obs=cfg.norm_obs, norm_reward=True, gamma=cfg.gamma)
    model = None
    for i, stage in enumerate(stages):
        if i > 0:
            new = make_vec_env(cfg, stage)
            if cfg.normalize:
                stats = venv
                new = VecNormalize(new, norm_obs=cfg.norm_obs, norm_reward=True, gamma=stats.gamma)
                new.obs_rms, new.ret_rms = stats.obs_rms, stats.ret_rms
                new.training = stats.training  # frozen by normalize_until stays frozen
            venv.close()
            venv = new
            model.set_env(venv)
            venv.seed(training_seeds(cfg.seed))
        steps = max(1, round(stage.fraction * cfg.total_timesteps))
        if model is None:
            model, steps = build_model(cfg, venv, out / "tb", steps)
            start_std = model.policy.log_std.detach().exp().numpy().astype(float) if cfg.std_schedule else None
            start_lr = float(model.lr_schedule(1.0))
        if i == 0:  # SB3 seeded the slots with seed + i; the training split's seeds instead (baselines.splits)
            venv.seed(training_seeds(cfg.seed))
        elif cfg.algo == "ppo":
            steps = plan_rollout(steps, venv.num_envs, model.n_steps, model.batch_size)[2]
        checkpoint = checkpoint_callback(out, cfg.checkpoint_every, cfg.model_dump(), cfg.norm_obs)
        label = f"{report}, stage {i + 1} of {len(stages)}" if len(stages) > 1 else report
        callbacks = [checkpoint, curve_callback(curve)]
        callbacks += [report_callback(label, model.num_timesteps + steps)] if report else []  # the run's count
        if cfg.std_schedule is not None:  # over the run's agent-steps, across its stages
            over = max(1, round(cfg.std_schedule.fraction * cfg.total_timesteps))
            callbacks.append(std_schedule_callback(start_std, cfg.std_schedule.final, over))
        if cfg.normalize_until is not None:
            callbacks.append(freeze_normalization_callback(cfg.normalize_until))
        if cfg.lr_schedule is not None:  # from the model's own rate, over the run's agent-steps
            over = max(1, round(cfg.lr_schedule.fraction * cfg.total_timesteps))
            callbacks.append(lr_schedule_callback(start_lr, cfg.lr_schedule.final, over))
        model.learn(steps, callback=CallbackList(callbacks), progress_bar=progress,
                    reset_num_timesteps=(i == 0), tb_log_name=cfg.algo)
    path = out / "model.zip"
    model.save(path)
    if cfg.norm_obs:
        np.savez(out / "obs_rms.npz", mean=venv.obs_rms.mean, var=venv.obs_rms.var, clip=venv.clip_obs,
                 epsilon=venv.epsilon)
    venv.close()
    return path


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    p = parser or argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", type=Path, default=None, help="training YAML (configs/train/); keys as TrainConfig")
    p.add_argument("--scenario", default=None, help="scenario to train on (overrides the config's)")
    p.add_argument("--timesteps", type=int, default=None, help="total agent-steps (overrides the config's)")
    p.add_argument("--seed", type=int, default=None, help="seed of the run (overrides the config's)")
    p.add_argument("--algo", choices=ALGORITHMS, default=None, help="algorithm (default ppo)")
    p.add_argument("--out", type=Path, default=Path("runs/train"), help="output folder (default runs/train)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a training key (num_swarms=4, hyperparams.gamma=0.99) or a task key merged into env "
                   "(num_robots=100), repeatable; values are YAML")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv: list[str] | None = None) -> int:
    from swarm_region_env.config import parse_set

    args = build_parser().parse_args(argv)
    try:
        cfg = TrainConfig.from_sources(args.config, overrides=parse_set(args.set), scenario=args.scenario,
                                       total_timesteps=args.timesteps, seed=args.seed, algo=args.algo)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"wrote {train(cfg, args.out, progress=not args.quiet)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
