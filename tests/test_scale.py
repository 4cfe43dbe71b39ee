"""Learning at the paper's scale: the formation score, the learner's actuation at every N, the
kinematic ceiling, mixed-size batches, the permutation-invariant extractor, imitation."""

import numpy as np
import pytest

from swarm_region_env import load_config, make
from swarm_region_env.errors import ConfigError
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
        assert row[k] == pytest.approx(ok.sum() / (len(idx) + core.episodes.lost[k]), abs=1e-15)


def test_the_learners_speeds_and_lengths_scale_with_the_geometry_and_stay_exactly_at_n10():
    ten, hundred = load_config("level3_door"), load_config("level3_door", num_robots=100)
    before = {"v_max": 1.0, "velocity_scale": 1.0, "lost_distance": 1.0, "region_scale": 0.1}
    assert (ten.action.v_max, ten.interface.velocity_scale, ten.interface.lost_distance,
            ten.interface.reward.region_scale) == tuple(before.values())  # bit for bit the levels before
    q = np.sqrt(10.0)
    assert hundred.action.v_max == pytest.approx(q) and hundred.interface.lost_distance == pytest.approx(q)
    assert hundred.interface.velocity_scale == pytest.approx(q)
    assert hundred.interface.reward.region_scale == pytest.approx(0.1 * q)
    # the ratio of the learner's speed bound to the region's speed is the same at every N
    for cfg in (ten, hundred, load_config("level3_door", num_robots=37)):
        assert cfg.action.v_max / cfg.motion.velocity[0] == pytest.approx(np.sqrt(10.0))
    # a paper scenario, which has no learner_reference_robots, keeps its action bound when scaled
    assert load_config("door_circle", num_robots=400, scale_geometry=True).action.v_max == 1.0


@pytest.mark.parametrize("n, substeps", [(10, 20), (100, 20), (150, 16), (200, 14), (1000, 6)])
def test_above_the_control_reference_the_control_period_shrinks_so_that_a_step_reaches_no_further(n, substeps):
    cfg, paper = load_config("level3_door", num_robots=n), load_config("level3_door", num_robots=100)
    assert cfg.substeps == substeps and cfg.physics_dt == paper.physics_dt
    # the step's reach at the speed bound, in units of the spacing r (which does not scale), within the
    # rounding of the substeps of the paper's size's
    reach = cfg.action.v_max * cfg.control_dt / cfg.spacing_radius
    assert reach <= paper.action.v_max * paper.control_dt / paper.spacing_radius * (1 + 1 / (2 * substeps))
    assert cfg.num_steps == round(cfg.duration / cfg.control_dt)


def test_a_control_reference_without_the_learners_reference_is_refused():
    with pytest.raises(ConfigError, match="control_reference_robots"):
        load_config("door_circle", control_reference_robots=100)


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

    cfg = TrainConfig(scenario="level1_translating", mixed_sizes={10: 3, 20: 2}, total_timesteps=1000,
                      train_env={"duration": 0.2})
    mixed = make_vec_env(cfg)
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


@pytest.mark.parametrize("kind, features", [("neighbor_set", 13 + 32), ("neighbor_graph", 3 * 16)])
def test_the_neighbor_extractors_ignore_slot_order_and_empty_slots(kind, features):
    torch = pytest.importorskip("torch", reason="the extractor is in the 'rl' extra")
    from baselines.extractors import EXTRACTORS
    from swarm_region_env.interfaces.learner import learner_layout

    env = make("level1_translating")
    space = env.observation_space("robot_0")
    torch.manual_seed(0)
    ex = EXTRACTORS[kind](space, hidden=16)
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
    assert a.shape == (len(obs), features) and ex.features_dim == features and torch.isfinite(a).all()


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


def test_every_shipped_training_config_validates_with_its_task():
    from pathlib import Path

    from baselines.train import TrainConfig

    paths = sorted(Path(__file__).resolve().parents[1].glob("configs/train/*.yaml"))
    assert len(paths) > 20
    for path in paths:
        cfg = TrainConfig.from_sources(path)  # also checks the discount against the task's lost penalty
        assert cfg.total_timesteps >= 600_000, path.name


def _evaluation(folder, policy, scores, n, scenario="level3_door", first_seed=1000, **extra):
    """A metrics.json as evaluate writes it: one episode per score (formation, inside, collisions)."""
    from baselines.results import write_metrics

    rows = [{"scenario": scenario, "policy": policy, "seed": first_seed + i, "num_robots": n,
             "formation_score": f - 0.1, "time_avg_fraction_in_formation": f, "time_avg_fraction_inside": f + 0.05,
             "min_pair_distance_over_rs": 0.5, "collisions_per_robot": c, "lost_per_robot": 0.0,
             "paper_return_per_robot": -1.0, **extra} for i, (f, c) in enumerate(scores)]
    folder.mkdir(parents=True)
    write_metrics(folder / "metrics.json", "evaluate", rows, ["time_avg_fraction_in_formation"])


def test_leaderboard_rows_carry_sizes_budget_and_tails(tmp_path):
    pytest.importorskip("rliable", reason="the leaderboard's intervals use rliable ('rl' extra)")
    import json

    from baselines.board import build

    runs = tmp_path / "runs"
    for seed, base in enumerate((0.80, 0.82, 0.84, 0.86, 0.88)):
        run = runs / "level3_door_n100_set" / f"seed{seed}"
        _evaluation(run / "eval_n100", f"seed{seed}", [(base, 1.0), (base + 0.02, 3.0), (base - 0.5, 9.0)], 100)
        (run / "train_config.yaml").write_text("scenario: level3_door\nalgo: ppo\nextractor: neighbor_set\n"
                                               "total_timesteps: 5000000\nenv: {num_robots: 100}\n")
    mixed = runs / "level3_door_mixed_ppo" / "seed0"
    _evaluation(mixed / "eval_n200", "seed0", [(0.7, 2.0)] * 3, 200)
    (mixed / "train_config.yaml").write_text("scenario: level3_door\nalgo: ppo\ntotal_timesteps: 5000000\n"
                                             "mixed_sizes: {10: 16, 100: 2}\nenv: {num_robots: 100}\n")
    _evaluation(runs / "level3_door" / "reference" / "eval_n100", "analytic", [(0.9, 1.5), (0.95, 1.0)], 100)
    thresholds = {f"time_avg_fraction_in_formation_{k}": v for k, v in zip((80, 85, 90, 95, 100),
                                                                           (0.9, 0.8, 0.7, 0.2, 0.0), strict=True)}
    _evaluation(runs / "level3_door" / "reference" / "eval_n100_validation", "analytic", [(0.9, 1.5)], 100,
                first_seed=500, **thresholds)
    (runs / "ceiling.json").write_text(json.dumps([{"scenario": "level3_door", "num_robots": 100, "mean": 0.997}]))
    text = build(runs, tmp_path / "board")
    rows = json.loads((tmp_path / "board" / "leaderboard.json").read_text())
    by = {(r["policy"], r["train_num_robots"], r["eval_num_robots"]): r for r in rows if r["split"] == "test"}
    learned = by[("ppo-set", 100, 100)]
    assert learned["agent_steps"] == 5_000_000 and learned["runs"] == 5 and learned["episodes"] == 15
    assert learned["split"] == "test" and learned["tuning"] is None and learned["expert_labels"] is None
    assert learned["formation_score"]["iqm"] == pytest.approx(learned["time_avg_fraction_in_formation"]["iqm"] - 0.1)
    formation = learned["time_avg_fraction_in_formation"]
    assert set(formation) == {"iqm", "ci_low", "ci_high", "worst", "tail"}
    episodes = np.array([[b, b + 0.02, b - 0.5] for b in (0.80, 0.82, 0.84, 0.86, 0.88)]).ravel()
    assert formation["worst"] == pytest.approx(0.30) and formation["tail"] == pytest.approx(np.percentile(episodes, 10))
    collisions = learned["collisions_per_robot"]
    assert collisions["worst"] == 9.0 and collisions["tail"] == pytest.approx(np.percentile([1, 3, 9] * 5, 90))
    assert by[("ppo", "mixed", 200)]["agent_steps"] == 5_000_000
    reference = by[("analytic", None, 100)]
    assert reference["agent_steps"] is None and reference["train_num_robots"] is None and reference["runs"] == 2
    assert "0.997" in text and "ppo-set" in text
    assert (tmp_path / "board" / "transfer.png").is_file()
    transfer = (tmp_path / "board" / "transfer.md").read_text()  # the families with a mixed row, whatever algorithm
    assert "| ppo, N = mixed | – | 0.600 |" in transfer and "| analytic (2 ms) | 0.825 | – |" in transfer
    assert (tmp_path / "board" / "profiles_n100.png").is_file()
    # the ranking: references first, each cell IQM [CI] (collisions), the learned row's budget beside it
    ranking = (tmp_path / "board" / "ranking_n100.md").read_text().splitlines()
    assert ranking[0] == "| policy, N = 100 | level3_door | search | agent-steps | expert labels |"
    assert ranking[2].startswith("| analytic | ") and ranking[3].startswith("| ppo-set | ")
    ci = learned["formation_score"]
    assert f"{ci['iqm']:.3f} [{ci['ci_low']:.3f}, {ci['ci_high']:.3f}] " in ranking[3]
    assert ranking[3].endswith("| – | 5 M | – |")
    # the validation rows' parts, with the score without its 1.00 r·s threshold (0.65 = mean of 0.9 … 0.2)
    validation = next(r for r in rows if r["split"] == "validation")
    assert validation["formation_score_80_95"]["iqm"] == pytest.approx(0.65)
    parts = (tmp_path / "board" / "parts_n100_validation.md").read_text()
    assert "score 80–95%" in parts.splitlines()[0] and "| 0.650 (1) |" in parts


def test_the_reference_velocity_policy_commands_the_controllers_velocity_field():
    from baselines.analytic import AnalyticController, control_terms
    from baselines.policies import make_policy
    from swarm_region_env import actions as act

    env = make("level3_door", start_time=5.0)
    env.reset_arrays(seed=2)
    policy = make_policy("analytic-velocity")
    policy.reset(env)
    a = policy.act(None, env.agent_indices)
    assert a.shape == (10, 2) and np.all(np.abs(a) <= 1.0)
    # unclipped rows: the commanded velocity is flow + κ (ẋ_r − flow), κ = k_p / gain = 5
    target = act.to_command(a, env.config.action, env.core.snapshot).target
    flow = act.flow_velocity(env.core.snapshot)
    ctrl = AnalyticController()
    from baselines.evaluate import analytic_config

    ctrl.configure(analytic_config(env.config, None), 10)
    terms = control_terms(env.core.paper_observations(), np.zeros((10, 2)), ctrl.region, ctrl.gains,
                          env.config.spacing_radius, 1.0, 1.0, 12)
    free = np.all(np.abs(a) < 1.0, axis=1)
    assert free.any()
    np.testing.assert_allclose(target[free], (flow + 5.0 * (terms.xr_dot - flow))[free], atol=1e-12)
    policy = make_policy("analytic-velocity")
    policy.gain = 1.0
    policy.reset(env)
    one = act.to_command(policy.act(None, env.agent_indices), env.config.action, env.core.snapshot).target
    free = np.all(np.abs(policy.act(None, env.agent_indices)) < 1.0, axis=1)
    np.testing.assert_allclose(one[free], terms.xr_dot[free], atol=1e-12)


def test_every_training_config_validates_and_names_its_first_stage():
    """Each YAML of configs/train loads (its scenario and task too), and a second stage's init_from is
    a first stage that exists there, as scripts/scale_runs.py expects."""
    from pathlib import Path

    from baselines.train import TrainConfig

    folder = Path(__file__).resolve().parents[1] / "configs" / "train"
    paths = sorted(folder.glob("*.yaml"))
    assert len(paths) > 40
    for path in paths:
        cfg = TrainConfig.from_sources(path, seed=0)
        if cfg.init_from is not None:
            first = Path(cfg.init_from).parts[-3]
            assert (folder / f"{first}.yaml").is_file(), (path.name, first)
            assert TrainConfig.from_sources(folder / f"{first}.yaml").extractor == cfg.extractor, path.name


def test_observe_speed_appends_how_far_an_action_carries_at_each_size():
    """learner.observe_speed adds one last field, r / (10 v_max dt): 1.5 on level 3 at N = 10, smaller by
    √(N / 10) at larger N (v_max grows with the geometry); the other fields are unchanged, and the kernel
    writes what the numpy reference does."""
    from tests import oracles

    values = {}
    for n in (10, 40):
        plain = make("level3_door", num_robots=n)
        env = make("level3_door", num_robots=n, learner={"observe_speed": True})
        a, b = plain.reset_arrays(seed=5), env.reset_arrays(seed=5)
        layout = env.core.interface.layout
        assert list(layout)[-1] == "speed" and b.shape[1] == a.shape[1] + 1
        np.testing.assert_array_equal(b[:, :-1], a)
        assert env.observation_space("robot_0").contains(b[0].astype(np.float32))
        res = env.step_arrays(np.full((n, 2), 0.3))
        np.testing.assert_array_equal(res.observations, oracles.learner_observations(env.core.interface,
                                                                                     env.snapshot))
        values[n] = b[:, -1]
        assert np.all(values[n] == values[n][0])
    assert values[10][0] == pytest.approx(1.5)
    assert values[40][0] == pytest.approx(1.5 / 2.0)
