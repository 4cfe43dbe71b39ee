"""PettingZoo's own API tests, plus the multi-step determinism its seed test does not cover."""

import numpy as np
import pytest
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, parallel_seed_test, render_test, state_test

from swarm_region_env import make, swarm_region_v0
from tests.conftest import SMALL

EVENTS = {
    "events": [{"time": 0.01, "kind": "leave", "robot": 3}, {"time": 0.02, "kind": "join", "position": [0.0, 0.0]}]
}


@pytest.mark.parametrize("scenario", ["door_circle", "door_square", "tunnel_ellipse", "tunnel_ring"])
def test_parallel_api(scenario):
    env = swarm_region_v0.parallel_env(scenario=scenario, num_robots=10)
    parallel_api_test(env, num_cycles=60)


def test_parallel_api_with_robots_leaving_and_joining():
    env = swarm_region_v0.parallel_env(**SMALL, **EVENTS)
    parallel_api_test(env, num_cycles=30)
    env.reset(seed=1)
    seen = set()
    for _ in range(10):
        _, _, term, _, _ = env.step({a: env.action_space(a).sample() for a in env.agents})
        seen |= {a for a, t in term.items() if t}
    assert seen == {"robot_3"}
    assert "robot_3" not in env.agents and "robot_12" in env.agents
    assert len(env.possible_agents) == 13


def test_step_result_flags_say_whether_any_row_ended():
    """StepResult.any_terminated / any_truncated (what the dict layer reads instead of scanning the arrays)
    equal terminated.any() / truncated.any() at every step: a leave, a join, the time limit."""
    env = make(**SMALL, **EVENTS, duration=0.08)
    env.reset_arrays(seed=2)
    seen = set()
    while env.agents:
        res = env.step_arrays(np.zeros((len(env.agents), 2)))
        assert res.any_terminated == bool(res.terminated.any())
        assert res.any_truncated == bool(res.truncated.any())
        seen |= {"term"} if res.any_terminated else set()
        seen |= {"trunc"} if res.any_truncated else set()
    assert seen == {"term", "trunc"}


def test_aec_api():
    api_test(swarm_region_v0.env(**SMALL, max_cycles=20), num_cycles=40)


def test_max_cycles():
    max_cycles_test(swarm_region_v0)  # PettingZoo's: exactly max_cycles steps, parallel and AEC
    env = swarm_region_v0.parallel_env(**SMALL, max_cycles=3)
    env.reset(seed=0)
    truncs = [env.step({a: np.zeros(2) for a in env.agents})[3] for _ in range(3)]
    assert not any(truncs[1].values()) and all(truncs[2].values()) and env.agents == []


def test_render_modes():
    render_test(lambda render_mode=None: swarm_region_v0.env(**SMALL, render_mode=render_mode))
    env = swarm_region_v0.parallel_env(**SMALL, render_mode="human")  # a window on SDL's dummy driver
    env.reset(seed=0)
    assert env.render() is None
    env.close()
    with pytest.raises(ValueError, match="render_mode"):
        swarm_region_v0.parallel_env(render_mode="video")


def test_rgb_array_frame_shows_robots_and_walls():
    env = swarm_region_v0.parallel_env(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    # walls (grey), robots inside (green) and the region boundary (blue) are all drawn
    colors = {tuple(c) for c in frame.reshape(-1, 3)[::7]}
    assert (90, 90, 90) in colors and (40, 150, 60) in colors and (30, 80, 200) in colors
    env.close()
    env.close()  # idempotent


def test_state():
    state_test(swarm_region_v0.env(**SMALL, max_cycles=10), swarm_region_v0.parallel_env(**SMALL, max_cycles=10))
    env = make(**SMALL)
    env.reset(seed=0)
    assert env.state().shape == env.state_space.shape
    assert env.state_space.contains(env.state())


def test_parallel_seed():
    parallel_seed_test(lambda: swarm_region_v0.parallel_env(**SMALL), num_cycles=50)


def test_spaces_are_cached_and_the_layout_says_what_each_field_holds():
    env = make(**SMALL)
    a = env.possible_agents[0]
    assert env.observation_space(a) is env.observation_space(a)
    assert env.action_space(a) is env.action_space(a)
    assert env.metadata["name"] == "swarm_region_v0" and env.metadata["is_parallelizable"]
    obs = env.reset_arrays(seed=0)
    env.step_arrays(np.full((12, 2), 0.3))
    obs = env.step_arrays(np.full((12, 2), 0.3)).observations
    field = {name: obs[:, sl].reshape(len(obs), *shape) for name, (sl, shape) in env.observation_layout.items()}
    st = env.region_state
    np.testing.assert_allclose(field["rel_position"], env.positions - st.xo, rtol=1e-12)
    np.testing.assert_allclose(field["velocity"], env.velocities, rtol=1e-12)
    np.testing.assert_array_equal(field["region"][0], st.published())
    nearest = field["neighbor_rel_position"][:, 0]
    d = np.linalg.norm(env.positions[:, None] - env.positions[None], axis=2) + np.eye(12) * 1e9
    np.testing.assert_allclose(np.linalg.norm(nearest, axis=1), d.min(axis=1), rtol=1e-12)
    assert field["neighbor_mask"].sum(axis=1).tolist() == np.minimum((d <= 0.45).sum(axis=1), 12).tolist()


def _rollout(seed, steps=200, **kw):
    env = make(**SMALL, **kw)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(123)
    history = [np.stack(list(obs.values()))]
    for _ in range(steps):
        obs, *_ = env.step({a: rng.uniform(-1, 1, 2) for a in env.agents})
        history.append(np.stack(list(obs.values())))
    return np.stack(history)


def test_same_seed_same_observations_for_200_steps():
    np.testing.assert_array_equal(_rollout(7), _rollout(7))


def test_different_seeds_different_starts():
    a, b = _rollout(1, steps=0), _rollout(2, steps=0)
    assert not np.allclose(a, b)


def test_seed_persists_across_resets():
    env = make(**SMALL)
    first = env.reset_arrays(seed=5)
    second = env.reset_arrays()
    env2 = make(**SMALL)
    env2.reset_arrays(seed=5)
    np.testing.assert_array_equal(second, env2.reset_arrays())
    assert not np.array_equal(first, second)


def test_registered_with_pettingzoo():
    import pettingzoo

    env = pettingzoo.make("parallel", "swarm_region/swarm_region-v0", num_robots=8, region={"radius": 0.6})
    obs, _ = env.reset(seed=0)
    assert len(obs) == 8


def test_episode_truncates_at_duration_with_swarm_metrics():
    env = make(**SMALL, duration=0.05)
    env.reset(seed=0)
    steps = 0
    while env.agents:
        _, _, term, trunc, infos = env.step({a: np.zeros(2) for a in env.agents})
        steps += 1
    assert steps == round(0.05 / env.config.control_dt)
    assert all(trunc.values()) and not any(term.values())
    swarm = infos["robot_0"]["swarm"]
    assert swarm is not infos["robot_1"]["swarm"]
    assert {"final_fraction_inside", "collisions", "wall_contacts", "min_pair_distance_over_rs"} <= set(swarm)


def test_infos_are_fresh_per_agent():
    env = make(**SMALL)
    env.reset(seed=0)
    _, _, _, _, infos = env.step({a: np.zeros(2) for a in env.agents})
    infos["robot_0"]["region_violation"] = -1.0
    assert infos["robot_1"]["region_violation"] != -1.0
    assert {"region_violation", "spacing_violation", "contacts", "inside"} <= set(infos["robot_1"])


def test_each_step_returns_its_own_dicts():
    """The all-False termination and truncation dicts and the infos are new dicts every step: a
    caller changing one step's changes no other step's."""
    env = make(**SMALL)
    env.reset(seed=0)
    zero = {a: np.zeros(2, dtype=np.float32) for a in env.agents}
    _, _, term, trunc, infos = env.step(zero)
    term["robot_0"], trunc["robot_1"] = True, True
    infos.clear()
    _, _, term2, trunc2, infos2 = env.step(zero)
    assert term2 is not term and not any(term2.values()) and not any(trunc2.values())
    assert set(infos2) == set(env.agents) and term2 is not trunc2


def test_dict_actions_must_be_numeric():
    env = make(**SMALL)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="numeric"):
        env.step({a: ["0.1", "0.2"] for a in env.agents})
    with pytest.raises(ValueError, match="numeric"):
        env.step({a: np.zeros(3) if a == "robot_0" else np.zeros(2) for a in env.agents})
    env.step({a: [0, 1] for a in env.agents})  # integers are numbers


@pytest.mark.parametrize("bad,got", [(np.zeros(3), r"shape \(3,\) of dtype float64"), (1.0, r"shape \(\)"),
                                     (None, "dtype object"), (["a", "b"], "dtype <U1"),
                                     ([[0.0], [1.0]], r"shape \(2, 1\)")])
def test_a_malformed_dict_action_names_its_agent_and_what_it_got(bad, got):
    env = make(**SMALL)
    env.reset(seed=0)
    for actions in ({a: bad if a == "robot_3" else np.zeros(2) for a in env.agents},
                    dict(reversed({a: bad if a == "robot_3" else np.zeros(2) for a in env.agents}.items()))):
        with pytest.raises(ValueError, match=r"actions\['robot_3'\]: expected a numeric array of shape \(2,\), "
                                             rf"got .*{got}"):
            env.step(actions)
    assert env.time == 0.0


def test_infos_are_built_when_read_and_are_an_ordinary_dict():
    """``infos`` holds its per-agent dicts unbuilt until a value is read; every way of reading
    (index, get, items, values, dict(), **, json, pickle, copy) sees the built dicts, a write made
    before any read survives, and the values are the array path's columns."""
    import copy
    import json
    import pickle

    from swarm_region_env.core import INFO_KEYS

    env = make("door_circle", num_robots=6)
    env.reset(seed=0)
    acts = {a: np.full(2, 0.25, np.float32) for a in env.agents}
    infos = env.step(acts)[4]
    assert isinstance(infos, dict) and list(infos) == env.agents and len(infos) == 6 and "robot_5" in infos
    assert dict.__getitem__(infos, "robot_0") is None  # not built by keys, len or in
    built = dict(infos)
    assert type(built) is dict and all(set(v) == {*INFO_KEYS, "reward_terms"} for v in built.values())
    assert {**infos} == built == infos and json.loads(json.dumps(infos)) == built
    assert type(pickle.loads(pickle.dumps(infos))) is dict and copy.deepcopy(infos) == built
    twin = make("door_circle", num_robots=6)
    twin.reset_arrays(seed=0)
    cols = twin.step_arrays(np.full((6, 2), 0.25)).infos
    assert [v["outside_distance"] for v in infos.values()] == cols["outside_distance"].tolist()
    assert [infos.get(a)["paper_reward"] for a in env.agents] == cols["paper_reward"].tolist()
    later = env.step(acts)[4]
    later["robot_0"] = {"mine": 1}
    assert later["robot_0"] == {"mine": 1} and set(later["robot_1"]) == {*INFO_KEYS, "reward_terms"}
    assert all(isinstance(v, dict) for _, v in env.step(acts)[4].items())
