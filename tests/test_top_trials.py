"""scripts/top_trials.py: a search's trial is rebuilt exactly from its stored parameters, and the rung takes the
best trials but the skipped ones."""

from types import SimpleNamespace

import pytest

from tests.scripts import load_script

optuna = pytest.importorskip("optuna")


def _script():
    return load_script("top_trials")


@pytest.mark.parametrize("family", ["ppo", "imitation+ppo"])
def test_a_trial_is_rebuilt_from_its_parameters_at_the_long_budget(family):
    from baselines.tuning import learner_stages, search_space

    top = _script()
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=3))
    trial = study.ask()
    searched = learner_stages(family, "level3_door", search_space(family)(trial), 2_000_000, 7)
    rebuilt = top.stages(family, "level3_door", trial.params, 2_000_000, 7)
    assert len(rebuilt) == len(searched)
    for a, b in zip(searched, rebuilt, strict=True):
        a, b = a.model_dump(), b.model_dump()
        a.pop("checkpoint_every")
        b.pop("checkpoint_every")
        assert a == b
    assert rebuilt[-1].checkpoint_every == 1_000_000
    long = top.stages(family, "level3_door", trial.params, 5_000_000, 0)
    assert sum(c.total_timesteps for c in long) == 5_000_000 and all(c.seed == 0 for c in long)


def test_the_rung_takes_the_best_trials_but_the_skipped_and_refuses_an_unknown_one():
    top = _script()
    trials = [SimpleNamespace(number=n, value=v) for n, v in [(23, 0.54), (9, 0.53), (4, 0.52), (30, 0.50)]]
    assert [t.number for t in top.chosen(trials, 3, [23])] == [9, 4]
    assert [t.number for t in top.chosen(trials, 2, [])] == [23, 9]
    with pytest.raises(SystemExit, match="--skip: no completed trial numbered \\[5\\]"):
        top.chosen(trials, 2, [5])


def test_the_table_puts_each_checkpoint_beside_the_search_score():
    top = _script()
    trial = SimpleNamespace(number=9, value=0.53, params={"log_std_init": 0.0, "learning_rate": 4e-5, "window": 2.0})
    curve = [{"agent_steps": 1_000_000, "formation_score": 0.2, "collisions_per_robot": 9.0},
             {"agent_steps": 2_000_000, "formation_score": 0.45, "collisions_per_robot": 0.25}]
    other = SimpleNamespace(number=4, value=0.52, params={})
    longer = [*curve, {"agent_steps": 2_019_200, "formation_score": 0.4, "collisions_per_robot": 0.5}]
    text = top.table([(trial, curve), (other, longer)])
    assert "| search score | 1 M | 2 M | end |" in text  # a run's last checkpoint is its end, the others by million
    assert "| 9 | 1.00 | 4.0e-05 | 2 s | – | – | – | – | 0.530 | 0.200 (9.00) | – | 0.450 (0.25) |" in text
    assert text.splitlines()[-1].endswith("| 0.520 | 0.200 (9.00) | 0.450 (0.25) | 0.400 (0.50) |")


def test_a_skip_that_leaves_no_trial_is_refused_before_anything_trains(tmp_path, capsys):
    top = _script()
    db = tmp_path / "study.db"
    study = optuna.create_study(study_name="s", storage=f"sqlite:///{db}", direction="maximize")
    study.add_trial(optuna.trial.create_trial(params={"x": 1.0}, distributions={
        "x": optuna.distributions.FloatDistribution(0, 2)}, value=0.5))
    with pytest.raises(SystemExit):
        top.main([str(db), "--family", "ppo", "--top", "1", "--skip", "0", "--out", str(tmp_path / "out")])
    assert "--top counts the skipped ones" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
