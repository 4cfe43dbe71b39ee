"""MAPPO and IPPO (BenchMARL) on the learning levels, evaluated with the leaderboard's protocol.

Runs in the BenchMARL environment (torchrl < 0.12; see examples/benchmarl_mappo.py):

    python scripts/benchmarl_runs.py [--levels LEVEL ...] [--algos mappo ippo] [--seeds 0 1 2 3 4] --out runs/scale
    python scripts/benchmarl_runs.py --levels level3_door --num-robots 100 --agent-steps 5000000 --swarms 4

Per (level, algorithm, seed): BenchMARL trains for ``--agent-steps`` robot-steps (PPO's budget: 3 M at
N = 10, 5 M at N = 100) on K swarms of ``--num-robots`` stepped as one array program (MAPPO's critic
reads the swarm's state, IPPO's the robot's own observation), then the deterministic policy runs the
level's full episodes on the held-out seeds 1000..1000+episodes−1, one swarm each, and
``OUT/<level>[_n<N>]_<algo>/seed<S>/eval_n<N>/metrics.json`` gets the rows in the schema of
:mod:`baselines.results`, with a ``train_config.yaml`` naming the task, the algorithm and the budget,
so ``swarm-region leaderboard`` ranks them with the SB3 runs. ``curve.csv`` has SB3's columns with the
mean training return per iteration (BenchMARL logs no other episode metric, so the leaderboard draws
no curve for these runs).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np
import torch
import yaml
from benchmarl.algorithms import IppoConfig, MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig
from torchrl.envs.utils import ExplorationType, set_exploration_type

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.evaluate import KEYS, episode_row
from baselines.results import CURVE_KEYS, write_metrics
from swarm_region_env import list_scenarios
from swarm_region_env.benchmarl_task import SwarmRegionTask
from swarm_region_env.torchrl_env import SwarmTorchEnv


def train(level: str, algo: str, seed: int, frames: int, swarms: int, out: Path, num_robots: int,
          lr: float = 3e-4, critic_per_robot: bool = False, benchmarl_defaults: bool = False,
          normalize_reward: bool = False) -> Experiment:
    """BenchMARL's ``algo`` for ``frames`` swarm-steps. With ``benchmarl_defaults`` BenchMARL's own experiment
    config stays as it ships (its learning rate, γ, batch, minibatches, passes and envs per worker; ``swarms``
    and ``lr`` unused), with only the devices, the budget and the logging set."""
    task = getattr(SwarmRegionTask, level.upper()).get_task(
        {"scenario": level, "num_robots": num_robots, "duration": 4.0, "normalize_reward": normalize_reward,
         "start_time": [0.0, 12.0] if level in ("level2_scaling", "level3_door")
         else [0.0, 8.0] if level == "level4_tunnel" else [0.0, 4.0] if level == "level1_translating" else 0.0})
    cfg = ExperimentConfig.get_from_yaml()
    cfg.sampling_device = cfg.train_device = "cpu"
    cfg.max_n_frames = frames
    if not benchmarl_defaults:
        cfg.on_policy_collected_frames_per_batch = swarms * 200  # one 4 s episode of every swarm per iteration
        cfg.on_policy_n_envs_per_worker = swarms
        cfg.on_policy_n_minibatch_iters = 10
        # a quarter of each batch (1,600 of 6,400 swarm-steps at 32 swarms); a minibatch larger than the batch
        # (1,600 of 800 with 4 swarms of 100) diverged to NaN actions after 27 iterations
        cfg.on_policy_minibatch_size = max(1, swarms * 200 // 4)
        cfg.lr = lr
        cfg.gamma = 0.98
    cfg.evaluation = False
    cfg.loggers = ["csv"]
    cfg.checkpoint_interval = 0
    out.mkdir(parents=True, exist_ok=True)
    cfg.save_folder = str(out)
    algorithm = (MappoConfig if algo == "mappo" else IppoConfig).get_from_yaml()
    if critic_per_robot:
        # BenchMARL's default MAPPO critic (share_param_critic) gives the swarm one value, copied to every
        # robot, while each robot has its own return; unshared, it has one output per robot
        algorithm.share_param_critic = False
    experiment = Experiment(task=task, algorithm_config=algorithm, model_config=MlpConfig.get_from_yaml(),
                            critic_model_config=MlpConfig.get_from_yaml(), seed=seed, config=cfg)
    experiment.run()
    return experiment


def evaluate(policy, level: str, algo: str, episodes: int, out: Path, num_robots: int, seed: int = 1000
             ) -> list[dict]:
    rows = []
    for k in range(episodes):
        env = SwarmTorchEnv(level, num_swarms=1, num_robots=num_robots)
        env.set_seed(seed + k)
        with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
            env.rollout(env.vector.config.num_steps + 1, policy=policy, break_when_any_done=True)
        rows.append(episode_row(env.vector.config, algo, seed + k, env.vector.core.summary(0)))
    folder = out / f"eval_n{num_robots}"
    folder.mkdir(parents=True, exist_ok=True)
    write_metrics(folder / "metrics.json", "evaluate", rows, KEYS, {"num_robots": num_robots})
    return rows


def write_curve(experiment_folder: Path, out: Path, agent_steps_per_iteration: int) -> None:
    """BenchMARL's csv log of training episode returns (one row per iteration) as curve.csv, in agent-steps: the
    return in the ``return_per_robot`` column (BenchMARL's mean episode reward of an agent, of the
    standardised reward with ``--normalize-reward``), every other column nan."""
    logs = list(experiment_folder.rglob("collection_*_reward_episode_reward_mean.csv")) or \
        list(experiment_folder.rglob("*episode_reward_mean.csv"))
    if not logs:
        return
    with open(logs[0]) as fh:
        steps = [row for row in csv.reader(fh) if row]
    with open(out / "curve.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["timesteps", *CURVE_KEYS])
        for step, value in steps:
            row = dict.fromkeys(CURVE_KEYS, "nan") | {"return_per_robot": value}
            w.writerow([(int(float(step)) + 1) * agent_steps_per_iteration, *(row[k] for k in CURVE_KEYS)])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--levels", nargs="+", default=list_scenarios("level"))
    p.add_argument("--algos", nargs="+", default=["mappo", "ippo"], choices=("mappo", "ippo"))
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    p.add_argument("--num-robots", type=int, default=10, help="swarm size trained and evaluated at (default 10)")
    p.add_argument("--agent-steps", type=int, default=3_000_000,
                   help="robot-steps per run, PPO's budget (default 3 M, the N = 10 one; 5 M at N = 100)")
    p.add_argument("--swarms", type=int, default=32)
    p.add_argument("--lr", type=float, default=3e-4,
                   help="Adam step size (default 3e-4; MAPPO at N = 100 with the default critic diverged with it "
                   "and with 1e-4)")
    p.add_argument("--critic-per-robot", action="store_true",
                   help="MAPPO: one critic output per robot (share_param_critic false) instead of BenchMARL's "
                   "one value per swarm; the run's folder gets the suffix _pr")
    p.add_argument("--benchmarl-defaults", action="store_true",
                   help="BenchMARL's own experiment config (lr 5e-5, gamma 0.99, 6,000 frames per batch, 45 passes "
                   "of minibatches of 400, 10 envs per worker) instead of this script's; the run's folder and row "
                   "get the suffix -bm")
    p.add_argument("--normalize-reward", action="store_true",
                   help="standardise the robots' rewards by running statistics (the task's normalize_reward); "
                   "suffix -norm")
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--out", type=Path, default=Path("runs/scale"))
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    n = args.num_robots
    frames = args.agent_steps // n  # BenchMARL counts swarm-steps (one frame: a step of one swarm)
    for seed in args.seeds:
        for level in args.levels:
            for algo in args.algos:
                row = algo + ("-bm" if args.benchmarl_defaults else "") + ("-norm" if args.normalize_reward else "")
                name = row.replace(algo, f"{algo}_pr", 1) if args.critic_per_robot and algo == "mappo" else row
                out = args.out / (f"{level}_{name}" if n == 10 else f"{level}_n{n}_{name}") / f"seed{seed}"
                if (out / f"eval_n{n}" / "metrics.json").is_file():
                    continue
                start = time.perf_counter()
                experiment = train(level, algo, seed, frames, args.swarms, out, n, args.lr,
                                   args.critic_per_robot and algo == "mappo", args.benchmarl_defaults,
                                   args.normalize_reward)
                rows = evaluate(experiment.policy, level, row, args.episodes, out, n)
                cfg = experiment.config
                record = {"family": row, "scenario": level, "algo": algo,
                          "total_timesteps": experiment.total_frames * n, "seed": seed,
                          "num_swarms": cfg.on_policy_n_envs_per_worker, "lr": cfg.lr, "gamma": cfg.gamma,
                          "frames_per_batch": cfg.on_policy_collected_frames_per_batch,
                          "minibatch_iters": cfg.on_policy_n_minibatch_iters,
                          "minibatch_size": cfg.on_policy_minibatch_size,
                          "benchmarl_defaults": args.benchmarl_defaults, "normalize_reward": args.normalize_reward,
                          "share_param_critic": not args.critic_per_robot, "env": {"num_robots": n}}
                (out / "train_config.yaml").write_text(
                    f"# BenchMARL 1.5.2 ({algo}), written by scripts/benchmarl_runs.py\n"
                    + yaml.safe_dump(record, sort_keys=False))
                write_curve(Path(experiment.folder_name), out, cfg.on_policy_collected_frames_per_batch * n)
                print(f"{level} {row} seed {seed}: {experiment.total_frames} frames, "
                      f"time-avg inside {np.mean([r['time_avg_fraction_inside'] for r in rows]):.3f}, "
                      f"{time.perf_counter() - start:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
