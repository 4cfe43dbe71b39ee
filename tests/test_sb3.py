"""The SB3 adapter's promises, PPO end to end, save/load, evaluation; the SuperSuit route."""

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

from baselines.sb3_vec_env import SwarmVecEnv
from swarm_region_env import make, make_vector

KW = {"num_robots": 6, "region": {"radius": 0.5}, "duration": 0.04}  # 20 env steps per episode


def factory(**extra):
    return lambda: make(**KW, **extra)


def test_vec_env_follows_the_vec_env_contract():
    venv = SwarmVecEnv([factory(), factory()], info_terms=True)
    assert venv.num_envs == 12
    venv.seed(2)
    venv.action_space.seed(2)
    obs = venv.reset()
    assert obs.shape == (12, *venv.observation_space.shape) and obs.dtype == np.float32
    assert venv.observation_space.contains(obs[0])
    obs, rew, done, infos = venv.step(np.stack([venv.action_space.sample() for _ in range(12)]))
    assert rew.shape == (12,) and done.shape == (12,) and len(infos) == 12
    assert all(venv.observation_space.contains(o) for o in obs)
    assert len({id(i) for i in infos}) == 12  # a fresh dict per robot
    assert {"region_violation", "spacing_violation", "contacts", "inside"} <= set(infos[3])
    with pytest.raises(ValueError, match="one per robot slot"):
        venv.step(np.zeros((5, 2)))
    venv.close()


def test_time_limit_is_truncation_with_terminal_observation():
    venv = SwarmVecEnv([factory()])
    venv.seed(1)
    venv.reset()
    for step in range(20):
        obs, _, done, infos = venv.step(np.zeros((6, 2)))
        if step < 19:
            assert not done.any()
    assert done.all()
    for info in infos:
        assert info["TimeLimit.truncated"] is True
        assert info["terminal_observation"].shape == venv.observation_space.shape
        assert info["episode"]["l"] == 20
        assert "swarm" in info
    # the returned observation is the first of the next episode, not the terminal one
    assert not np.allclose(obs, np.stack([i["terminal_observation"] for i in infos]))
    venv.close()


def test_robot_leaving_is_termination_then_a_zero_slot():
    venv = SwarmVecEnv([factory(events=[{"time": 0.01, "kind": "leave", "robot": 2}])])
    venv.seed(0)
    venv.reset()
    steps = [venv.step(np.zeros((6, 2))) for _ in range(20)]
    dones = np.array([d for _, _, d, _ in steps])
    left = 4  # t = 0.01 s is the fifth step of 2 ms
    assert dones[:, 2].sum() == 1 and dones[left, 2] and not dones[left, [0, 1, 3, 4, 5]].any()
    info = steps[left][3][2]
    assert info["TimeLimit.truncated"] is False and np.any(info["terminal_observation"] != 0)
    for obs, rew, _, _ in steps[left + 1 : 19]:  # then a zero slot until the episode ends
        assert np.all(obs[2] == 0) and rew[2] == 0
    assert dones[19, [0, 1, 3, 4, 5]].all()  # the others are truncated at the end
    venv.close()


def test_seed_makes_resets_reproducible_and_distinct_per_env():
    venv = SwarmVecEnv([factory(), factory()])
    venv.seed(7)
    a = venv.reset()
    venv.seed(7)
    b = venv.reset()
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a[:6], a[6:])  # env k is seeded with 7 + its offset
    venv.close()


def _ppo_params(subprocess=False, seed=3):
    venv = VecNormalize(SwarmVecEnv([factory(), factory()], subprocess=subprocess))
    model = PPO("MlpPolicy", venv, seed=seed, n_steps=16, batch_size=64, n_epochs=2, device="cpu",
                policy_kwargs={"net_arch": [16, 16]})
    model.learn(16 * 12 * 3)
    params = np.concatenate([p.detach().numpy().ravel() for p in model.policy.parameters()])
    venv.close()
    return params


def test_ppo_seed_runs_end_to_end_and_repeats_bit_for_bit():
    a, b = _ppo_params(), _ppo_params()
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, _ppo_params(seed=4))


def test_subprocess_workers_match_in_process():
    np.testing.assert_array_equal(_ppo_params(subprocess=True), _ppo_params(subprocess=False))


def test_train_save_load_gives_identical_actions_and_evaluation_table(tmp_path):
    from baselines.evaluate import evaluate
    from baselines.learned import LearnedPolicy
    from baselines.train import TrainConfig, train

    cfg = TrainConfig(scenario="door_circle", total_timesteps=600, num_swarms=2, env=KW,
                      hyperparams={"n_steps": 16, "batch_size": 48}, checkpoint_every=300, policy_net=[16])
    path = train(cfg, tmp_path / "run", progress=False)
    assert (tmp_path / "run" / "obs_rms.npz").is_file() and (tmp_path / "run" / "train_config.yaml").is_file()
    assert any((tmp_path / "run" / "checkpoints").iterdir()) and any((tmp_path / "run" / "tb").iterdir())
    env = make(**KW)
    obs = env.reset_arrays(seed=0)
    p1, p2 = LearnedPolicy.load(path), LearnedPolicy.load(path)
    p1.reset(env)
    p2.reset(env)
    np.testing.assert_array_equal(p1.act(obs, env.agent_indices), p2.act(obs, env.agent_indices))
    rows = evaluate([str(path)], ["zero", "random"], None, 2, tmp_path / "eval", overrides=KW)
    assert list(dict.fromkeys(r["policy"] for r in rows)) == ["analytic", "zero", "random", "run"]
    assert [r["seed"] for r in rows if r["policy"] == "run"] == [1000, 1001]
    assert (tmp_path / "eval" / "metrics.json").is_file() and (tmp_path / "eval" / "table.md").is_file()


def test_residual_mode_with_zero_learned_action_is_the_analytic_controller():
    from baselines.analytic import AnalyticController

    venv = SwarmVecEnv([factory()], residual=True)
    env = make(**KW)
    venv.seed(0)
    obs_v = venv.reset()
    obs = env.reset_arrays(seed=0)
    ctrl = AnalyticController()
    ctrl.reset(env)
    for _ in range(5):
        obs_v, *_ = venv.step(np.zeros((6, 2)))
        obs = env.step_arrays(ctrl.act(obs, env.agent_indices)).observations
    np.testing.assert_allclose(obs_v, obs.astype(np.float32))
    venv.close()


def _supersuit_venv():
    ss = pytest.importorskip("supersuit")
    from swarm_region_env import swarm_region_v0

    env = swarm_region_v0.parallel_env(**KW)
    return ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(env), 2, num_cpus=0, base_class="stable_baselines3")


def test_supersuit_route_trains():
    venv = _supersuit_venv()
    assert venv.num_envs == 12
    model = PPO("MlpPolicy", venv, n_steps=16, batch_size=64, n_epochs=1, device="cpu")
    model.learn(16 * 12)
    venv.reset()
    for _ in range(20):
        _, _, dones, _ = venv.step(np.zeros((12, 2)))
    assert dones.all()
    venv.close()


@pytest.mark.xfail(strict=True, reason="SuperSuit 3.11: the time limit arrives as a plain done without "
                   "TimeLimit.truncated, so SB3 treats truncation as termination (SwarmVecEnv does not)")
def test_supersuit_reports_the_time_limit_as_truncation():
    venv = _supersuit_venv()
    venv.reset()
    for _ in range(20):
        _, _, dones, infos = venv.step(np.zeros((12, 2)))
    assert dones.all() and all(i.get("TimeLimit.truncated") for i in infos)


@pytest.mark.xfail(strict=True, raises=AttributeError, reason="SuperSuit 3.11: PPO(seed=...) fails, its "
                   "ConcatVecEnv has no seed() (SwarmVecEnv seeds)")
def test_supersuit_vec_env_takes_a_seed():
    PPO("MlpPolicy", _supersuit_venv(), seed=0, n_steps=16, device="cpu")


def test_console_train_and_evaluate(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    script = str(Path(sys.executable).parent / "swarm-region")
    cfg = tmp_path / "train.yaml"
    cfg.write_text("hyperparams: {n_steps: 16, batch_size: 48}\npolicy_net: [8]\ncheckpoint_every: 1000\n"
                   "num_swarms: 2\nenv: {num_robots: 6, region: {radius: 0.5}, duration: 0.04}\n")
    res = subprocess.run([script, "train", "--scenario", "door_circle", "--timesteps", "200", "--seed", "0",
                          "--out", str(tmp_path / "ppo"), "--config", str(cfg), "--quiet"], capture_output=True,
                         text=True)
    assert res.returncode == 0, res.stderr
    model = tmp_path / "ppo" / "model.zip"
    res = subprocess.run([script, "evaluate", "--model", str(model), "--episodes", "2",
                          "--out", str(tmp_path / "eval"), "--policy", "zero"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "| analytic |" in res.stdout and "| ppo |" in res.stdout and "| zero |" in res.stdout
    res = subprocess.run([script, "evaluate", "--model", str(tmp_path / "missing.zip")], capture_output=True,
                         text=True)
    assert res.returncode == 2 and "not found" in res.stderr and "Traceback" not in res.stderr


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_off_policy_algorithms_train_save_and_load(tmp_path, algo):
    from baselines.learned import LearnedPolicy
    from baselines.train import TrainConfig, train

    cfg = TrainConfig(scenario="door_circle", algo=algo, total_timesteps=240, num_swarms=1, env=KW, policy_net=[8],
                      checkpoint_every=1000, hyperparams={"learning_starts": 60, "batch_size": 32, "buffer_size": 1000})
    path = train(cfg, tmp_path / algo, progress=False)
    env = make(**KW)
    obs = env.reset_arrays(seed=0)
    policy = LearnedPolicy.load(path)
    policy.reset(env)
    a = policy.act(obs, env.agent_indices)
    assert a.shape == (6, 2) and np.all(np.abs(a) <= 1.0)


@pytest.mark.parametrize("kwargs,message", [
    ({"num_swarms": 0}, "num_swarms: expected an int of at least 1 swarm, got 0"),
    ({"num_swarms": 2.5}, "num_swarms: expected an int of at least 1 swarm, got 2.5"),
    ({"num_swarms": 2, "workers": 3}, r"workers: expected 1 ≤ workers ≤ num_swarms \(2\), got 3"),
    ({"num_swarms": 2, "workers": 1.5}, r"workers: .* got 1.5"),
])
def test_make_sb3_env_names_a_bad_count(kwargs, message):
    from baselines.sb3_vec_env import make_sb3_env

    with pytest.raises(ValueError, match=message):
        make_sb3_env("level0_static", num_robots=4, **kwargs)


def test_sb3_seed_refuses_a_seed_that_is_not_a_non_negative_int():
    from baselines.sb3_vec_env import make_sb3_env

    venv = make_sb3_env("level0_static", num_swarms=2, num_robots=4)
    for seed in ("x", -1, 1.5):
        with pytest.raises(ValueError, match="seed: expected a non-negative int or None"):
            venv.seed(seed)
    assert venv.seed(5) == list(range(5, 5 + venv.num_envs)) and len(venv.seed()) == venv.num_envs


def test_a_curriculum_over_swarm_sizes_keeps_the_robots_stepped_together(tmp_path, monkeypatch, capsys):
    import baselines.train as train_module
    from baselines.train import TrainConfig, train
    from swarm_region_env.config import ConfigError

    stages = [{"fraction": 0.5, "overrides": {"num_robots": 6}, "num_swarms": 2},
              {"fraction": 0.5, "overrides": {"num_robots": 12}, "num_swarms": 1}]
    made = []
    real = train_module.make_vec_env

    def recording(cfg, stage=None):
        venv = real(cfg, stage)
        made.append((venv.num_envs, venv.get_attr("num_swarms")[0]))
        return venv

    monkeypatch.setattr(train_module, "make_vec_env", recording)
    cfg = TrainConfig(scenario="level3_door", total_timesteps=480, num_swarms=2, env={"num_robots": 6},
                      train_env={"duration": 0.2}, curriculum=stages, policy_net=[8], checkpoint_every=10_000,
                      hyperparams={"n_steps": 10, "batch_size": 60, "n_epochs": 1})
    train(cfg, tmp_path / "run", progress=False, report="run")
    assert made == [(12, 2), (12, 1)]  # 6 robots × 2 swarms, then 12 × 1
    out = capsys.readouterr().out  # the progress lines count the run's agent-steps, not the stage's
    assert "run, stage 1 of 2: training, 0.00024 M" in out and "run, stage 2 of 2: training, 0.00048 M" in out
    rows = (tmp_path / "run" / "curve.csv").read_text().splitlines()
    assert len(rows) > 1

    with pytest.raises(ConfigError, match=r"curriculum\[1\]: 12 robots × 2 swarms = 24 .* first stage steps 6 × 2 = "
                                          r"12.*set curriculum\[1\]\.num_swarms to 1"):
        TrainConfig.from_sources(None, None, scenario="level3_door", num_swarms=2, env={"num_robots": 6},
                                 curriculum=[stages[0], {**stages[1], "num_swarms": None}])
    with pytest.raises(ConfigError, match=r"no whole number of swarms of 5 makes 12"):
        TrainConfig.from_sources(None, None, scenario="level3_door", num_swarms=2, env={"num_robots": 6},
                                 curriculum=[stages[0], {**stages[1], "overrides": {"num_robots": 5}}])


def test_scheduled_std_goes_linearly_to_its_final_value_then_holds():
    from baselines.callbacks import scheduled_std

    start = np.array([0.8, 0.4])
    np.testing.assert_allclose(scheduled_std(start, 0.2, 1000, 0), [0.8, 0.4])
    np.testing.assert_allclose(scheduled_std(start, 0.2, 1000, 250), [0.65, 0.35])
    np.testing.assert_allclose(scheduled_std(start, 0.2, 1000, 1000), [0.2, 0.2])
    np.testing.assert_allclose(scheduled_std(start, 0.2, 1000, 5000), [0.2, 0.2])


def test_a_std_schedule_sets_the_std_each_rollout_and_it_is_not_learnt(tmp_path, monkeypatch):
    import torch

    from baselines import callbacks
    from baselines.train import TrainConfig, train

    seen = []
    original = callbacks.scheduled_std
    monkeypatch.setattr(callbacks, "scheduled_std", lambda *a: seen.append(a[-1]) or original(*a))
    cfg = TrainConfig(scenario="door_circle", total_timesteps=960, num_swarms=2, env=KW, policy_net=[16],
                      hyperparams={"n_steps": 16, "batch_size": 48,
                                   "policy_kwargs": {"log_std_init": float(np.log(0.8))}},
                      std_schedule={"final": 0.1, "fraction": 0.5}, checkpoint_every=384)
    model = PPO.load(train(cfg, tmp_path / "run", progress=False))
    assert seen == [0, 192, 384, 576, 768]  # one rollout of 2 swarms × 6 robots × 16 steps each
    np.testing.assert_allclose(torch.exp(model.policy.log_std).detach().numpy(), [0.1, 0.1], rtol=1e-6)
    # saved at the last step of the rollout that started at 192 agent-steps, before its update
    early = PPO.load(tmp_path / "run" / "checkpoints" / "384" / "model.zip")
    np.testing.assert_allclose(torch.exp(early.policy.log_std).detach().numpy(), 0.8 - 0.7 * 192 / 480, rtol=1e-6)


def test_a_std_schedule_is_for_ppo_only():
    from baselines.train import TrainConfig
    from swarm_region_env.config import ConfigError

    with pytest.raises(ConfigError, match=r"std_schedule: .*algo ppo only"):
        TrainConfig.from_sources(None, algo="sac", overrides={"std_schedule": {"final": 0.1}})
    with pytest.raises(ConfigError, match=r"std_schedule\.final"):
        TrainConfig.from_sources(None, overrides={"std_schedule": {"final": 0.0}})


def _checkpoint_means(run):
    return {int(p.parent.name): np.load(p)["mean"] for p in sorted(run.glob("checkpoints/*/obs_rms.npz"))}


def test_normalize_until_freezes_the_running_statistics(tmp_path):
    from baselines.train import TrainConfig, train

    kw = dict(scenario="door_circle", total_timesteps=960, num_swarms=2, env=KW, policy_net=[16],
              hyperparams={"n_steps": 16, "batch_size": 48}, checkpoint_every=384)
    train(TrainConfig(**kw), tmp_path / "moving", progress=False)
    train(TrainConfig(**kw, normalize_until=192), tmp_path / "frozen", progress=False)
    moving, frozen = _checkpoint_means(tmp_path / "moving"), _checkpoint_means(tmp_path / "frozen")
    assert sorted(frozen) == [384, 768, 960]
    assert np.abs(frozen[384]).sum() > 0  # the first rollout did update them
    # frozen at the start of the second rollout (192 agent-steps): every later checkpoint has the same statistics,
    # those of the first rollout, which the unfrozen run shares and then moves on from
    for at in (768, 960):
        np.testing.assert_array_equal(frozen[at], frozen[384])
        assert not np.allclose(moving[at], frozen[at])
    final = np.load(tmp_path / "frozen" / "obs_rms.npz")["mean"]
    np.testing.assert_array_equal(final, frozen[384])


def test_normalize_until_needs_normalize():
    from baselines.train import TrainConfig
    from swarm_region_env.config import ConfigError

    with pytest.raises(ConfigError, match=r"normalize_until: .*normalize is false"):
        TrainConfig.from_sources(None, overrides={"normalize": False, "normalize_until": 1000})
    with pytest.raises(ConfigError, match=r"normalize_until"):
        TrainConfig.from_sources(None, overrides={"normalize_until": -1})


def _stagger_dones(venv, steps):
    venv.seed(3)
    venv.reset()
    out = []
    for _ in range(steps):
        _, _, done, infos = venv.step(np.zeros((venv.num_envs, 2)))
        out.append((done, infos))
    return out


@pytest.mark.parametrize("subprocess", [False, True])
def test_stagger_cuts_the_first_episodes_so_swarms_stay_spread(subprocess):
    # two runners of two swarms of 6 robots, episodes of 20 steps: swarm j of the 4 is cut after 5·j steps
    fns = [lambda: make_vector("door_circle", 2, **KW)] * 2
    venv = SwarmVecEnv(fns, subprocess=subprocess, stagger=True)
    steps = _stagger_dones(venv, 60)
    ends = [[t + 1 for t, (done, _) in enumerate(steps) if done[6 * j]] for j in range(4)]
    assert ends == [[20, 40, 60], [5, 25, 45], [10, 30, 50], [15, 35, 55]]
    assert [r.stagger for r in venv.runners] == [(0, 4), (2, 4)]
    for j, first in ((1, 4), (2, 9), (3, 14)):  # a cut: truncated and bootstrapped, not an episode
        done, infos = steps[first]
        rows = range(6 * j, 6 * j + 6)
        assert done[list(rows)].all() and done.sum() == 6
        for k in rows:
            assert infos[k]["TimeLimit.truncated"] is True
            assert infos[k]["terminal_observation"].shape == venv.observation_space.shape
            assert "episode" not in infos[k] and "swarm" not in infos[k]
    done, infos = steps[24]  # swarm 1's first whole episode after the cut: a logged one of 20 steps
    assert all(infos[k]["episode"]["l"] == 20 for k in range(6, 12))
    venv.close()


def test_stagger_changes_nothing_but_the_cut_swarms():
    plain = _stagger_dones(SwarmVecEnv([lambda: make_vector("door_circle", 2, **KW)]), 4)
    staggered = _stagger_dones(SwarmVecEnv([lambda: make_vector("door_circle", 2, **KW)], stagger=True), 4)
    for (d0, _), (d1, _) in zip(plain, staggered, strict=True):
        np.testing.assert_array_equal(d0, d1)  # swarm 1 is cut at step 10, after these
    venv = SwarmVecEnv([lambda: make_vector("door_circle", 2, **KW)], stagger=True)
    ref = SwarmVecEnv([lambda: make_vector("door_circle", 2, **KW)])
    for v in (venv, ref):
        v.seed(3)
        v.reset()
    for t in range(15):
        o1, r1, _, _ = venv.step(np.zeros((12, 2)))
        o0, r0, _, _ = ref.step(np.zeros((12, 2)))
        np.testing.assert_array_equal(o1[:6], o0[:6])  # swarm 0 runs its whole first episode in both
        np.testing.assert_array_equal(r1[:6], r0[:6])
        if t < 9:
            np.testing.assert_array_equal(o1[6:], o0[6:])
        elif t == 9:  # swarm 1 starts again: a fresh placement, not the other's next state
            assert not np.allclose(o1[6:], o0[6:])


def test_train_config_stagger_reaches_the_vec_env():
    from baselines.train import TrainConfig, make_vec_env

    cfg = TrainConfig(scenario="door_circle", num_swarms=2, env=KW, stagger=True)
    venv = make_vec_env(cfg)
    assert [r.stagger for r in venv.runners] == [(0, 2)]
    assert all(r.stagger is None for r in make_vec_env(TrainConfig(scenario="door_circle", num_swarms=2,
                                                                   env=KW)).runners)


def test_lr_schedule_anneals_the_learning_rate_over_the_run(tmp_path):
    from baselines.train import TrainConfig, train

    # 2 swarms of 6 robots × n_steps 16: rollouts of 192 agent-steps, starting at 0, 192, ..., 768 of 960
    kw = dict(scenario="door_circle", total_timesteps=960, num_swarms=2, env=KW, policy_net=[16],
              hyperparams={"n_steps": 16, "batch_size": 48, "learning_rate": 1e-3})
    model = PPO.load(train(TrainConfig(**kw, lr_schedule={"final": 0.0}), tmp_path / "annealed", progress=False))
    # the saved optimizer holds the rate of the last update, the last rollout's (load rebuilds lr_schedule)
    assert model.policy.optimizer.param_groups[0]["lr"] == pytest.approx(1e-3 * (1 - 768 / 960))
    half = PPO.load(train(TrainConfig(**kw, lr_schedule={"final": 1e-4, "fraction": 0.5}), tmp_path / "half",
                          progress=False))
    assert half.policy.optimizer.param_groups[0]["lr"] == pytest.approx(1e-4)  # reached at 480, then held
    constant = PPO.load(train(TrainConfig(**kw), tmp_path / "constant", progress=False))
    assert constant.policy.optimizer.param_groups[0]["lr"] == pytest.approx(1e-3)


def test_lr_schedule_is_refused_where_there_is_no_constant_rate_to_anneal():
    from baselines.train import TrainConfig
    from swarm_region_env.config import ConfigError

    with pytest.raises(ConfigError, match=r"lr_schedule: .*algo 'imitation'"):
        TrainConfig.from_sources(None, overrides={"algo": "imitation", "normalize": False, "lr_schedule": {"final": 0}})
    with pytest.raises(ConfigError, match=r"lr_schedule"):
        TrainConfig.from_sources(None, overrides={"lr_schedule": {"final": -1.0}})
