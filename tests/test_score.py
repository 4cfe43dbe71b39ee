"""The benchmark's primary score, formation_score, and the seed splits, against hand-computed cases."""

import numpy as np
import pytest

from baselines.splits import TEST, TRAINING_BASE, VALIDATION, check_split, split_of, split_seeds, training_seeds
from swarm_region_env import load_config, make
from swarm_region_env.errors import UsageError
from swarm_region_env.metrics import _COL, SCORE_KEYS, STEP_KEYS, EpisodeMetrics, manoeuvre_window, phase_masks
from tests import oracles


def _placed(positions):
    """door_circle's region at t = 0 (a circle of 1.5 m, r = 0.3 m) with robots at ``positions`` (m), and the
    step metrics of that state from the kernel and from the numpy reference."""
    env = make("door_circle", num_robots=len(positions))
    env.reset_arrays(seed=0, options={"positions": np.asarray(positions, dtype=float)})
    core, cfg = env.core, env.config
    args = (core.snapshot, np.zeros((len(positions), 2)), cfg.control_dt, cfg.spacing_radius, cfg.inside_tolerance,
            True, core.wall_far_side, np.zeros(1), np.zeros(1), np.zeros(1), core._formation_d2)
    return core.backend.step_metrics(*args)[0], oracles.step_metrics(*args)[0]


def test_the_in_formation_fraction_at_each_spacing_threshold_by_hand():
    r = 0.3
    # robots 0 and 1 are 0.87 r apart; 2 and 3 have no neighbour within r; 4 is outside the region
    positions = [(0.0, 0.0), (0.87 * r, 0.0), (-1.0, 0.0), (0.0, 1.0), (3.0, 0.0)]
    kernel, reference = _placed(positions)
    np.testing.assert_array_equal(kernel, reference)
    expected = dict(zip(SCORE_KEYS, (4 / 5, 4 / 5, 2 / 5, 2 / 5, 2 / 5), strict=True))  # 0.80 … 1.00 r·s
    for key, value in expected.items():
        assert kernel[STEP_KEYS.index(key)] == pytest.approx(value), key
    assert kernel[STEP_KEYS.index("fraction_in_formation")] == pytest.approx(2 / 5)  # formation_spacing 0.9
    # 0.97 r apart: in formation at every threshold but 1.00
    kernel, _ = _placed([(0.0, 0.0), (0.97 * r, 0.0)])
    assert [kernel[STEP_KEYS.index(k)] for k in SCORE_KEYS] == [1.0, 1.0, 1.0, 1.0, 0.0]


def test_formation_score_is_the_mean_over_thresholds_and_phases_partition_the_steps():
    times = np.array([1.0, 2.0, 3.0, 5.0, 14.0, 15.0])
    data = np.zeros((len(times), len(STEP_KEYS)))
    data[:, _COL["time"]] = times
    columns = np.array([[1.0, 1.0, 0.5, 0.5, 0.0]] * 3 + [[1.0, 0.8, 0.6, 0.4, 0.2]] * 3)
    for c, key in enumerate(SCORE_KEYS):
        data[:, _COL[key]] = columns[:, c]
    scores = EpisodeMetrics(data, manoeuvre=(4.0, 14.0)).formation_scores()
    per_step = columns.mean(axis=1)  # 0.6, 0.6, 0.6, 0.6, 0.6, 0.6 by construction
    assert scores["formation_score"] == pytest.approx(per_step.mean())
    assert scores["time_avg_fraction_in_formation_85"] == pytest.approx(0.9)
    assert scores["time_avg_fraction_in_formation_100"] == pytest.approx(0.1)
    masks = phase_masks(times, (4.0, 14.0))
    assert masks["gathering"].tolist() == [True, True, False, False, False, False]
    assert masks["manoeuvre"].tolist() == [False, False, False, True, True, False]
    assert masks["holding"].tolist() == [False, False, True, False, False, True]
    assert sum(m.astype(int) for m in masks.values()).tolist() == [1] * 6
    data[3:, [_COL[k] for k in SCORE_KEYS]] = 0.0  # nothing in formation from 5 s on
    scores = EpisodeMetrics(data, manoeuvre=(4.0, 14.0)).formation_scores()
    assert scores["formation_score_gathering"] == pytest.approx(0.6)
    assert scores["formation_score_manoeuvre"] == 0.0
    assert scores["formation_score_holding"] == pytest.approx(0.3)  # 3 s (0.6) and 15 s (0)
    assert "formation_score_manoeuvre" not in EpisodeMetrics(data).formation_scores()  # no manoeuvre: no phase


def test_the_levels_manoeuvres_are_their_schedules():
    assert manoeuvre_window(load_config("level3_door").motion) == (4.0, 14.0)    # the door's squeeze
    assert manoeuvre_window(load_config("level4_tunnel").motion) == (2.0, 10.0)  # the tunnel's turn
    assert manoeuvre_window(load_config("level1_translating").motion) is None


def test_an_episode_summary_carries_the_score_and_its_parts():
    env = make("level3_door", duration=2.4)
    env.reset_arrays(seed=500)
    while env.agents:
        env.step_arrays(np.zeros((len(env.agents), 2)))
    summary = env.summary()
    parts = [summary[f"time_avg_{k}"] for k in SCORE_KEYS]
    assert summary["formation_score"] == pytest.approx(np.mean(parts))
    assert summary["time_avg_fraction_in_formation_90"] == pytest.approx(summary["time_avg_fraction_in_formation"])
    assert parts == sorted(parts, reverse=True)  # a wider spacing can only take robots out
    assert {"formation_score_gathering", "formation_score_holding"} <= set(summary)


def test_the_seed_splits_are_disjoint_and_the_tuning_tools_refuse_test_seeds():
    assert set(VALIDATION).isdisjoint(TEST)
    assert split_of(500) == "validation" and split_of(1019) == "test" and split_of(training_seeds(0)) == "training"
    assert split_seeds("test") == list(TEST) and split_seeds("validation", 3) == [500, 501, 502]
    with pytest.raises(UsageError, match="test split has seeds 1000–1019"):
        split_seeds("test", 21)
    # every slot of a training run resets from the training split, apart from every other run's
    for seed in (0, 4, 99):
        assert training_seeds(seed) >= TRAINING_BASE and training_seeds(seed) + 100_000 <= training_seeds(seed + 1)
    with pytest.raises(UsageError, match="tuning: seeds \\[1000\\] are not in the validation split"):
        check_split([500, 1000], ("validation",), "tuning")

    from baselines import tuning

    with pytest.raises(UsageError, match="not in the validation split"):
        tuning.validation_seeds(4, first=1000)
    with pytest.raises(UsageError, match="not in the validation split"):
        tuning.score_episodes(lambda: None, load_config("level0_static"), [1003])
    with pytest.raises(UsageError, match="not in the validation split"):
        tuning.validation_seeds(120)  # runs past 599


def test_a_training_run_resets_its_swarms_from_the_training_split(tmp_path):
    pytest.importorskip("stable_baselines3", reason="SB3 is in the 'rl' extra")
    import json

    from baselines.train import TrainConfig, train

    seen = []
    from baselines import sb3_vec_env

    original = sb3_vec_env.SwarmVecEnv.reset

    def spy(self):
        seen.extend(self._seeds[int(self.offsets[k])] for k in range(len(self.runners)))
        return original(self)

    sb3_vec_env.SwarmVecEnv.reset = spy
    try:
        cfg = TrainConfig.from_sources(None, scenario="level0_static", total_timesteps=400, seed=3,
                                       overrides={"num_swarms": 2, "hyperparams.n_steps": 10})
        train(cfg, tmp_path / "run", progress=False)
    finally:
        sb3_vec_env.SwarmVecEnv.reset = original
    assert seen and all(split_of(s) == "training" for s in seen), seen
    record = json.loads((tmp_path / "run" / "provenance.json").read_text())
    assert record["training_seeds"] == training_seeds(3) and "numpy" in record["packages"]


def test_rows_say_the_expert_labels_and_the_search_behind_them(tmp_path):
    from baselines.leaderboard import expert_labels, learner_tuning

    first = tmp_path / "level3_door_n100_imitation_half" / "seed0"
    first.mkdir(parents=True)
    (first / "train_config.yaml").write_text("algo: imitation\ntotal_timesteps: 2500000\n")
    second = {"algo": "ppo", "total_timesteps": 2_500_000, "init_from": str(first / "model.zip"),
              "tuning": {"trials": 30, "agent_steps_per_trial": 2_000_000}}
    assert expert_labels(second) == 2_500_000 and expert_labels({"algo": "ppo", "total_timesteps": 5}) is None
    assert learner_tuning(second) == {"trials": 30, "agent_steps_per_trial": 2_000_000}
    assert learner_tuning({"algo": "ppo"}) is None
    probed = {**second, "tuning": {**second["tuning"], "probed": ["lr_schedule"]}}
    assert learner_tuning(probed)["probed"] == ["lr_schedule"]


def test_the_search_cell_says_keys_probed_after_the_search():
    from baselines.tables import ranking_table

    def row(policy, tuning):
        cell = {"iqm": 0.5, "ci_low": 0.4, "ci_high": 0.6}
        return {"scenario": "level3_door", "policy": policy, "eval_num_robots": 100, "train_num_robots": 100,
                "split": "test", "agent_steps": 5_000_000, "expert_labels": None, "tuning": tuning,
                "formation_score": cell, "collisions_per_robot": {**cell, "iqm": 0.0}}

    searched = {"trials": 40, "agent_steps_per_trial": 2_000_000}
    lines = ranking_table([row("a", searched), row("b", {**searched, "probed": ["lr_schedule"]}),
                           row("c", None)], 100).splitlines()
    cells = {line.split(" | ")[0].strip("| "): line.split(" | ")[-3] for line in lines[2:]}
    assert cells == {"a": "40 trials", "b": "40 trials + probes", "c": "–"}


@pytest.mark.parametrize("family, level, size, old", [
    ("ppo", "level3_door", 100, "level3_door_n100_ppo"), ("ppo", "level4_tunnel", 100, "level4_tunnel_n100_ppo"),
    ("ppo", "level1_translating", 100, "level1_translating_n100_ppo"), ("ppo", "level3_door", 10, "level3_door_ppo"),
    ("ppo-set", "level3_door", 100, "level3_door_n100_set"),
    ("imitation_half", "level3_door", 100, "level3_door_n100_imitation_half"),
    ("imitation", "level4_tunnel", 100, "level4_tunnel_n100_imitation"),
    ("imitation+ppo", "level3_door", 100, "level3_door_n100_imitation_ppo"),
    ("imitation+ppo", "level3_door", "mixed", "level3_door_mixed_large_imitation_ppo"),
    ("ppo", "level3_door", "mixed", "level3_door_mixed_ppo")])
def test_a_family_file_composed_with_a_level_and_size_is_the_experiments_own_config(family, level, size, old):
    """configs/train/families/ × a level × N gives, key for key, the one-file-per-experiment config it replaces
    (its family name, and the first stage's folder, aside)."""
    pytest.importorskip("stable_baselines3", reason="TrainConfig lives with the trainer ('rl' extra)")
    from pathlib import Path

    from baselines.train import TrainConfig

    composed = TrainConfig.from_family(family, level, size, seed=3, runs=Path("runs/scale")).model_dump()
    recorded = TrainConfig.from_sources(Path(f"configs/train/{old}.yaml"), seed=3).model_dump()
    assert composed.pop("family") == family and recorded.pop("family") is None
    recorded["env"].setdefault("num_robots", load_config(level).num_robots)  # the level's own size, said
    if composed["init_from"]:
        assert composed.pop("init_from").endswith("_imitation_half/seed3/model.zip") and recorded.pop("init_from")
    assert composed == recorded


def test_the_score_without_the_one_r_threshold_is_the_mean_of_the_other_four():
    """leaderboard.score_80_95 by hand: the mean of the time averages at 0.80, 0.85, 0.90 and 0.95 r·s (the
    1.00 r·s one left out), None for an episode without them; a row carries it beside the score."""
    from baselines.leaderboard import PARTS, SCORE_80_95, score_80_95

    episode = {"time_avg_fraction_in_formation_80": 0.9, "time_avg_fraction_in_formation_85": 0.8,
               "time_avg_fraction_in_formation_90": 0.7, "time_avg_fraction_in_formation_95": 0.2,
               "time_avg_fraction_in_formation_100": 0.0}
    assert score_80_95(episode) == pytest.approx(0.65)
    assert score_80_95({"time_avg_fraction_in_formation_80": 0.9}) is None
    assert PARTS[-1] == SCORE_80_95  # the parts table's last column


def test_the_controller_tuned_at_the_levels_period_is_a_row_of_its_own(tmp_path, monkeypatch):
    """tuning.tune_reference(period="level") searches the controller's gains at the level's own period (the
    first trial the paper's gains) into the ``analytic@level`` entry; evaluate then adds the
    ``analytic-tuned@<ms>ms`` row, whose controller runs at that period with those gains, and the board
    finds the search behind it."""
    pytest.importorskip("optuna", reason="the searches use Optuna ('rl' extra)")
    from baselines import evaluate, tuned, tuning
    from baselines.leaderboard import reference_tuning
    from baselines.policies import make_policy

    monkeypatch.setattr(tuned, "configs_dir", lambda: tmp_path)
    entry = tuning.tune_reference("analytic", "level1_translating", 4, trials=2, episodes=1,
                                  storage=f"sqlite:///{tmp_path}/study.db", period="level", write=False)
    task = load_config("level1_translating", num_robots=4)
    assert entry["tuning"]["trials"] == 2 and entry["tuning"]["control_dt"] == task.control_dt
    assert set(entry["controller"]) == {"K_s", "k_p", "gamma", "alpha", "L"}
    with pytest.raises(UsageError, match="--kind analytic --period level"):
        tuned.read_tuned("level1_translating", 4, tuned.LEVEL_PERIOD)
    tuned.write_tuned("level1_translating", 4, tuned.LEVEL_PERIOD, entry)
    rows = {name: (spec, cfg) for name, spec, cfg in evaluate.entries(task, [], [])}
    ms = f"{task.control_dt * 1000:g}"
    spec, cfg = rows[f"analytic-tuned@{ms}ms"]
    assert spec == "analytic-tuned@level" and cfg.control_dt == task.control_dt and "analytic-tuned" not in rows
    env = make(config=cfg)
    env.reset_arrays(seed=500)
    policy = make_policy(spec)
    policy.reset(env)
    assert policy.gains.K_s == pytest.approx(entry["controller"]["K_s"]) and policy.dt == task.control_dt
    env.close()
    assert reference_tuning({"policy": f"analytic-tuned@{ms}ms", "scenario": "level1_translating",
                             "num_robots": 4})["trials"] == 2
    with pytest.raises(Exception, match="--period"):
        tuning.tune_reference("analytic-velocity", "level1_translating", 4, 1, 1, period="level", write=False)


def test_every_family_file_composes_into_a_valid_config_at_each_of_its_sizes_and_levels():
    """A family file with a key the trainer refuses fails here, not at the start of a long run."""
    pytest.importorskip("stable_baselines3", reason="TrainConfig lives with the trainer ('rl' extra)")
    from pathlib import Path

    from baselines.families import family_file, list_families
    from baselines.train import TrainConfig

    assert {"ppo", "ppo-tuned", "ppo-anneal", "imitation+ppo"} <= set(list_families())
    for family in list_families():
        data = family_file(family)
        for size in data.get("sizes") or {}:
            for level in [*(data.get("levels") or {}), "level3_door"]:
                cfg = TrainConfig.from_family(family, level, size, seed=1, runs=Path("runs/scale"))
                assert cfg.family == family and cfg.scenario == level
