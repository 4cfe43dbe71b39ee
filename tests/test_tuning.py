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
