"""Learning at the paper's scale: the formation score, the learner's actuation at every N, the
kinematic ceiling, mixed-size batches, the permutation-invariant extractor, imitation."""

import numpy as np
import pytest

from swarm_region_env import load_config, make
from swarm_region_env.metrics import STEP_KEYS

STATIC = {"num_robots": 4, "region": {"shape": "circle", "radius": 1.5}, "obstacle": {"kind": "none"},
          "motion": {"velocity": [0.0, 0.0], "s1": {"knots": [[0.0, 1.0]]}, "s2": {"knots": [[0.0, 1.0]]}}}


def test_formation_score_against_a_hand_computed_case():
    # r = 0.3, s = 1, formation spacing 0.9 → neighbours must keep 0.27 m; tolerance 2 cm
    env = make(None, **STATIC)
    x = np.array([[0.0, 0.0], [0.25, 0.0],   # 0.25 m apart: both out
                  [1.0, 0.0],                 # nearest neighbour 0.75 m away, inside: in formation
                  [1.55, 0.0]])               # 5 cm outside the circle (beyond 2 cm): out
    env.reset_arrays(seed=0, options={"positions": x})
    m = env.core.metrics(0)
    assert m["fraction_in_formation"] == 0.25 and m["fraction_inside"] == 0.75
    # a neighbour at 0.28 m (≥ 0.27) keeps both in formation; the one outside is now 1.5 cm out (within 2 cm)
    x[1, 0], x[3, 0] = 0.28, 1.515
    env.reset_arrays(seed=0, options={"positions": x})
    assert env.core.metrics(0)["fraction_in_formation"] == 1.0
    # the threshold is formation_spacing · r: at 0.95, 0.28 m is too close
    env = make(None, **STATIC, formation_spacing=0.95)
    env.reset_arrays(seed=0, options={"positions": x})
    assert env.core.metrics(0)["fraction_in_formation"] == 0.5


def test_a_robot_in_contact_is_out_of_formation_and_the_score_is_averaged_over_the_episode():
    # formation spacing 0.1 (3 cm): two bodies 9 cm apart (radius 5 cm) overlap, so only the contact counts
    env = make(None, **STATIC, formation_spacing=0.1, duration=0.01)
    x = np.array([[0.0, 0.0], [0.09, 0.0], [1.0, 0.0], [-1.0, 0.0]])
    env.reset_arrays(seed=0, options={"positions": x})
    res = env.step_arrays(np.zeros((4, 2)))
    assert res.infos["contacts"][:2].min() > 0
    col = STEP_KEYS.index("fraction_in_formation")
    assert env.episode_metrics.data[-1, col] == 0.5
    while env.agents:
        env.step_arrays(np.zeros((len(env.agents), 2)))
    summary = env.summary()
    series = env.episode_metrics.series("fraction_in_formation")
    assert summary["time_avg_fraction_in_formation"] == pytest.approx(series.mean())
    assert summary["time_avg_fraction_in_formation"] <= summary["time_avg_fraction_inside"]


@pytest.mark.parametrize("backend", ["numpy", "auto"])
def test_formation_score_equals_brute_force_in_a_batch(backend):
    from swarm_region_env import make_vector

    venv = make_vector("level3_door", num_swarms=3, num_robots=20, kernels=backend)
    venv.reset_arrays(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(15):
        venv.step_arrays(rng.uniform(-1, 1, (venv.num_rows, 2)))
    core, cfg = venv.core, venv.config
    snap = core.snapshot
    row = core.record._rows[-1][:, STEP_KEYS.index("fraction_in_formation")]
    for k in range(3):
        idx = np.flatnonzero(snap.swarm == k)
        y = snap.y[idx]
        d = np.linalg.norm(y[:, None] - y[None], axis=2) + np.eye(len(idx)) * 1e9
        ok = ((snap.outside[idx] <= cfg.inside_tolerance) & (snap.contacts_robot[idx] == 0)
              & (d.min(axis=1) >= cfg.formation_spacing * cfg.spacing_radius))
        assert row[k] == pytest.approx(ok.sum() / (len(idx) + core.lost[k]), abs=1e-15)


def test_the_learners_speeds_and_lengths_scale_with_the_geometry_and_stay_exactly_at_n10():
    ten, hundred = load_config("level3_door"), load_config("level3_door", num_robots=100)
    before = {"v_max": 1.0, "velocity_scale": 1.0, "lost_distance": 1.0, "region_scale": 0.1}
    assert (ten.action.v_max, ten.learner.velocity_scale, ten.learner.lost_distance,
            ten.learner.reward.region_scale) == tuple(before.values())  # bit for bit the levels before
    q = np.sqrt(10.0)
    assert hundred.action.v_max == pytest.approx(q) and hundred.learner.lost_distance == pytest.approx(q)
    assert hundred.learner.velocity_scale == pytest.approx(q)
    assert hundred.learner.reward.region_scale == pytest.approx(0.1 * q)
    # the ratio of the learner's speed bound to the region's speed is the same at every N
    for cfg in (ten, hundred, load_config("level3_door", num_robots=37)):
        assert cfg.action.v_max / cfg.motion.velocity[0] == pytest.approx(np.sqrt(10.0))
    # a paper scenario, which has no learner_reference_robots, keeps its action bound when scaled
    assert load_config("door_circle", num_robots=400, scale_geometry=True).action.v_max == 1.0


def test_the_kinematic_ceiling_of_a_static_circle_has_its_closed_form():
    from baselines.ceiling import ceiling_episode

    # one robot 0.505 m outside a static circle of radius 1.5 on the region's x axis, v_max = 1 m/s, 20 ms
    # steps: within 2 cm once it has covered 0.485 m, at step 25; so 24 of the 400 steps count it outside
    cfg = dict(STATIC, num_robots=1, interface="learner", action={"kind": "flow_velocity", "v_max": 1.0},
               physics_dt=0.001, substeps=20, duration=8.0)
    value = ceiling_episode(None, 0, config=cfg, positions=np.array([[2.005, 0.0]]))
    assert value == pytest.approx(1.0 - 24 / 400, abs=1e-12)
    # 0.505 m outside along 45°: the box moves each axis at 1 m/s, √2 m/s along the diagonal: within 2 cm
    # after 0.485 / √2 m of each axis, at step 18 (17.1 steps); 17 steps outside
    diagonal = 2.005 * np.array([[np.sqrt(0.5), np.sqrt(0.5)]])
    value = ceiling_episode(None, 0, config=cfg, positions=diagonal)
    assert value == pytest.approx(1.0 - 17 / 400, abs=1e-12)
    # inside from the start: the ceiling is 1
    assert ceiling_episode(None, 0, config=cfg, positions=np.array([[0.3, 0.2]])) == 1.0


def test_mixed_size_batches_are_the_single_size_batches_row_for_row():
    pytest.importorskip("stable_baselines3", reason="the SB3 adapter is in the 'rl' extra")
    from baselines.sb3_vec_env import SwarmVecEnv, VectorFactory
    from baselines.train import TrainConfig, make_vec_env

    cfg = TrainConfig(scenario="level1_translating", mixed_sizes={10: 3, 20: 2}, total_timesteps=1000)
    mixed = make_vec_env(cfg, {"duration": 0.2})
    alone = [SwarmVecEnv([VectorFactory("level1_translating", k, {"duration": 0.2, "num_robots": n})])
             for n, k in ((10, 3), (20, 2))]
    assert mixed.num_envs == 3 * 10 + 2 * 20
    mixed.seed(5)
    alone[0].seed(5)
    alone[1].seed(5 + 30)  # the slots of the 20-robot batch start at 30 in the mixed one
    obs = mixed.reset()
    np.testing.assert_array_equal(obs, np.concatenate([a.reset() for a in alone]))
    rng = np.random.default_rng(0)
    for _ in range(12):  # past the 0.2 s episodes' ends and auto-resets
        actions = rng.uniform(-1, 1, (mixed.num_envs, 2)).astype(np.float32)
        mixed.step_async(actions)
        got = mixed.step_wait()
        parts = [actions[:30], actions[30:]]
        want = []
        for a, part in zip(alone, parts, strict=True):
            a.step_async(part)
            want.append(a.step_wait())
        for i in range(3):
            np.testing.assert_array_equal(got[i], np.concatenate([w[i] for w in want]))


def test_the_neighbor_set_extractor_ignores_slot_order_and_empty_slots():
    torch = pytest.importorskip("torch", reason="the extractor is in the 'rl' extra")
    from baselines.extractors import NeighborSetExtractor
    from swarm_region_env.interfaces.learner import learner_layout

    env = make("level1_translating")
    space = env.observation_space("robot_0")
    torch.manual_seed(0)
    ex = NeighborSetExtractor(space, hidden=16)
    obs = env.reset_arrays(seed=0).astype(np.float32)
    layout = learner_layout(12)
    k = 12
    perm = np.random.default_rng(1).permutation(k)
    shuffled = obs.copy()
    for name, width in (("neighbor_position", 2), ("neighbor_velocity", 2), ("neighbor_mask", 1)):
        sl = layout[name][0]
        shuffled[:, sl] = obs[:, sl].reshape(len(obs), k, width)[:, perm].reshape(len(obs), -1)
    a, b = ex(torch.as_tensor(obs)), ex(torch.as_tensor(shuffled))
    torch.testing.assert_close(a, b, rtol=1e-6, atol=1e-6)
    # an empty slot holding junk changes nothing
    junk = obs.copy()
    empty = np.flatnonzero(obs[:, layout["neighbor_mask"][0]].min(axis=1) == 0)
    assert len(empty) > 0
    row = empty[0]
    slot = int(np.flatnonzero(obs[row, layout["neighbor_mask"][0]] == 0)[0])
    junk[row, layout["neighbor_position"][0].start + 2 * slot] = 3.0
    torch.testing.assert_close(ex(torch.as_tensor(junk)), a, rtol=0, atol=0)
    assert a.shape == (len(obs), 13 + 32)


def test_imitation_loss_falls_and_the_model_evaluates(tmp_path):
    pytest.importorskip("stable_baselines3", reason="imitation trains an SB3 policy ('rl' extra)")
    import csv

    from baselines.learned import LearnedPolicy
    from baselines.rollout import run_episode
    from baselines.train import TrainConfig, train

    cfg = TrainConfig.from_sources(None, scenario="level1_translating", algo="imitation", total_timesteps=24_000,
                                   num_swarms=8, overrides={"normalize": False, "imitation.rounds": 4,
                                                            "imitation.max_updates": 400, "imitation.epochs": 60,
                                                            "train_env": {"duration": 2.0}})
    path = train(cfg, tmp_path, progress=False)
    rounds = list(csv.DictReader(open(tmp_path / "imitation.csv")))
    assert len(rounds) == 4
    for r in rounds:  # every round's fit lowers the error on everything gathered so far
        assert float(r["loss"]) < 0.9 * float(r["loss_before"]), rounds
    # and the student's own states (DAgger's later rounds) are labelled and learnt: the error on the data of
    # the last round falls below where the first round started
    assert float(rounds[-1]["loss"]) < float(rounds[0]["loss_before"]), rounds
    assert float(rounds[0]["expert_share"]) == 1.0 and float(rounds[-1]["beta"]) == 0.125
    policy = LearnedPolicy.load(path)
    roll = run_episode(make("level1_translating"), policy, seed=1000)
    assert roll.summary["time_avg_fraction_inside"] > 0.5  # zero action: 0.40
