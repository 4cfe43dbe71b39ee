"""The searches' studies: a resumed study draws new configurations, and a trial whose process died is failed."""

from __future__ import annotations

import time

import pytest

optuna = pytest.importorskip("optuna", reason="the searches use Optuna ('rl' extra)")

from baselines import tuning  # noqa: E402


def _draw(trial) -> float:
    return trial.suggest_float("x", 0.0, 1.0)


def test_a_resumed_study_does_not_draw_its_first_trials_again(tmp_path):
    """Seeded as at its start, a restarted search's random phase would replay trial 0's configuration."""
    url = f"sqlite:///{tmp_path}/study.db"
    study = tuning._study("s", url, seed=0)
    study.optimize(_draw, n_trials=2)
    resumed = tuning._study("s", url, seed=0)
    resumed.optimize(_draw, n_trials=2)
    xs = [t.params["x"] for t in resumed.trials]
    assert len(xs) == 4 and len(set(xs)) == 4
    fresh = tuning._study("t", f"sqlite:///{tmp_path}/fresh.db", seed=0)  # a new study: the seed as given
    fresh.optimize(_draw, n_trials=1)
    assert fresh.trials[0].params["x"] == xs[0]


@pytest.mark.filterwarnings("ignore:Heartbeat of storage")  # the dead trial is made with ask(), not optimize()
def test_a_trial_whose_process_died_is_failed_when_the_study_resumes(tmp_path, monkeypatch):
    monkeypatch.setattr(tuning, "HEARTBEAT_S", 1)
    monkeypatch.setattr(tuning, "STALE_AFTER_S", 1)
    url = f"sqlite:///{tmp_path}/study.db"
    study = tuning._study("s", url, seed=0)
    dead = study.ask()  # a trial started, its heartbeat recorded, then its process gone
    study._storage.record_heartbeat(dead._trial_id)
    time.sleep(2.5)
    resumed = tuning._study("s", url, seed=0)
    resumed.optimize(_draw, n_trials=1)
    states = [t.state for t in resumed.trials]
    assert states == [optuna.trial.TrialState.FAIL, optuna.trial.TrialState.COMPLETE]


def test_the_two_stage_search_trains_dagger_then_ppo_from_its_model(tmp_path, monkeypatch):
    """imitation + PPO's search: each trial trains the DAgger stage with the sampled ``first`` keys for half the
    budget, then PPO from that model with the rest, and is scored on validation seeds; the best trial's two
    configs are written (best_first.yaml, best.yaml), both the network the first stage learnt."""
    import baselines.evaluate
    import baselines.train

    trained, scored = [], []

    def fake_train(cfg, out, **_):
        trained.append((cfg, out))
        out.mkdir(parents=True, exist_ok=True)
        (out / "model.zip").write_bytes(b"")

    def fake_evaluate(models, *_, seed, **__):
        scored.append((models, seed))
        return [{"formation_score": 0.5, "collisions_per_robot": 0.0, "time_avg_fraction_in_formation": 0.5}]

    monkeypatch.setattr(baselines.train, "train", fake_train)
    monkeypatch.setattr(baselines.evaluate, "evaluate", fake_evaluate)
    entry = tuning.tune_learner("imitation+ppo", "level3_door", trials=2, trial_steps=2_000_000, episodes=1,
                                out=tmp_path / "runs", storage=f"sqlite:///{tmp_path}/db/s.db")
    assert [cfg.algo for cfg, _ in trained] == ["imitation", "ppo"] * 2
    for (one, first_out), (two, out) in zip(trained[::2], trained[1::2], strict=True):
        assert first_out == out / "first" and two.init_from == str(out / "first" / "model.zip")
        assert one.total_timesteps == two.total_timesteps == 1_000_000 and one.seed == two.seed >= 100
        assert one.policy_net == two.policy_net and one.family == "imitation_half" and two.family == "imitation+ppo"
        assert one.env["num_robots"] == two.env["num_robots"] == 100
        assert not (out / "model.zip").exists() and not (first_out / "model.zip").exists()  # models not kept
    assert [seed for _, seed in scored] == [500, 500]  # validation seeds only
    folder = tmp_path / "runs" / "imitation+ppo_level3_door_n100_2000k"
    assert entry["files"] == [str(folder / "best_first.yaml"), str(folder / "best.yaml")]
    first, second = (baselines.train.TrainConfig.from_sources(folder / f) for f in ("best_first.yaml", "best.yaml"))
    assert first.algo == "imitation" and second.algo == "ppo" and second.init_from is None
    assert entry["tuning"]["trials"] == 2 and entry["tuning"]["agent_steps_per_trial"] == 2_000_000


def test_a_family_the_searches_do_not_know_is_refused_by_name(tmp_path):
    from swarm_region_env.errors import SwarmRegionError

    with pytest.raises(SwarmRegionError, match="family: 'nope' is not one of"):
        tuning.tune_learner("nope", "level3_door", 1, 1000, 1, tmp_path)


def test_processes_sharing_a_study_stop_at_its_trial_count(tmp_path):
    """A second process completes two trials while the first runs its first: the first stops at the study's
    count (3), not after the three it set out to run when it started."""
    url = f"sqlite:///{tmp_path}/study.db"
    study = tuning._study("s", url, seed=0)
    calls = []

    def objective(trial):
        if not calls:
            tuning._study("s", url, seed=1).optimize(_draw, n_trials=2)  # the other process, meanwhile
        calls.append(trial.number)
        return _draw(trial)

    tuning._optimize(study, objective, 3)
    assert len(calls) == 1 and tuning._finished(study) == 3
    tuning._optimize(study, objective, 3)  # the count met: nothing more
    assert len(calls) == 1
