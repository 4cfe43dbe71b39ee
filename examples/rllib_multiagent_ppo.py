"""Train swarm_region_v0 with Ray RLlib's multi-agent PPO, one policy shared by every robot.

Ray is not a dependency of the project (it is large); install it beside it to scale out:

    pip install torch==2.13.0 && pip install "ray[rllib]" && pip install -e .
    python examples/rllib_multiagent_ppo.py --iterations 2 --robots 10        # local smoke run

On a cluster, start Ray there (``ray start --head`` / ``ray.init(address="auto")``) and raise
``--env-runners``: each runner steps its own copy of the environment.
"""

from __future__ import annotations

import argparse
import time

from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv
from ray.tune.registry import register_env

from swarm_region_env import swarm_region_v0


def make_env(env_config: dict) -> ParallelPettingZooEnv:
    return ParallelPettingZooEnv(swarm_region_v0.parallel_env(**env_config))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--iterations", type=int, default=2)
    p.add_argument("--robots", type=int, default=10)
    p.add_argument("--env-runners", type=int, default=0, help="0: sample in the driver process")
    args = p.parse_args()
    env_config = {"num_robots": args.robots, "region": {"radius": 1.5 * (args.robots / 100) ** 0.5},
                  "duration": 1.0}
    register_env("swarm_region_v0", make_env)
    config = (
        PPOConfig()
        .environment("swarm_region_v0", env_config=env_config)
        .multi_agent(policies={"shared"}, policy_mapping_fn=lambda agent_id, *a, **k: "shared")
        .env_runners(num_env_runners=args.env_runners)
        .training(train_batch_size_per_learner=2000, minibatch_size=500, num_epochs=2)
    )
    algo = config.build_algo()
    for i in range(args.iterations):
        t = time.perf_counter()
        result = algo.train()
        runners = result.get("env_runners", {})
        sampled = runners.get("num_agent_steps_sampled_lifetime", {})
        total = sum(sampled.values()) if isinstance(sampled, dict) else sampled
        print(f"iteration {i + 1}: {time.perf_counter() - t:.1f} s, {total:.0f} agent-steps sampled so far, "
              f"episode return mean {runners.get('episode_return_mean'):.4g}")
    algo.stop()


if __name__ == "__main__":
    main()
