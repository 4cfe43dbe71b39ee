"""Fuzzed configs and actions, determinism across processes, pickling, resource hygiene, NaN guard."""

import gc
import json
import pickle
import re
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swarm_region_env import ConfigError, list_scenarios, load_config, make
from tests.conftest import SMALL

VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-5, 500), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8), st.lists(st.floats(-3, 3), max_size=3),
    st.dictionaries(st.sampled_from(["shape", "radius", "kind", "knots", "mass", "a", "foo", "name", "clip",
                                     "half_side", "reward"]),
                    st.one_of(st.floats(-2, 5), st.text(max_size=6), st.integers(-1, 3)), max_size=3),
)
KEYS = st.sampled_from(["num_robots", "duration", "physics_dt", "substeps", "action", "start_time", "interface",
                        "region", "robot", "obstacle", "motion", "start", "sensing", "reward", "events", "bogus",
                        "robot.radius", "region.shape", "max_cycles", "spacing_radius", "inside_tolerance",
                        "interface.name", "interface.clip", "learner", "region.half_side", "region.params"])


@settings(max_examples=300, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["door_circle", "level3_door"]), st.dictionaries(KEYS, VALUES, max_size=4))
def test_any_config_validates_or_is_rejected_clearly(scenario, overrides):
    try:
        cfg = load_config(scenario, **overrides)
    except ConfigError as err:
        text = str(err)
        assert text.startswith("invalid swarm config") or "scenario" in text or "mapping" in text
        return
    assert load_config(None, config=cfg.model_dump()) == cfg  # what validates, round-trips


ACTIONS = st.one_of(
    st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=1, max_size=3),
             min_size=1, max_size=14),
    st.lists(st.floats(-2, 2), max_size=30),
    st.text(max_size=4),
)


@settings(max_examples=100, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(ACTIONS)
def test_any_action_array_steps_or_is_rejected_with_state_unchanged(raw):
    env = make(**SMALL)
    env.reset_arrays(seed=0)
    before = (env.positions, env.velocities, env.time)
    try:
        arr = np.array(raw, dtype=object) if isinstance(raw, str) else np.array(raw)
    except ValueError:  # ragged lists: numpy itself refuses
        return
    try:
        env.step_arrays(arr)
    except ValueError as err:
        assert "actions" in str(err)
        np.testing.assert_array_equal(env.positions, before[0])
        np.testing.assert_array_equal(env.velocities, before[1])
        assert env.time == before[2]
        return
    assert arr.shape == (12, 2) and np.all(np.isfinite(arr))
    assert env.time > before[2]


_TRAJECTORY = """
import hashlib, numpy as np
from swarm_region_env import make
from baselines.analytic import AnalyticController
env = make(num_robots=30, region={"radius": 0.9}, robot={"mass": [0.8, 1.2]})
obs = env.reset_arrays(seed=11)
c = AnalyticController(); c.reset(env)
h = hashlib.sha256()
for _ in range(300):
    obs = env.step_arrays(c.act(obs, env.agent_indices)).observations
    h.update(env.positions.tobytes()); h.update(env.velocities.tobytes())
print(h.hexdigest())
"""


def test_same_seed_bit_identical_in_two_processes():
    digests = [subprocess.run([sys.executable, "-c", _TRAJECTORY], capture_output=True, text=True, check=True).stdout
               for _ in range(2)]
    assert digests[0] == digests[1] and len(digests[0].strip()) == 64


def test_pickled_env_works():
    env = make(**SMALL, substeps=3)
    env.reset(seed=0)
    clone = pickle.loads(pickle.dumps(env))
    assert clone.config.substeps == 3
    a = clone.reset_arrays(seed=4)
    b = env.reset_arrays(seed=4)
    np.testing.assert_array_equal(a, b)
    clone.step_arrays(np.zeros((12, 2)))


def test_reset_close_cycles_do_not_grow_memory():
    env = make(num_robots=10, region={"radius": 0.6}, render_mode="rgb_array")

    def cycle(k):
        for i in range(k):
            env.reset(seed=i)
            env.step({a: np.zeros(2) for a in env.agents})
            if i % 50 == 0:
                env.render()
            env.close()

    cycle(60)  # warm caches (pygame, fonts, numpy, the numba dispatchers)
    # pymunk's bodies and spaces hold reference cycles: what the cyclic collector has not reached
    # yet is garbage, not a leak, and when it runs depends on everything else allocated
    gc.collect()
    tracemalloc.start()
    base = tracemalloc.take_snapshot()
    cycle(300)
    gc.collect()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    growth = sum(s.size_diff for s in after.compare_to(base, "filename"))
    # a leak of 2 kB or more per cycle (one swarm's snapshot is about 10 kB) would exceed this
    assert growth < 300 * 2_000, f"memory grew by {growth} bytes over 300 reset/close cycles"
    import pygame

    assert not pygame.display.get_init() or pygame.display.get_surface() is None


def test_non_finite_state_raises_naming_robot_and_step():
    env = make(**SMALL)
    env.reset_arrays(seed=0)
    env.step_arrays(np.zeros((12, 2)))
    body = env.world._bodies[5]
    body.velocity = (float("nan"), 0.0)
    with pytest.raises(FloatingPointError, match=r"robot_5 at step 2"):
        env.step_arrays(np.zeros((12, 2)))


def test_console_script_runs_an_episode_with_a_gif(tmp_path):
    script = Path(sys.executable).parent / "swarm-region"  # the console script pip installed
    assert script.is_file(), "install the project (pip install -e .) to get the swarm-region script"
    exe = [str(script)]
    out = subprocess.run([*exe, "scenarios"], capture_output=True, text=True, check=True).stdout
    assert out.count("\n") == len(list_scenarios()) and "door_circle" in out and "level3_door" in out
    res = subprocess.run([*exe, "run", "--scenario", "door_circle", "--policy", "analytic", "--seed", "0", "--out",
                          str(tmp_path / "r"), "--set", "num_robots=20", "--set", "region.radius=0.9",
                          "--set", "duration=0.2", "--quiet", "--gif"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    metrics = json.loads((tmp_path / "r" / "metrics.json").read_text())
    assert metrics["schema"] == "swarm-region-metrics/1" and metrics["command"] == "run"
    assert {"final_fraction_inside", "collisions", "final_max_s", "policy", "seed"} <= set(metrics["episodes"][0])
    assert len(metrics["per_step"]["time"]) == 100
    assert (tmp_path / "r" / "episode.gif").stat().st_size > 0


@pytest.mark.parametrize("bad,error,message", [
    ({"seed": "abc"}, ValueError, r"seed: expected a non-negative int or None, got 'abc'"),
    ({"seed": -1}, ValueError, r"seed: .* got -1"),
    ({"seed": 1.5}, ValueError, r"seed: .* got 1.5"),
    ({"options": {"positions": np.zeros((11, 2))}}, ValueError, r"options\['positions'\]: .* got shape \(11, 2\)"),
    ({"options": {"positions": np.full((12, 2), np.nan)}}, ValueError, r"options\['positions'\]: .* NaN or inf"),
    ({"options": {"positions": "far"}}, ValueError, r"options\['positions'\]: .* got str"),
    ({"options": [1]}, TypeError, r"options: expected a dict or None, got list"),
])
def test_a_bad_reset_is_refused_and_leaves_the_episode_running(bad, error, message):
    env, twin = make(**SMALL), make(**SMALL)
    for e in (env, twin):
        e.reset(seed=3)
        e.step({a: np.full(2, 0.3) for a in e.agents})
    with pytest.raises(error, match=message):
        env.reset(**bad)
    assert env.agents == twin.agents and env.time == twin.time
    actions = {a: np.full(2, -0.2) for a in env.agents}
    obs, twin_obs = env.step(actions)[0], twin.step(actions)[0]
    assert all(np.array_equal(obs[a], twin_obs[a]) for a in twin_obs)  # as if the bad reset had not been asked


def test_a_reset_ignores_option_keys_it_does_not_have():
    # PettingZoo's api_test resets with options={"options": 1}; an env ignores what it does not know
    env, twin = make(**SMALL), make(**SMALL)
    obs, twin_obs = env.reset(seed=0, options={"options": 1})[0], twin.reset(seed=0)[0]
    assert all(np.array_equal(obs[a], twin_obs[a]) for a in twin_obs)


@pytest.mark.parametrize("overrides,field", [
    ({"physics_dt": float("nan")}, "physics_dt"), ({"motion": {"velocity": [np.inf, 0.0]}}, "motion.velocity.0"),
    ({"region": {"radius": np.inf}}, "region.radius"), ({"reward": {"w_effort": -np.inf}}, "reward.w_effort"),
    ({"interface": {"name": "learner", "lost_penalty": np.inf}}, "interface.lost_penalty"),
])
def test_a_nan_or_inf_setting_is_refused_naming_its_field(overrides, field):
    with pytest.raises(ConfigError, match=rf"{re.escape(field)}: Input should be a finite number"):
        load_config("door_circle", **overrides)


@pytest.mark.parametrize("num_swarms", [0, -2, 1.5, "2", True])
def test_num_swarms_must_be_a_positive_int(num_swarms):
    from swarm_region_env import make_vector

    with pytest.raises(ValueError, match=rf"num_swarms: expected an int of at least 1 swarm, got {num_swarms!r}"):
        make_vector("level0_static", num_swarms=num_swarms, num_robots=4)
