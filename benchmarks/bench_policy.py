"""Wall time of one episode of a saved SB3 model against the analytic controller on the same task.

    python -m benchmarks.bench_policy [--model DIR/model.zip] [--scenario door_circle] [--repeats 3]

Without ``--model`` an untrained PPO for the scenario (the paper's interface and force actions, with
an identity observation normaliser, as a trained model carries VecNormalize's) is saved to a
temporary folder and loaded back: what a forward pass costs does not depend on the weights. Both
policies run the task's full episode through :func:`baselines.rollout.run_episode` on the same
seed (on a learner-interface task the controller runs its paper-interface twin at the same period);
the time inside ``policy.act`` is reported beside the episode's. Median of ``--repeats``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from baselines.analytic import AnalyticController
from baselines.evaluate import analytic_config
from baselines.learned import LearnedPolicy
from baselines.policy import Policy
from baselines.rollout import run_episode
from swarm_region_env.env import SwarmRegionEnv


class _Timed(Policy):
    """Forwards to ``inner`` and adds up the seconds spent in ``act``."""

    def __init__(self, inner: Policy) -> None:
        self.inner, self.name, self.seconds = inner, inner.name, 0.0

    def reset(self, env, seed=None) -> None:
        self.seconds = 0.0
        self.inner.reset(env, seed=seed)

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        action = self.inner.act(obs, agent_indices)
        self.seconds += time.perf_counter() - t0
        return action

    def diagnostics(self, env) -> dict:
        return self.inner.diagnostics(env)


def untrained_model(scenario: str, folder: Path) -> Path:
    """An untrained PPO for ``scenario`` saved as ``folder/model.zip`` with its config and normaliser."""
    from stable_baselines3 import PPO

    from baselines.sb3_vec_env import make_sb3_env

    venv = make_sb3_env(scenario, num_swarms=1)
    PPO("MlpPolicy", venv, n_steps=8, batch_size=8, seed=0, device="cpu").save(folder / "model.zip")
    dim = venv.single_observation_space.shape[0]
    np.savez(folder / "obs_rms.npz", mean=np.zeros(dim), var=np.ones(dim), epsilon=1e-8, clip=10.0)
    (folder / "train_config.yaml").write_text(yaml.safe_dump({"scenario": scenario, "algo": "ppo", "env": {}}))
    venv.close()
    return folder / "model.zip"


def episode_seconds(env: SwarmRegionEnv, policy: _Timed, seed: int) -> tuple[float, float]:
    t0 = time.perf_counter()
    run_episode(env, policy, seed=seed)
    return time.perf_counter() - t0, policy.seconds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", help="a saved model.zip (default: an untrained PPO for --scenario)")
    parser.add_argument("--scenario", default="door_circle", help="the task when no --model is given")
    parser.add_argument("--repeats", type=int, default=3, help="episodes per policy (the median is reported)")
    parser.add_argument("--seed", type=int, default=1000, help="the episodes' seed")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(args.model) if args.model else untrained_model(args.scenario, Path(tmp))
        learned = LearnedPolicy.load(path)
        config = learned.task_config()
    env = SwarmRegionEnv(None, config=config)
    # The controller reads the paper's observation: on a learner task it runs that task's paper twin
    # (same robots, period and physics), as the leaderboard's analytic@period row does.
    paper_env = SwarmRegionEnv(None, config=analytic_config(config, None))
    rows = {}
    for name, policy, e in (("analytic", _Timed(AnalyticController()), paper_env), ("learned", _Timed(learned), env)):
        episode_seconds(e, policy, args.seed)  # compile and warm up
        runs = [episode_seconds(e, policy, args.seed) for _ in range(args.repeats)]
        rows[name] = (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs))
    print(f"{config.name}: {config.num_robots} robots, {env.max_cycles} steps of {config.control_dt * 1000:g} ms, "
          f"{config.interface.name} interface, {config.action.kind} actions")
    print("| policy | episode (s) | in policy.act (s) | share |\n|---|---|---|---|")
    for name, (total, inside) in rows.items():
        print(f"| {name} | {total:.2f} | {inside:.2f} | {inside / total:.0%} |")
    print(f"learned / analytic episode time: {rows['learned'][0] / rows['analytic'][0]:.2f}×")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
