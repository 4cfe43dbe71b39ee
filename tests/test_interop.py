"""The env where users plug it in: PettingZoo's own tests at the time limit with robots leaving and
joining, SuperSuit (its defects pinned as strict xfails), TorchRL's PettingZoo wrapper through a
departure, the TorchRL env over make_vector; each skipped with a reason where its library is absent."""

import math

import numpy as np
import pytest

from swarm_region_env import make, swarm_region_v0
from tests.conftest import SMALL

EVENTS = {"events": [{"time": 0.004, "kind": "leave", "robot": 3}, {"time": 0.008, "kind": "join",
                                                                     "position": [0.0, 0.0]}]}


def _no_nan(value) -> bool:
    if isinstance(value, dict):
        return all(_no_nan(v) for v in value.values())
    return not (isinstance(value, float) and math.isnan(value))


def test_parallel_seed_test_over_episodes_that_reach_the_time_limit_with_leaving_and_joining():
    from pettingzoo.test import parallel_seed_test

    parallel_seed_test(lambda: swarm_region_v0.parallel_env(**SMALL, **EVENTS, max_cycles=12), num_cycles=30)
    env = swarm_region_v0.parallel_env(**SMALL, **EVENTS, max_cycles=12)
    env.reset(seed=0)
    while env.agents:
        *_, infos = env.step({a: np.zeros(2) for a in env.agents})
    swarm = infos["robot_0"]["swarm"]
    assert all(_no_nan(i) for i in infos.values())
    assert swarm["converged"] in (True, False) and (swarm["converged"] or swarm["time_to_convergence"] == math.inf)


def test_learner_level_passes_pettingzoo_api_tests():
    from pettingzoo.test import api_test, parallel_api_test

    parallel_api_test(swarm_region_v0.parallel_env(scenario="level3_door", max_cycles=20), num_cycles=40)
    api_test(swarm_region_v0.env(scenario="level1_translating", max_cycles=10), num_cycles=20)


def test_every_observation_bound_is_finite_with_a_clip_and_normalizing_wrappers_work():
    ss = pytest.importorskip("supersuit", reason="SuperSuit is in the 'rl' extra")
    env = swarm_region_v0.parallel_env(**SMALL, observation_clip=50.0)
    space = env.observation_space("robot_0")
    assert np.isfinite(space.low).all() and np.isfinite(space.high).all()
    assert np.isfinite(env.state_space.low).all() and np.isfinite(env.state_space.high).all()
    learner = swarm_region_v0.parallel_env(scenario="level0_static")  # the learner's are finite always
    assert np.isfinite(learner.observation_space("robot_0").high).all()
    wrapped = ss.normalize_obs_v0(ss.dtype_v0(env, np.float32), env_min=-1.0, env_max=1.0)
    obs, _ = wrapped.reset(seed=0)
    for _ in range(5):
        assert all(np.isfinite(o).all() and np.all(np.abs(o) <= 1.0 + 1e-5) for o in obs.values())
        obs, *_ = wrapped.step({a: np.zeros(2) for a in wrapped.agents})
    raw, _ = env.reset(seed=0)
    assert all(env.observation_space(a).contains(o) for a, o in raw.items())


@pytest.mark.xfail(strict=True, reason="SuperSuit 3.11 black_death_v3 tests terminations & truncations, so an "
                   "episode never ends at the time limit; this xfail reports when SuperSuit is fixed")
def test_supersuit_black_death_ends_the_episode_at_the_time_limit():
    ss = pytest.importorskip("supersuit", reason="SuperSuit is in the 'rl' extra")
    env = ss.black_death_v3(swarm_region_v0.parallel_env(**SMALL, max_cycles=3))
    env.reset(seed=0)
    for _ in range(3):
        *_, trunc, _ = env.step({a: np.zeros(2) for a in env.agents})
    assert all(trunc.values()) and not env.agents


def test_torchrl_pettingzoo_wrapper_rolls_out_through_a_departure():
    pytest.importorskip("torchrl", reason="TorchRL is in the 'torchrl' extra")
    from torchrl.envs import PettingZooWrapper

    base = swarm_region_v0.parallel_env(**SMALL, events=[{"time": 0.006, "kind": "leave", "robot": 3}],
                                        max_cycles=8)
    env = PettingZooWrapper(env=base, use_mask=True, done_on_any=False, categorical_actions=False, seed=0)
    td = env.rollout(8, break_when_any_done=False)
    group = next(iter(env.group_map))
    mask = td["next", group, "mask"]
    assert mask.shape[-1] == 12
    assert mask[0].sum() == 12 and mask[-2].sum() == 11  # robot_3 left at the third step; all done at the end
    assert not bool(mask[-1].any())
    assert not bool(td["next", "done"][:-1].any()) and bool(td["next", "done"][-1].all())


def test_torchrl_env_over_make_vector():
    pytest.importorskip("torchrl", reason="TorchRL is in the 'torchrl' extra")
    import torch
    from torchrl.envs.utils import check_env_specs

    from swarm_region_env.torchrl_env import SwarmTorchEnv

    env = SwarmTorchEnv("level1_translating", num_swarms=3, max_cycles=6,
                        events=[{"time": 0.04, "kind": "leave", "robot": 2}])
    check_env_specs(env)
    env.set_seed(0)
    td = env.rollout(6, break_when_any_done=False)
    mask = td["next", "robots", "mask"]
    assert mask.shape == (3, 6, 10) and mask[:, 0].sum() == 30 and mask[:, -2].sum() == 27
    assert not bool(mask[:, -1].any())  # the swarms' episodes are over: they wait for a reset
    assert bool(td["next", "robots", "terminated"][:, 1:, 2].all())
    assert bool(td["next", "done"][:, -1].all()) and not bool(td["next", "done"][:, :-1].any())
    partial = env.reset(env.reset().set("_reset", torch.tensor([[True], [False], [False]])))
    assert partial["robots", "observation"].shape == (3, 10, env.vector.obs_dim)


def test_torchrl_env_refuses_a_wrong_action_shape_missing_actions_and_a_bad_seed():
    pytest.importorskip("torchrl", reason="TorchRL is in the 'torchrl' extra")
    import torch

    from swarm_region_env.torchrl_env import SwarmTorchEnv

    env = SwarmTorchEnv("level0_static", num_swarms=2, num_robots=4, max_cycles=6)
    td = env.reset()
    before = env.vector.state()
    td.set(("robots", "action"), torch.zeros(2, 4, 3))
    with pytest.raises(ValueError, match=r"\('robots', 'action'\): expected shape \(2, 4, 2\).* got \(2, 4, 3\)"):
        env.step(td)
    np.testing.assert_array_equal(env.vector.state(), before)
    with pytest.raises(KeyError, match=r"\('robots', 'action'\): the tensordict has no actions"):
        env.step(td.exclude(("robots", "action")))
    np.testing.assert_array_equal(env.vector.state(), before)
    for seed in ("x", -3, 2.5):
        with pytest.raises(ValueError, match="seed: expected a non-negative int or None"):
            env.set_seed(seed)


def test_human_rendering_shows_simulated_time():
    """At the 2 ms control period one frame in 17 is drawn, so 1 s simulated is about 1 s shown at 30 fps."""
    env = make(**SMALL, render_mode="human")
    env.reset(seed=0)
    drawn = []
    for _ in range(100):
        env.step({a: np.zeros(2) for a in env.agents})
        before = env._drawn_at
        env.render()
        drawn.append(env._drawn_at != before)
    env.close()
    assert 5 <= sum(drawn) <= 7  # 0.2 s simulated at 30 frames per second


def test_all_agents_gives_every_possible_agent_finite_values_through_a_departure_and_a_join():
    from swarm_region_env.wrappers import all_agents

    env = all_agents(swarm_region_v0.parallel_env(**SMALL, **EVENTS, max_cycles=8))
    possible = env.possible_agents
    assert len(possible) == 13  # 12 robots and one that joins
    obs, infos = env.reset(seed=0)
    assert list(obs) == possible and not infos["robot_12"]["active"] and infos["robot_0"]["active"]
    steps = 0
    while env.agents:
        assert env.agents == possible
        actions = {a: np.full(2, np.nan) if not infos[a]["active"] else np.zeros(2) for a in possible}
        obs, rew, term, trunc, infos = env.step(actions)  # an absent agent's (NaN) action is dropped
        steps += 1
        for d in (obs, rew, term, trunc, infos):
            assert list(d) == possible
        assert all(np.isfinite(o).all() for o in obs.values()) and all(math.isfinite(r) for r in rew.values())
        for a in possible:
            if not infos[a]["active"]:  # zero, or the nearest value the space allows (constant fields)
                space = env.observation_space(a)
                assert term[a] and rew[a] == 0.0 and np.array_equal(obs[a], np.clip(0.0, space.low, space.high))
        if steps == 2:  # robot_3 leaves at 4 ms: its last transition, then absent
            assert infos["robot_3"]["active"] and term["robot_3"]
        if steps == 3:
            assert not infos["robot_3"]["active"] and term["robot_3"]
        if steps == 4:
            assert infos["robot_12"]["active"] and not term["robot_12"]  # joined at 8 ms
    assert steps == 8 and all(trunc[a] for a in possible) and env.agents == []
    with pytest.raises(KeyError, match="missing actions for live agents"):
        env.reset(seed=1)
        env.step({"robot_0": np.zeros(2)})
    with pytest.raises(KeyError, match=r"unknown agents \['robot_77'\]"):
        env.step({**{a: np.zeros(2) for a in possible}, "robot_77": np.zeros(2)})


def test_env_state_and_torchrl_state_are_one_layout():
    """The PettingZoo env's state() and TorchRL's "state" of the same swarm, seed and clip are the same
    values, laid out as global_state says: slot-ordered positions relative to x_o, velocities, mask,
    x_o, the region values, C, Ċ, t."""
    pytest.importorskip("torchrl", reason="TorchRL is in the 'torchrl' extra")
    from swarm_region_env.global_state import state_size
    from swarm_region_env.torchrl_env import SwarmTorchEnv

    events = [{"time": 0.02, "kind": "leave", "robot": 1}]
    env = make("level1_translating", events=events, observation_clip=5.0)
    torch_env = SwarmTorchEnv("level1_translating", num_swarms=1, events=events, observation_clip=5.0)
    env.reset(seed=3)
    torch_env.set_seed(3)
    td = torch_env.reset()
    for _ in range(2):  # robot_1 leaves at the second step
        env.step({a: np.zeros(2) for a in env.agents})
        td = torch_env.step(td.set(("robots", "action"), torch_env.action_spec.zero()[("robots", "action")]))["next"]
    state, p = env.state(), len(env.possible_agents)
    assert state.shape == (state_size(p),) and env.state_space.contains(state)
    np.testing.assert_array_equal(state, td["state"][0].numpy())
    snap = env.snapshot
    np.testing.assert_allclose(state[: 2 * p].reshape(p, 2)[snap.slot], snap.x - snap.region.xo[0], rtol=1e-6)
    assert state[4 * p + 1] == 0.0 and state[4 * p: 5 * p].sum() == p - 1  # robot_1 has left
    np.testing.assert_allclose(state[5 * p: 5 * p + 2], snap.region.xo[0], rtol=1e-6)
    assert state[-1] == np.float32(snap.region.t[0])
