"""scripts/exploration_noise.py: its noisy policy adds exactly the noise it says, and counts the mean actions
that leave the box."""

import argparse

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from swarm_region_env import make
from tests.scripts import load_script

KW = {"num_robots": 6, "region": {"radius": 0.5}, "duration": 0.04}


def _script():
    return load_script("exploration_noise")


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    from baselines.train import TrainConfig, train

    cfg = TrainConfig(scenario="door_circle", total_timesteps=300, num_swarms=2, env=KW,
                      hyperparams={"n_steps": 16, "batch_size": 48}, policy_net=[16])
    return train(cfg, tmp_path_factory.mktemp("noise") / "run", progress=False)


def test_zero_noise_is_the_learned_policy_and_own_std_is_the_models(model):
    import torch

    from baselines.learned import LearnedPolicy

    noise = _script()
    env = make(**KW)
    obs = env.reset_arrays(seed=0)
    plain, noisy = LearnedPolicy.load(model), noise.NoisyPolicy.load(model)
    plain.reset(env)
    noisy.reset(env, seed=0)
    np.testing.assert_array_equal(noisy.act(obs, env.agent_indices), plain.act(obs, env.agent_indices))
    assert noisy.components == obs.shape[0] * 2
    np.testing.assert_allclose(noisy.own_std(), torch.exp(noisy.model.policy.log_std).detach().numpy())

    # the same seeded draws, scaled per component, before the clip to the box
    noisy.std = np.array([0.1, 0.3])
    noisy.reset(env, seed=4)
    with torch.no_grad():
        mean = plain._forward(torch.as_tensor(plain.normalize(obs.astype(np.float32).astype(np.float64)))).numpy()
    want = np.clip(mean + np.random.default_rng(4).normal(0.0, 1.0, mean.shape) * noisy.std, -1.0, 1.0)
    np.testing.assert_allclose(noisy.act(obs, env.agent_indices), want, rtol=1e-6, atol=1e-6)


def test_a_mean_outside_the_box_is_counted_and_acts_at_its_bound(model):
    import torch

    noise = _script()
    env = make(**KW)
    obs = env.reset_arrays(seed=0)
    policy = noise.NoisyPolicy.load(model)
    with torch.no_grad():
        policy.model.policy.action_net.weight.zero_()
        policy.model.policy.action_net.bias.copy_(torch.tensor([3.0, 0.5]))
    policy.reset(env, seed=0)
    action = policy.act(obs, env.agent_indices)
    assert (action[:, 0] == 1.0).all() and np.allclose(action[:, 1], 0.5)
    assert (policy.outside, policy.components) == (obs.shape[0], obs.shape[0] * 2)


@pytest.mark.parametrize("text", ["-0.1", "nan", "inf", "wide"])
def test_a_bad_std_is_refused(text):
    with pytest.raises(argparse.ArgumentTypeError, match="'own'"):
        _script().parse_std(text)
    assert _script().parse_std("own") == "own" and _script().parse_std("0.2") == 0.2
