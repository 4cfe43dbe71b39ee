"""The BenchMARL task's own key, ``normalize_reward``. BenchMARL needs torchrl < 0.12, so these run in CI's
BenchMARL venv (``.ci/run``) and skip in the main one."""

from __future__ import annotations

import pytest

pytest.importorskip("benchmarl", reason="BenchMARL lives in its own venv (torchrl < 0.12)")

import torch
from torchrl.envs import Compose, TransformedEnv

from swarm_region_env.benchmarl_task import SwarmRegionTask
from swarm_region_env.torchrl_env import GROUP


def _rollout(normalize: bool, steps: int = 30) -> tuple[torch.Tensor, TransformedEnv]:
    task = SwarmRegionTask.LEVEL0_STATIC.get_task({"num_robots": 10, "duration": 1.0, "normalize_reward": normalize})
    base = task.get_env_fun(num_envs=3, continuous_actions=True, seed=0, device="cpu")()
    env = TransformedEnv(base, Compose(*task.get_env_transforms(base)))
    torch.manual_seed(0)
    return env.rollout(steps)["next", GROUP, "reward"], env


def test_without_the_key_the_task_adds_no_transform_and_the_rewards_are_the_envs():
    raw, env = _rollout(False)
    assert len(env.transform) == 0
    assert raw.abs().sum() > 0


def test_normalize_reward_standardises_by_the_running_statistics():
    """(The key is the task's: were it handed to the env, building it would refuse an unknown override.)"""
    raw, _ = _rollout(False)
    norm, env = _rollout(True)
    assert norm.shape == raw.shape
    vecnorm = env.transform[0]
    loc, scale = vecnorm.loc[GROUP, "reward"], vecnorm.scale[GROUP, "reward"]
    # the last step's rewards are the raw ones standardised by the statistics after that step
    assert torch.allclose(norm[:, -1], (raw[:, -1] - loc) / scale, atol=1e-5)
    assert not torch.allclose(norm, raw)


def test_the_runners_curve_puts_benchmarls_return_in_the_return_column(tmp_path):
    import csv

    from baselines.results import CURVE_KEYS
    from tests.scripts import load_script

    log = tmp_path / "experiment" / "scalars" / "collection_agents_reward_episode_reward_mean.csv"
    log.parent.mkdir(parents=True)
    log.write_text("0,-4.5\n1,2.25\n")
    load_script("benchmarl_runs").write_curve(tmp_path / "experiment", tmp_path, 600)
    rows = list(csv.DictReader(open(tmp_path / "curve.csv")))
    assert list(rows[0]) == ["timesteps", *CURVE_KEYS]
    assert [(r["timesteps"], r["return_per_robot"]) for r in rows] == [("600", "-4.5"), ("1200", "2.25")]
    assert all(r[k] == "nan" for r in rows for k in CURVE_KEYS if k != "return_per_robot")
