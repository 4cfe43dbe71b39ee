"""make_vector: K swarms in one step give the trajectories of K single envs, end and reset swarm by
swarm, carry leaving and joining robots, and refuse bad input without touching the state."""

import numpy as np
import pytest

from baselines.analytic import AnalyticController
from swarm_region_env import ConfigError, SwarmVectorEnv, make, make_vector

SMALL = {"num_robots": 20, "scale_geometry": True}


def _pair(K, seed=7, steps=300, **kw):
    venv = make_vector(num_swarms=K, auto_reset=False, **kw)
    obs = venv.reset_arrays(seed=seed)
    P = venv.slots
    singles = [make(**kw) for _ in range(K)]
    s_obs = [e.reset_arrays(seed=seed + k * P) for k, e in enumerate(singles)]
    ctrl = AnalyticController()
    ctrl.configure(venv.config, venv.num_rows)
    ctrls = [AnalyticController() for _ in range(K)]
    for c, e in zip(ctrls, singles, strict=True):
        c.reset(e)
    worst, first = 0.0, 0.0
    for _ in range(steps):
        out = venv.step_arrays(ctrl.act(obs, np.arange(venv.num_rows)))
        obs = out.observations
        single = [e.step_arrays(c.act(o, e.agent_indices)) for o, e, c in zip(s_obs, singles, ctrls, strict=True)]
        s_obs = [r.observations for r in single]
        x = venv.core.snapshot.x
        worst = max(worst, max(np.abs(x[k * P:(k + 1) * P] - singles[k].positions).max() for k in range(K)))
        # swarm 0 sits at the origin of the shared space: everything it sees and is paid is the single env's
        first = max(first, np.abs(obs[:P] - s_obs[0]).max(), np.abs(out.rewards[:P] - single[0].rewards).max(),
                    np.abs(venv.core.snapshot.y[:P] - singles[0].snapshot.y).max())
    return worst, first


@pytest.mark.parametrize("scenario", ["door_circle", "tunnel_ring"])
def test_each_swarm_follows_its_single_env(scenario):
    """Swarm 0 is bit-identical (observations, rewards, region frame); the others, offset in the
    shared pymunk space, agree to 1e-12 m (their positions round at their offset's precision).
    The ring starts while it turns, so that C is a full matrix."""
    kw = SMALL if scenario == "door_circle" else {"start_time": 2.5}
    worst, first = _pair(4, scenario=scenario, **kw)
    assert first == 0.0
    assert worst < 1e-12


def test_swarms_end_and_reset_one_by_one():
    venv = make_vector(num_swarms=3, max_cycles=5, **SMALL)
    venv.reset_arrays(seed=0)
    P = venv.slots
    zeros = np.zeros((venv.num_rows, 2))
    venv.step_arrays(zeros)
    venv.reset_swarms([1])  # swarm 1 starts again: it ends one step after the others
    for _ in range(3):
        out = venv.step_arrays(zeros)
        assert not out.ended.any() and not out.truncated.any()
    out = venv.step_arrays(zeros)
    assert out.ended.tolist() == [True, False, True]
    assert out.truncated[:P].all() and not out.truncated[P:2 * P].any() and out.truncated[2 * P:].all()
    assert set(out.summaries) == {0, 2} and out.summaries[0]["steps"] == 5
    assert np.any(out.final_observations[:P] != 0) and np.all(out.final_observations[P:2 * P] == 0)
    # auto-reset: the ended swarms' returned observations are their new episodes' first ones
    assert not np.allclose(out.observations[:P], out.final_observations[:P]) and out.active.all()
    out = venv.step_arrays(zeros)
    assert out.ended.tolist() == [False, True, False] and out.summaries[1]["steps"] == 5


def test_auto_reset_continues_each_swarms_generator_like_a_single_env():
    venv = make_vector(num_swarms=2, max_cycles=3, **SMALL)
    venv.reset_arrays(seed=5)
    for _ in range(3):
        out = venv.step_arrays(np.zeros((venv.num_rows, 2)))
    assert out.ended.all()
    P = venv.slots
    for k in range(2):
        env = make(max_cycles=3, **SMALL)
        env.reset_arrays(seed=5 + k * P)
        second = env.reset_arrays()  # None continues the generator, as the auto-reset does
        x = venv.core.snapshot.x[k * P:(k + 1) * P]
        if k == 0:
            np.testing.assert_array_equal(out.observations[:P], second)
        # swarm 1 sits offset in the space: its start is the same to rounding (and ties in a
        # lattice start may then sort its neighbour slots differently)
        np.testing.assert_allclose(x, env.positions, rtol=0, atol=1e-13)


def test_leaving_and_joining_robots_inside_a_batch():
    events = [{"time": 0.01, "kind": "leave", "robot": 3}, {"time": 0.02, "kind": "join", "position": [0.0, 0.0]}]
    venv = make_vector(num_swarms=2, events=events, **SMALL)
    env = make(events=events, **SMALL)
    venv.reset_arrays(seed=1)
    env.reset_arrays(seed=1)
    P = venv.slots
    assert P == 21 and venv.active.tolist() == ([True] * 20 + [False]) * 2
    left = joined = None
    for step in range(12):
        out = venv.step_arrays(np.zeros((venv.num_rows, 2)))
        res = env.step_arrays(np.zeros((len(env.agents), 2)))
        if out.terminated.any():
            left = step
            assert np.flatnonzero(out.terminated).tolist() == [3, P + 3] and res.terminated.sum() == 1
            assert np.any(out.final_observations[3] != 0) and np.all(out.observations[3] == 0)
        if joined is None and out.active[20]:
            joined = step
        np.testing.assert_array_equal(out.observations[:P][out.active[:P]], res.observations[~res.terminated])
    assert left == 4 and joined == 9  # 0.01 s and 0.02 s at the 2 ms control period
    assert not out.active[3] and out.active[20] and out.active[P + 20]


def test_bad_input_is_refused_and_leaves_the_state():
    venv = make_vector(num_swarms=2, **SMALL)
    venv.reset_arrays(seed=0)
    x0 = venv.core.snapshot.x.copy()
    with pytest.raises(ValueError, match=r"actions: expected shape \(40, 2\)"):
        venv.step_arrays(np.zeros((20, 2)))
    bad = np.zeros((venv.num_rows, 2))
    bad[25, 0] = np.nan
    with pytest.raises(ValueError, match=r"non-finite value .* for swarm 1 robot_5"):
        venv.step_arrays(bad)
    with pytest.raises(ValueError, match="numeric"):
        venv.step_arrays(np.zeros((venv.num_rows, 2), dtype=object))
    np.testing.assert_array_equal(venv.core.snapshot.x, x0)
    assert venv.core.steps.tolist() == [0, 0]
    with pytest.raises(ValueError, match="num_swarms"):
        make_vector(num_swarms=0)
    with pytest.raises(ConfigError, match="unknown key"):
        make_vector(num_swarms=2, num_robot=3)


def test_inactive_rows_actions_are_ignored():
    events = [{"time": 0.01, "kind": "join", "position": [0.0, 0.0]}]
    venv = make_vector(num_swarms=2, events=events, **SMALL)
    venv.reset_arrays(seed=0)
    twin = make_vector(num_swarms=2, events=events, **SMALL)
    twin.reset_arrays(seed=0)
    rng = np.random.default_rng(0)
    before = venv.active.sum()
    for _ in range(8):  # the robots join at 0.01 s, the fifth 2 ms step
        a = rng.uniform(-1, 1, (venv.num_rows, 2))
        noisy = a.copy()
        noisy[~venv.active] = np.nan  # the joiners' rows are empty until they join: whatever they hold is ignored
        clean = a.copy()
        clean[~twin.active] = 0.0
        got, ref = venv.step_arrays(noisy), twin.step_arrays(clean)
        assert np.array_equal(got.observations, ref.observations) and np.array_equal(got.rewards, ref.rewards)
    assert venv.active.sum() == before + 2  # the joiners' rows are live now, and were steered like the twin's
    assert np.array_equal(venv.core.world.read()[0], twin.core.world.read()[0])


def test_make_vector_is_a_gymnasium_vector_env_over_robot_slots():
    import gymnasium
    from gymnasium.vector import AutoresetMode, VectorEnv

    default = make_vector("level0_static", num_swarms=1).metadata["autoreset_mode"]
    assert default == AutoresetMode.NEXT_STEP  # Gymnasium's own default
    venv = make_vector("level0_static", num_swarms=2, duration=0.1, autoreset_mode="SameStep", events=[
        {"time": 0.04, "kind": "leave", "robot": 3}, {"time": 0.06, "kind": "join", "position": [0.0, 0.0]}])
    assert isinstance(venv, VectorEnv) and venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert venv.num_envs == 2 * 11 and venv.single_action_space == gymnasium.spaces.Box(-1, 1, (2,), np.float32)
    assert venv.observation_space.shape == (22, *venv.single_observation_space.shape)
    obs, info = venv.reset(seed=0)
    assert obs.dtype == np.float32 and venv.observation_space.contains(obs) and info == {}
    again, _ = venv.reset(seed=0)
    np.testing.assert_array_equal(obs, again)
    events = []
    for _ in range(6):
        obs, rew, term, trunc, infos = venv.step(np.zeros((22, 2), np.float32))
        assert obs.dtype == np.float32 and rew.shape == term.shape == trunc.shape == (22,)
        done = term | trunc
        if done.any():
            np.testing.assert_array_equal(infos["_final_obs"], done)
            assert infos["final_obs"].shape == obs.shape
        events.append((set(np.flatnonzero(term)), set(np.flatnonzero(trunc))))
    # robot_3 leaves at 0.04 s (step 2): terminated, then an empty episode; robot_10 joins at 0.06 s (step 3),
    # which ends that slot's empty episode; at 0.1 s (step 5) every slot ends, the empty ones too
    assert events[1] == ({3, 14}, set()) and events[2] == (set(), {10, 21}) and events[4] == (set(), set(range(22)))
    assert not infos.get("_final_obs", np.zeros(22, bool)).any()


@pytest.mark.parametrize("mode", ["SameStep", "NextStep"])
def test_gymnasiums_vector_wrappers_run_over_it(mode):
    from gymnasium.wrappers.vector import ClipAction, NormalizeObservation, NormalizeReward, RecordEpisodeStatistics

    venv = make_vector("level0_static", num_swarms=2, duration=0.1, autoreset_mode=mode)
    assert venv.metadata["autoreset_mode"].value == mode
    if mode == "SameStep":
        # Gymnasium's observation wrappers take NEXT_STEP or DISABLED envs only (they would miss final_obs)
        with pytest.raises(ValueError, match="Expected autoreset_mode to be NEXT_STEP or DISABLED"):
            NormalizeObservation(venv)
    else:
        venv = NormalizeObservation(venv)
    venv = RecordEpisodeStatistics(ClipAction(NormalizeReward(venv)))
    venv.reset(seed=1)
    finished = []
    for _ in range(12):
        *_, infos = venv.step(np.zeros((20, 2), np.float32))
        if "episode" in infos:
            finished.append((infos["_episode"].sum(), set(infos["episode"]["l"])))
    # every slot's 5-step episodes, each recorded once (NEXT_STEP spends a step between them on the reset)
    assert finished == [(20, {5})] * 2


def _step_beside_same_step(venv, same, a):
    """Step ``venv`` (NEXT_STEP or DISABLED) and the SAME_STEP twin ``same`` by actions ``a``: rewards and
    flags are the same, and so are the observations, except that a slot done in the step returns its last
    one (SAME_STEP's final_obs). Returns the slots done, and SAME_STEP's observations."""
    obs, rew, term, trunc, _ = venv.step(a)
    s_obs, s_rew, s_term, s_trunc, s_info = same.step(a)
    for got, want in ((rew, s_rew), (term, s_term), (trunc, s_trunc)):
        np.testing.assert_array_equal(got, want)
    done = term | trunc
    np.testing.assert_array_equal(obs[~done], s_obs[~done])
    if done.any():
        np.testing.assert_array_equal(obs[done], s_info["final_obs"][done])
    return done, s_obs


@pytest.mark.parametrize("case", ["time limit, every swarm", "lost robot, one swarm"])
def test_next_step_autoreset_is_same_step_with_one_reset_step_between_episodes(case):
    """NEXT_STEP returns what SAME_STEP returns, bit for bit, except that the step which ends a slot's episode
    returns its last observation (SAME_STEP's final_obs), and the next step is that slot's reset: its action
    ignored, reward 0, not done, and the new episode's first observation (SAME_STEP's, one step earlier). A
    swarm whose episode ended is not stepped in that step, so both modes then run the same episodes."""
    if case.startswith("time"):
        kw = dict(scenario="level1_translating", num_swarms=2, duration=0.1)
        rng = np.random.default_rng(0)
        actions = [rng.uniform(-1, 1, (20, 2)).astype(np.float32) for _ in range(7)]
    else:  # swarm 0's one robot is pushed out of the region and lost (at step 36); swarm 1's is held
        kw = dict(scenario="level0_static", num_swarms=2, num_robots=1, duration=2.0)
        actions = [np.array([[1.0, 1.0], [0.0, 0.0]], np.float32)] * 40
    same, nxt = make_vector(autoreset_mode="SameStep", **kw), make_vector(autoreset_mode="NextStep", **kw)
    np.testing.assert_array_equal(same.reset(seed=4)[0], nxt.reset(seed=4)[0])
    steps = iter(actions)
    for a in steps:
        done, s_obs = _step_beside_same_step(nxt, same, a)
        if done.any():
            break
    else:
        pytest.fail("no episode ended")
    after = next(steps)
    s_next = same.step(after)
    n_reset = nxt.step(np.where(done[:, None], np.nan, after))  # a resetting slot's action is ignored
    np.testing.assert_array_equal(n_reset[0][done], s_obs[done])
    assert not (n_reset[1][done].any() or n_reset[2].any() or n_reset[3].any())
    np.testing.assert_array_equal(n_reset[0][~done], s_next[0][~done])  # the others stepped as in SAME_STEP
    np.testing.assert_array_equal(nxt.step(after)[0][done], s_next[0][done])  # the new episodes, a step behind


def test_next_step_autoreset_through_a_departure_and_a_join():
    venv = make_vector("level0_static", num_swarms=2, duration=0.1, autoreset_mode="NextStep", events=[
        {"time": 0.04, "kind": "leave", "robot": 3}, {"time": 0.06, "kind": "join", "position": [0.0, 0.0]}])
    twin = make_vector("level0_static", num_swarms=2, duration=0.1, events=venv.config.events,
                       autoreset_mode="SameStep")
    venv.reset(seed=0), twin.reset(seed=0)
    zeros = np.zeros((22, 2), np.float32)
    flags = []
    for t in range(6):
        a = zeros.copy()
        if t == 3:  # the joined robots' reset step: their actions are ignored
            a[[10, 21]] = np.nan
        obs, rew, term, trunc, infos = venv.step(a)
        *_, s_info = twin.step(zeros)
        flags.append((set(np.flatnonzero(term)), set(np.flatnonzero(trunc))))
        if t == 1:  # robot_3 left: its last observation, as SAME_STEP's final_obs
            np.testing.assert_array_equal(obs[[3, 14]], s_info["final_obs"][[3, 14]])
            assert infos["robot_present"][[3, 14]].all()
        if t == 2:  # its slot's reset step: an empty episode starts; robot_10 joins, ending slot 10's empty one
            assert not obs[[3, 14]].any() and rew[[3, 14]].tolist() == [0.0, 0.0]
            assert not obs[[10, 21]].any() and not infos["robot_present"][[10, 21]].any()
        if t == 3:  # slot 10's reset step: the joined robot's first observation, reward 0
            assert obs[[10, 21]].any(axis=1).all() and rew[[10, 21]].tolist() == [0.0, 0.0]
    assert flags[1] == ({3, 14}, set()) and flags[2] == (set(), {10, 21})
    assert flags[3] == (set(), set()) and flags[4] == (set(), set(range(22))) and flags[5] == (set(), set())


def test_disabled_autoreset_with_a_masked_reset_after_each_step_is_same_step():
    """DISABLED returns each ended episode's last observation and waits: stepping before the done slots are
    reset is refused (nothing changes), and ``reset(options={"reset_mask": done})`` at once gives, bit for
    bit, what SAME_STEP's step returned (through a departure, a join and the time limit)."""
    events = [{"time": 0.04, "kind": "leave", "robot": 3}, {"time": 0.06, "kind": "join", "position": [0.0, 0.0]}]
    kw = dict(scenario="level1_translating", num_swarms=2, duration=0.1, events=events)
    disabled, same = make_vector(autoreset_mode="Disabled", **kw), make_vector(autoreset_mode="SameStep", **kw)
    disabled.reset(seed=0), same.reset(seed=0)
    rng = np.random.default_rng(1)
    resets = 0
    for _ in range(11):
        a = rng.uniform(-1, 1, (22, 2)).astype(np.float32)
        done, s_obs = _step_beside_same_step(disabled, same, a)
        if done.any():
            state = disabled.state()
            with pytest.raises(RuntimeError, match=r"reset\(options=\{'reset_mask'"):
                disabled.step(a)
            np.testing.assert_array_equal(disabled.state(), state)
            np.testing.assert_array_equal(disabled.reset(options={"reset_mask": done})[0], s_obs)
            resets += 1
    assert resets == 6  # the departure, the join and the time limit, twice


def test_a_reset_mask_must_name_ended_episodes():
    venv = make_vector("level0_static", num_swarms=2, duration=0.1, autoreset_mode="Disabled")
    venv.reset(seed=0)
    venv.step(np.zeros((20, 2), np.float32))
    state = venv.state()
    for bad, message in ((np.ones(20, bool), r"slots \[0, 1, 2, 3, 4\] hold robots whose episodes go on"),
                         ([True] * 20, "got list"), (np.ones(19, bool), r"got shape \(19,\) of dtype bool")):
        with pytest.raises(ValueError, match=message):
            venv.reset(options={"reset_mask": bad})
        np.testing.assert_array_equal(venv.state(), state)
    for _ in range(4):  # to the time limit: every slot ends
        *_, term, trunc, _ = venv.step(np.zeros((20, 2), np.float32))
    assert (term | trunc).all()
    # a masked reset seeds the swarms it resets as reset(seed=) does
    fresh, _ = make_vector("level0_static", num_swarms=2, duration=0.1).reset(seed=7)
    np.testing.assert_array_equal(venv.reset(seed=7, options={"reset_mask": term | trunc})[0], fresh)


def test_autoreset_mode_names_the_modes_it_has():
    for bad in ("next_step", 3, [1]):
        with pytest.raises(ValueError, match="autoreset_mode: expected one of 'SameStep', 'NextStep', 'Disabled'"):
            make_vector("level0_static", num_swarms=1, autoreset_mode=bad)


def test_the_cleanrl_style_ppo_example_runs(tmp_path):
    pytest.importorskip("torch", reason="the example uses torch ('rl' extra)")
    import subprocess
    import sys
    from pathlib import Path

    example = Path(__file__).resolve().parents[1] / "examples" / "cleanrl_ppo.py"
    res = subprocess.run([sys.executable, str(example), "--updates", "2", "--steps", "8"], capture_output=True,
                         text=True, cwd=tmp_path, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "update 2: 5120 agent-steps" in res.stdout


def test_state_is_each_swarms_pettingzoo_state():
    """make_vector's state() (K, S) is, row by row, the PettingZoo env's state() of the same swarm (seed
    seed + k·P; swarm 0 bit for bit, the others to their offset's rounding), in the vector env's
    state_space; before a reset it says what to call."""
    venv = make_vector("level1_translating", num_swarms=2, observation_clip=5.0)
    with pytest.raises(RuntimeError, match="reset"):
        venv.state()
    venv.reset_arrays(seed=3)
    envs = [make("level1_translating", observation_clip=5.0) for _ in range(2)]
    for k, env in enumerate(envs):
        env.reset(seed=3 + k * venv.slots)
    for _ in range(3):
        venv.step_arrays(np.zeros((venv.num_rows, 2)))
        for env in envs:
            env.step({a: np.zeros(2) for a in env.agents})
    state = venv.state()
    assert state.shape == (2, envs[0].state_space.shape[0]) and state.dtype == np.float32
    assert all(venv.state_space.contains(row) for row in state)
    np.testing.assert_array_equal(state[0], envs[0].state())
    np.testing.assert_allclose(state[1], envs[1].state(), rtol=0, atol=1e-5)
    assert not np.allclose(state[0], state[1])


def test_a_list_of_seeds_gives_each_swarm_its_first_slots_seed_and_bad_seeds_reset_nothing():
    venv = make_vector("level0_static", num_swarms=3, num_robots=4, duration=0.5)
    P = venv.slots
    seeds = [1000 + i for i in range(venv.num_envs)]
    seeds[P], seeds[2 * P] = 77, 5  # swarm 1 takes 77, swarm 2 takes 5; the other entries are not read
    obs, _ = venv.reset(seed=seeds)
    for k, s in enumerate((1000, 77, 5)):
        single, _ = make_vector("level0_static", num_swarms=1, num_robots=4, duration=0.5).reset(seed=s)
        np.testing.assert_array_equal(obs[k * P:(k + 1) * P], single)
    listed, _ = venv.reset(seed=list(range(9, 9 + venv.num_envs)))
    np.testing.assert_array_equal(listed, venv.reset(seed=9)[0])  # seed + k·P either way
    np.testing.assert_array_equal(venv.reset(seed=np.arange(9, 9 + venv.num_envs))[0], listed)
    venv.step(np.full((venv.num_envs, 2), 0.5))
    before = venv.state()
    n = venv.num_envs
    for bad, message in ((seeds[:-1], rf"one seed per sub-environment \({n}\), got {n - 1}"),
                         ("x", "seed: expected a non-negative int or None, got 'x'"), (-2, "got -2"),
                         ([None] * P + ["y"] + [0] * (2 * P - 1), rf"seed\[{P}\]: .* got 'y'")):
        with pytest.raises(ValueError, match=message):
            venv.reset(seed=bad)
        np.testing.assert_array_equal(venv.state(), before)


def test_reset_swarms_refuses_swarms_it_does_not_have_and_resets_nothing():
    venv = make_vector("level0_static", num_swarms=2, num_robots=4, auto_reset=False, duration=0.5)
    venv.reset_arrays(seed=0)
    venv.step_arrays(np.full((venv.num_rows, 2), 0.5))
    before = venv.state()
    for swarms in ([2], [-1], [[0, 1]]):
        with pytest.raises(ValueError, match=r"swarms: expected indices of swarms in \[0, 2\)"):
            venv.reset_swarms(swarms)
        np.testing.assert_array_equal(venv.state(), before)


def test_reset_options_and_auto_reset_are_checked_by_name():
    with pytest.raises(TypeError, match="auto_reset: expected True or False, got 'no'"):
        make_vector("level0_static", num_swarms=1, auto_reset="no")
    venv = make_vector("level0_static", num_swarms=2, num_robots=4)
    venv.reset(seed=0)
    venv.step(np.full((venv.num_envs, 2), 0.5, np.float32))
    before = venv.state()
    for reset in (venv.reset, venv.reset_arrays):
        with pytest.raises(TypeError, match="options: expected a dict or None, got int"):
            reset(options=5)
        np.testing.assert_array_equal(venv.state(), before)
    venv.reset(seed=0, options={"not_a_key": 1})  # unknown keys are ignored, as Gymnasium's envs do


def test_gymnasium_make_vec_maps_num_envs_to_whole_swarms_and_takes_observation_wrappers_by_default():
    import gymnasium
    from gymnasium.wrappers.vector import NormalizeObservation

    from swarm_region_env import GYMNASIUM_ID

    venv = gymnasium.make_vec(GYMNASIUM_ID, num_envs=30, scenario="level1_translating", num_robots=10)
    assert isinstance(venv, SwarmVectorEnv) and venv.num_swarms == 3 and venv.num_envs == 30
    wrapped = NormalizeObservation(venv)  # NEXT_STEP, Gymnasium's default: its observation wrappers run over it
    obs, _ = wrapped.reset(seed=0)
    assert obs.shape == (30, venv.single_observation_space.shape[0])
    wrapped.step(np.zeros((30, 2), np.float32))
    for bad in (25, 0, 5):
        with pytest.raises(ValueError, match="num_envs: the sub-environments are robot slots, 10 per swarm"):
            gymnasium.make_vec(GYMNASIUM_ID, num_envs=bad, scenario="level1_translating", num_robots=10)
