"""The reward's terms against a brute-force evaluation of the paper's f and g."""

import numpy as np

from swarm_region_env import make
from swarm_region_env.motion import to_region_frame


def test_penalties_and_reward_match_brute_force():
    env = make(num_robots=100, reward={"w_region": 2.0, "w_spacing": 3.0, "w_effort": 0.01, "w_collision": 5.0})
    env.reset_arrays(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(20):
        res = env.step_arrays(rng.uniform(-0.3, 0.3, (100, 2)))
    y = to_region_frame(env.region_state, env.positions)
    f = env.region.values(y)
    region = np.sum(np.maximum(f, 0) ** 2, axis=1)
    d = y[:, None] - y[None]
    g = np.maximum(0.3**2 - np.einsum("ijk,ijk->ij", d, d), 0)
    np.fill_diagonal(g, 0)
    spacing = np.sum(g**2, axis=1)
    got_region, got_spacing = env.current_penalties()
    np.testing.assert_allclose(got_region, region, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(got_spacing, spacing, rtol=1e-12, atol=1e-15)
    u = env.last_forces
    contacts = res.infos["contacts"]
    expected = -env.config.control_dt * (2 * region + 3 * spacing + 0.01 * np.sum(u**2, axis=1) + 5 * contacts)
    np.testing.assert_allclose(res.rewards, expected, rtol=1e-12)
    assert spacing.sum() > 0 and region.sum() > 0


def test_the_lost_penalty_is_derived_from_the_learners_discount_and_training_refuses_a_larger_one():
    import pytest

    from swarm_region_env.errors import ConfigError

    def penalty(**learner):
        return make("level0_static", interface=learner).interface.lost_penalty

    bound = 1.0 + 1.0 + 0.5 + 0.4 + 0.1 + 1.0  # the default weights: one step costs at most this
    assert penalty() == pytest.approx(bound / (1 - 0.99))
    assert penalty(reward={"gamma": 0.995}) == pytest.approx(bound / (1 - 0.995))
    assert penalty(lost_penalty=50.0) == 50.0
    # staying forever costs at most bound / (1 − γ): with the default penalty, losing never pays
    for gamma in (0.9, 0.98, 0.99):
        stay = sum(gamma**t * bound for t in range(20_000))
        assert penalty(reward={"gamma": gamma}) >= stay - 1e-6
    from baselines.train import TrainConfig

    smoke = "configs/train/smoke.yaml"
    TrainConfig.from_sources(smoke, overrides={"hyperparams.gamma": 0.99})
    with pytest.raises(ConfigError, match=r"hyperparams.gamma: 0.995 exceeds .* interface.reward.gamma \(0.99\)"):
        TrainConfig.from_sources(smoke, overrides={"hyperparams.gamma": 0.995})
    TrainConfig.from_sources(smoke, overrides={"hyperparams.gamma": 0.995, "interface.reward.gamma": 0.995})
    # the older spelling of the learner's settings, as saved runs have it
    TrainConfig.from_sources(smoke, overrides={"hyperparams.gamma": 0.995, "learner.lost_penalty": 800.0})


def test_learner_rewards_stay_in_the_interfaces_reward_range_and_sum_to_the_episode_returns():
    """Random actions on level 3 with shaping: every step's reward of a robot that is not lost lies in
    ``reward_range``, the range is not wider than its terms make it, and ``episode_returns`` is the sum."""
    env = make("level3_door", interface={"reward": {"shaping": 0.5}}, duration=2.0)
    low, high = env.core.interface.reward_range
    w = env.config.interface.reward
    assert (low, high) == (-(1.0 + 1.0 + 0.5 + 0.4 + 0.1 + 1.0) - 0.5 * (1 + w.gamma), 0.5 * (1 + w.gamma))
    env.reset_arrays(seed=4)
    rng = np.random.default_rng(1)
    total = np.zeros(len(env.possible_agents))
    seen_low = np.inf
    while env.agents:
        res = env.step_arrays(rng.uniform(-1, 1, (len(env.agents), 2)))
        total[res.indices] += res.rewards
        kept = ~res.terminated  # a lost robot also pays the lost penalty
        assert (res.rewards[kept] >= low).all() and (res.rewards[kept] <= high).all()
        seen_low = min(seen_low, res.rewards[kept].min(initial=np.inf))
    assert seen_low < -2.0  # the test reached the reward's lower terms, not only its edge near zero
    np.testing.assert_allclose(env.episode_returns(), total, rtol=1e-12)


def _sums_to_the_reward(terms: dict, reward: float) -> None:
    import pytest

    assert sum(terms.values()) == pytest.approx(reward, rel=1e-12, abs=1e-12)


def test_the_named_reward_terms_sum_to_the_reward_in_every_api():
    """infos["reward_terms"]: the learner's eight terms (with shaping, a crowding indicator and a lost robot's
    penalty) and the paper's four, each robot's summing to its reward; the vector env's as columns."""
    from swarm_region_env import make_vector, swarm_region_v0
    from swarm_region_env.kernels import LEARNER_TERMS, PAPER_TERMS

    env = swarm_region_v0.parallel_env(scenario="level3_door", interface={"reward": {"shaping": 0.5}})
    env.reset(seed=0)
    positions = env.positions.copy()
    positions[0] = (positions[:, 0].mean() + 40.0, 0.0)  # far outside: lost at once
    positions[2] = positions[1] + (0.5 * env.config.spacing_radius, 0.0)  # crowded: the formation term
    env.reset(seed=0, options={"positions": positions})
    rng = np.random.default_rng(0)
    seen = set()
    for step in range(30):
        _, rew, term, _, infos = env.step({a: rng.uniform(-1, 1, 2) for a in env.agents})
        for a, info in infos.items():
            terms = info["reward_terms"]
            assert tuple(terms) == LEARNER_TERMS
            _sums_to_the_reward(terms, rew[a])
            seen |= {k for k, v in terms.items() if v != 0.0}
        if step == 0:
            assert term["robot_0"] and infos["robot_0"]["reward_terms"]["lost"] == -env.core.interface.lost_penalty
    assert {"region", "outside", "spacing", "formation", "shaping", "lost"} <= seen
    paper = swarm_region_v0.parallel_env(scenario="door_circle", num_robots=30, region={"radius": 0.8})
    paper.reset(seed=1)
    for _ in range(5):
        _, rew, _, _, infos = paper.step({a: rng.uniform(-1, 1, 2) for a in paper.agents})
    for a, info in infos.items():
        assert tuple(info["reward_terms"]) == PAPER_TERMS
        _sums_to_the_reward(info["reward_terms"], rew[a])
    venv = make_vector("level1_translating", num_swarms=2, num_robots=10)
    venv.reset(seed=0)
    _, rew, _, _, infos = venv.step(rng.uniform(-1, 1, (20, 2)))
    columns = infos["reward_terms"]
    np.testing.assert_allclose(sum(columns[name] for name in LEARNER_TERMS), rew, rtol=1e-12, atol=1e-12)
    assert columns["_region"].all()


def test_a_shared_reward_mixes_each_robots_with_its_neighbours_mean_by_hand():
    from swarm_region_env.rewards import Reward

    total = np.array([1.0, 2.0, 4.0])
    terms = np.array([[0.25, 0.75], [2.0, 0.0], [1.0, 3.0]])
    neighbors = np.array([[1, 2], [0, -1], [-1, -1]])  # robot 2 senses nobody: it keeps its own
    got = Reward(total, terms, ("a", "b")).shared(neighbors, 0.5)
    np.testing.assert_allclose(got.total, [0.5 * 1 + 0.5 * 3.0, 0.5 * 2 + 0.5 * 1, 4.0])
    np.testing.assert_allclose(got.terms, [[0.125 + 0.5 * 1.5, 0.375 + 0.5 * 1.5], [1.0 + 0.125, 0.375], [1.0, 3.0]])
    np.testing.assert_allclose(got.terms.sum(axis=1), got.total)
    same = Reward(total, terms, ("a", "b"))
    assert same.shared(neighbors, 0.0) is same


def test_the_env_pays_the_shared_reward_over_the_neighbours_it_senses():
    """neighbor_share changes what is paid, not what happens: the same seed and actions give the same motion,
    and each step's reward is the own reward mixed over the snapshot's neighbour rows."""
    import pytest

    from swarm_region_env.errors import ConfigError

    own = make("level3_door", num_robots=30, duration=1.0)
    shared = make("level3_door", num_robots=30, duration=1.0, interface={"reward": {"neighbor_share": 0.4}})
    own.reset_arrays(seed=3)
    shared.reset_arrays(seed=3)
    rng = np.random.default_rng(2)
    for _ in range(25):
        a = rng.uniform(-1, 1, (30, 2))
        r_own, r_shared = own.step_arrays(a), shared.step_arrays(a)
        np.testing.assert_array_equal(own.positions, shared.positions)
        nb = shared.core.snapshot.neighbors
        sensed = (nb >= 0).any(axis=1)
        assert sensed.mean() > 0.5
        mean = np.array([r_own.rewards[row[row >= 0]].mean() if (row >= 0).any() else np.nan for row in nb])
        expected = np.where(sensed, 0.6 * r_own.rewards + 0.4 * mean, r_own.rewards)  # alone: its own
        np.testing.assert_allclose(r_shared.rewards, expected, rtol=1e-12, atol=1e-12)
    with pytest.raises(ConfigError, match="neighbor_share"):
        make("level3_door", interface={"reward": {"neighbor_share": 1.5}})


def test_the_graded_formation_term_pays_the_fraction_of_spacings_a_robot_is_crowded_at():
    """formation_spacings: robots 0 and 1 at 0.92 r·s (s = 1) are crowded at 0.95 and 1.00 of the score's five
    spacings, so each pays 2/5 of w_formation; robot 2, 1.5 r from both, pays nothing. At the default (0.9
    alone) neither pays, and at [0.95] alone each pays all of it."""
    import pytest

    from swarm_region_env import swarm_region_v0
    from swarm_region_env.errors import ConfigError

    def formation_terms(**reward):
        env = swarm_region_v0.parallel_env(scenario="level0_static", num_robots=3,
                                           interface={"reward": {"w_formation": 2.0, **reward}})
        env.reset(seed=0)
        r = env.config.spacing_radius
        env.reset(seed=0, options={"positions": np.array([[0.0, 0.0], [0.92 * r, 0.0], [0.46 * r, 1.5 * r]])})
        _, _, _, _, infos = env.step({a: np.zeros(2) for a in env.agents})
        return [infos[f"robot_{i}"]["reward_terms"]["formation"] for i in range(3)]

    assert formation_terms(formation_spacings=[0.8, 0.85, 0.9, 0.95, 1.0]) == pytest.approx([-0.8, -0.8, 0.0])
    assert formation_terms() == [0.0, 0.0, 0.0]
    assert formation_terms(formation_spacings=[0.95]) == [-2.0, -2.0, 0.0]
    with pytest.raises(ConfigError, match="formation_spacings"):
        formation_terms(formation_spacings=[])
