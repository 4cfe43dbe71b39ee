"""Train swarm_region_v0 with Ray RLlib's multi-agent PPO, one policy shared by every robot.

Ray pulls gymnasium down, so give it its own environment:

    python3 -m venv .venv-ray && . .venv-ray/bin/activate
    pip install torch==2.13.0 && pip install "ray[rllib]" && pip install -e .
    python examples/rllib_multiagent_ppo.py --iterations 2 --env-runners 2        # a local Ray cluster

On a cluster, start Ray there (``ray start --head``, then ``--address auto``) and raise
``--env-runners``: each runner steps its own copies of the environment. The default task is level 1
with a robot joining after 1 s and one leaving after 2 s (RLlib's own wrapper cannot take the joining
one; :mod:`swarm_region_env.rllib_env` can).
"""

from __future__ import annotations

import argparse
import time

import ray
from ray.rllib.algorithms.ppo import PPOConfig
from ray.tune.registry import register_env

from swarm_region_env.rllib_env import rllib_env


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--iterations", type=int, default=2)
    p.add_argument("--scenario", default="level1_translating")
    p.add_argument("--robots", type=int, default=10)
    p.add_argument("--env-runners", type=int, default=2, help="remote sampling workers (0: the driver samples)")
    p.add_argument("--address", default=None, help="a running Ray cluster ('auto'); default: start a local one")
    args = p.parse_args()
    ray.init(address=args.address, include_dashboard=False, log_to_driver=False)
    env_config = {"scenario": args.scenario, "num_robots": args.robots, "duration": 4.0,
                  "events": [{"time": 1.0, "kind": "join", "position": [0.0, 0.0]},
                             {"time": 2.0, "kind": "leave", "robot": 0}]}
    register_env("swarm_region_v0", rllib_env)
    config = (
        PPOConfig()
        .environment("swarm_region_v0", env_config=env_config)
        .multi_agent(policies={"shared"}, policy_mapping_fn=lambda agent_id, *a, **k: "shared")
        # RLlib drops a sample that takes longer than sample_timeout_s (60 s by default): on a busy
        # 2-core machine the runners need more
        .env_runners(num_env_runners=args.env_runners, sample_timeout_s=900)
        .training(train_batch_size_per_learner=2000, minibatch_size=500, num_epochs=2)
    )
    algo = config.build_algo()
    for i in range(args.iterations):
        t = time.perf_counter()
        result = algo.train()
        runners = result.get("env_runners", {})
        sampled = runners.get("num_agent_steps_sampled_lifetime", result.get("num_env_steps_sampled_lifetime", 0))
        total = sum(sampled.values()) if isinstance(sampled, dict) else sampled
        mean = runners.get("episode_return_mean")
        print(f"iteration {i + 1}: {time.perf_counter() - t:.1f} s, {total:.0f} steps sampled so far by "
              f"{args.env_runners} env runners, {runners.get('num_episodes_lifetime', 0)} episodes, episode return "
              f"mean {'–' if mean is None else f'{mean:.4g}'}", flush=True)
    algo.stop()
    ray.shutdown()
    if not total:  # CI runs this script: a run that trained on nothing must not pass
        raise SystemExit("RLlib sampled no steps: the env runners timed out or failed (see Ray's logs)")


if __name__ == "__main__":
    main()
