"""Train MAPPO (or IPPO) with BenchMARL on a learning level: a centralised critic on the swarm's state.

BenchMARL 1.5.2 pins torchrl < 0.12, so give it its own environment (torch pinned in the same pip
command: installed on its own first, a later torchrl install upgrades it to a CUDA build):

    python3 -m venv .venv-benchmarl && . .venv-benchmarl/bin/activate
    pip install torch==2.13.0 torchrl==0.11.1 tensordict==0.11.0 benchmarl==1.5.2 && pip install -e .
    python examples/benchmarl_mappo.py --level level0_static --algo mappo --iterations 2

Each iteration collects ``--frames`` robot-steps from ``--swarms`` swarms stepped as one array program.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from benchmarl.algorithms import IppoConfig, MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.models.mlp import MlpConfig

from swarm_region_env.benchmarl_task import SwarmRegionTask


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--level", default="level0_static")
    p.add_argument("--algo", choices=("mappo", "ippo"), default="mappo")
    p.add_argument("--iterations", type=int, default=2)
    p.add_argument("--swarms", type=int, default=16)
    p.add_argument("--frames", type=int, default=6400, help="swarm-steps collected per iteration")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="runs/benchmarl")
    args = p.parse_args()
    task = getattr(SwarmRegionTask, args.level.upper()).get_task({"scenario": args.level, "duration": 4.0})
    cfg = ExperimentConfig.get_from_yaml()
    cfg.sampling_device = cfg.train_device = "cpu"
    cfg.max_n_iters = args.iterations
    cfg.on_policy_collected_frames_per_batch = args.frames
    cfg.on_policy_n_envs_per_worker = args.swarms
    cfg.on_policy_n_minibatch_iters = 4
    cfg.on_policy_minibatch_size = 1600
    cfg.evaluation = False
    cfg.loggers = ["csv"]
    Path(args.out).mkdir(parents=True, exist_ok=True)
    cfg.save_folder = args.out
    cfg.checkpoint_interval = 0
    algorithm = (MappoConfig if args.algo == "mappo" else IppoConfig).get_from_yaml()
    experiment = Experiment(task=task, algorithm_config=algorithm, model_config=MlpConfig.get_from_yaml(),
                            critic_model_config=MlpConfig.get_from_yaml(), seed=args.seed, config=cfg)
    start = time.perf_counter()
    experiment.run()
    print(f"{args.algo} on {args.level}: {args.iterations} iterations, {experiment.total_frames} frames in "
          f"{time.perf_counter() - start:.1f} s; mean episode reward "
          f"{experiment.mean_return if hasattr(experiment, 'mean_return') else 'see the csv log'}")
    expected = args.iterations * args.frames
    if experiment.total_frames < expected:  # CI runs this script: it must have trained
        raise SystemExit(f"BenchMARL collected {experiment.total_frames} frames, expected {expected}")


if __name__ == "__main__":
    main()
