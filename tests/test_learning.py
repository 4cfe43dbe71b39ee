"""Learning climbs the benchmark: a short PPO run from scratch on level 0 moves the metric.

The smoke config (configs/train/smoke.yaml, 600,000 agent-steps) reaches about 0.93 time-averaged
within 2 cm over the level's 8 s episodes; this shorter run (400,000 agent-steps) moved the score over
4 s episodes (which include the gathering) from 0.38 untrained to 0.92 here (at 200,000 the robots still
wait: 0.41; the reward's formation term makes gathering pay only once the robots also keep apart).
"""

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from baselines.learned import LearnedPolicy
from baselines.rollout import run_episode
from baselines.train import TrainConfig, train
from swarm_region_env import make


def _score(policy, seeds=(1000, 1001, 1002)) -> float:
    values = []
    for seed in seeds:
        env = make("level0_static", duration=4.0)
        values.append(run_episode(env, policy, seed=seed).summary["time_avg_fraction_inside"])
    return float(np.mean(values))


@pytest.mark.slow
def test_ppo_from_scratch_moves_the_metric_on_level0(tmp_path):
    cfg = TrainConfig.from_sources("configs/train/smoke.yaml", total_timesteps=400_000, seed=0)
    untrained = TrainConfig.from_sources("configs/train/smoke.yaml", total_timesteps=1, seed=0)
    before = _score(LearnedPolicy.load(train(untrained, tmp_path / "untrained", progress=False)))
    after = _score(LearnedPolicy.load(train(cfg, tmp_path / "trained", progress=False)))
    assert after > 0.7 and after - before > 0.25, (before, after)
    rows = (tmp_path / "trained" / "curve.csv").read_text().splitlines()
    assert len(rows) > 20 and rows[0].startswith("timesteps,formation_score,time_avg_fraction_in_formation")
