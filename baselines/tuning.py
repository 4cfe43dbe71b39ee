"""Searches on the validation split: the references' gains and every learned family's hyperparameters.

    python -m baselines.tuning reference --kind analytic --level level3_door --num-robots 100 --trials 60
    python -m baselines.tuning learner --family ppo --level level3_door --num-robots 100 --trials 30 \\
        --trial-steps 2000000 --out runs/tune

Each search is an Optuna study (TPE, seeded) kept in SQLite (``--storage``, default
``sqlite:///runs/tune/<study>.db``; an RDB URL shares one study between machines, and a study resumes
where it stopped). A trial is scored by the mean ``formation_score`` over the first ``--episodes`` seeds of
the validation split (:mod:`baselines.splits`); no test seed is read (:func:`baselines.splits.check_split`).

- ``reference``: the paper's controller (K_s, k_p, γ, α, the adaptation gain L) at its 2 ms period (or, with
  ``--period level``, at the level's own period, the learners'), or the velocity field's gain κ; the first
  trial is the paper's own (κ = 5). The best trial is written to ``configs/tuned/<level>_n<N>.yaml``
  (:mod:`baselines.tuned`), which the ``analytic-tuned``, ``analytic-tuned@<ms>ms`` and
  ``analytic-velocity-tuned`` rows read.
- ``learner``: a family's config (configs/train/families/, at N = 100) with the sampled keys
  (:data:`SPACES`, by the family's algorithm) set, trained for
  ``--trial-steps`` agent-steps (training seed = the trial number + 100, apart from the record runs' 0–9)
  and evaluated on the validation seeds. Every family has the same trial count and budget per trial when
  run with the same flags; the best configuration is written to ``<out>/<study>/best.yaml``, a training
  YAML to run at full budget. A family that starts from another's run (``first:``, imitation + PPO) is
  searched over both stages at once (:data:`TWO_STAGE_SPACES`): half of each trial's agent-steps train the
  first stage, the other half the second from its model, and its first stage is written to ``best_first.yaml``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from baselines.splits import VALIDATION, check_split
from swarm_region_env.config import SwarmConfig, load_config
from swarm_region_env.errors import NonFiniteStateError, SwarmRegionError

LEARNER_SEED_BASE = 100  # a trial's training seed: LEARNER_SEED_BASE + trial number


def controller_space(trial) -> dict[str, Any]:
    """The paper controller's gains (eq. 16–17), each log-uniform over two to three decades around the paper's."""
    L = trial.suggest_float("L", 1e-3, 1.0, log=True)
    return {"K_s": trial.suggest_float("K_s", 0.3, 100.0, log=True),
            "k_p": trial.suggest_float("k_p", 10.0, 1000.0, log=True),
            "gamma": trial.suggest_float("gamma", 1.0, 200.0, log=True),
            "alpha": trial.suggest_float("alpha", 0.5, 50.0, log=True),
            "L": [L, L]}


PAPER_CONTROLLER = {"K_s": 1.0, "k_p": 100.0, "gamma": 15.0, "alpha": 5.0, "L": 0.05}


def velocity_space(trial) -> dict[str, Any]:
    """The velocity field's gain κ (flow + κ(ẋ_r − flow))."""
    return {"gain": trial.suggest_float("gain", 0.5, 30.0, log=True)}


def ppo_space(trial) -> dict[str, Any]:
    """PPO's keys (TrainConfig overrides): the initial action std, learning rate, rollout length, swarms per
    batch, training window, network width, entropy coefficient, epochs, minibatches, GAE λ and clip range."""
    n_steps = trial.suggest_categorical("n_steps", [16, 32, 64, 128])
    swarms = trial.suggest_categorical("num_swarms", [2, 4, 8, 16])
    minibatches = trial.suggest_categorical("minibatches", [4, 8, 16])
    window = trial.suggest_categorical("window", [2.0, 4.0, 8.0, 16.0])
    width = trial.suggest_categorical("width", [64, 128, 256])
    return {
        "num_swarms": swarms,
        "policy_net": [width, width],
        "train_env": {"duration": window},
        "hyperparams": {
            **_ppo_hyperparams(trial, "", (3e-5, 1e-3), n_steps, swarms, minibatches),
            "policy_kwargs": {"log_std_init": trial.suggest_float("log_std_init", -2.5, 0.0)},
        },
    }


def _ppo_hyperparams(trial, prefix: str, learning_rates: tuple[float, float], n_steps: int, swarms: int,
                     minibatches: int) -> dict[str, Any]:
    """PPO's optimiser keys, sampled under ``prefix`` + their names (one minibatch is a ``minibatches``-th of
    a rollout of ``swarms`` swarms of 100 robots)."""
    return {
        "learning_rate": trial.suggest_float(f"{prefix}learning_rate", *learning_rates, log=True),
        "n_steps": n_steps,
        "batch_size": n_steps * swarms * 100 // minibatches,
        "n_epochs": trial.suggest_categorical(f"{prefix}n_epochs", [3, 5, 10]),
        "ent_coef": trial.suggest_float(f"{prefix}ent_coef", 1e-6, 1e-2, log=True),
        "gae_lambda": trial.suggest_categorical(f"{prefix}gae_lambda", [0.9, 0.95, 0.98]),
        "clip_range": trial.suggest_categorical(f"{prefix}clip_range", [0.1, 0.2, 0.3]),
    }


def imitation_space(trial) -> dict[str, Any]:
    """DAgger's keys: its learning rate, rounds, β (the expert's share at the first round), epochs per round,
    network width, swarms per batch and training window."""
    width = trial.suggest_categorical("width", [64, 128, 256])
    return {
        "num_swarms": trial.suggest_categorical("num_swarms", [2, 4, 8, 16]),
        "policy_net": [width, width],
        "train_env": {"duration": trial.suggest_categorical("window", [2.0, 4.0, 8.0, 16.0])},
        "imitation": {"learning_rate": trial.suggest_float("learning_rate", 1e-4, 3e-3, log=True),
                      "rounds": trial.suggest_categorical("rounds", [5, 10, 20]),
                      "beta": trial.suggest_float("beta", 0.0, 1.0),
                      "epochs": trial.suggest_categorical("epochs", [1, 2, 4])},
    }


def sac_space(trial) -> dict[str, Any]:
    """SAC's keys: learning rate, batch, buffer, τ, update ratio, network width, swarms per batch, window and
    the initial entropy coefficient."""
    width = trial.suggest_categorical("width", [64, 128, 256])
    return {
        "num_swarms": trial.suggest_categorical("num_swarms", [1, 2, 4, 8]),
        "policy_net": [width, width],
        "train_env": {"duration": trial.suggest_categorical("window", [2.0, 4.0, 8.0, 16.0])},
        "hyperparams": {
            "learning_rate": trial.suggest_float("learning_rate", 3e-5, 1e-3, log=True),
            "batch_size": trial.suggest_categorical("batch_size", [256, 1024, 4096]),
            "buffer_size": trial.suggest_categorical("buffer_size", [200_000, 1_000_000]),
            "tau": trial.suggest_categorical("tau", [0.005, 0.02]),
            "gradient_steps": trial.suggest_categorical("gradient_steps", [1, 4, 16]),
            "ent_coef": f"auto_{trial.suggest_float('ent_coef_init', 0.01, 1.0, log=True):.4g}",
        },
    }


def imitation_ppo_space(trial) -> dict[str, Any]:
    """imitation + PPO's two stages: DAgger's keys (:func:`imitation_space`) under ``first``, then PPO's from
    that model: its learning rate, the cloned policy's action std, rollout length, swarms per batch, training
    window, epochs, minibatches, entropy coefficient, GAE λ and clip range (the network is the first stage's)."""
    first = imitation_space(trial)
    n_steps = trial.suggest_categorical("ppo_n_steps", [16, 32, 64, 128])
    swarms = trial.suggest_categorical("ppo_num_swarms", [2, 4, 8, 16])
    minibatches = trial.suggest_categorical("ppo_minibatches", [4, 8, 16])
    return {
        "first": first,
        "num_swarms": swarms,
        "policy_net": first["policy_net"],
        "train_env": {"duration": trial.suggest_categorical("ppo_window", [2.0, 4.0, 8.0, 16.0])},
        "init_log_std": trial.suggest_float("ppo_log_std", -3.0, -0.5),
        "hyperparams": _ppo_hyperparams(trial, "ppo_", (1e-5, 3e-4), n_steps, swarms, minibatches),
    }


SPACES = {"ppo": ppo_space, "imitation": imitation_space, "sac": sac_space}  # by the family's algo
TWO_STAGE_SPACES = {("imitation", "ppo"): imitation_ppo_space}  # by the first stage's algo and the second's


def search_space(family: str):
    """The search space of ``family``: by its algorithm, or by both stages' for a family with ``first:``."""
    from baselines.families import family_file

    data = family_file(family)
    algo = data.get("algo", "ppo")
    if data.get("first") is not None:
        pair = (family_file(data["first"]).get("algo", "ppo"), algo)
        if pair not in TWO_STAGE_SPACES:
            raise SwarmRegionError(f"--family: {family!r} trains {pair[1]!r} from a {pair[0]!r} run; the two-stage "
                                   f"searches know {', '.join(f'{a} then {b}' for a, b in TWO_STAGE_SPACES)}")
        return TWO_STAGE_SPACES[pair]
    if algo not in SPACES:
        raise SwarmRegionError(f"--family: {family!r} trains with {algo!r}; the searches know {', '.join(SPACES)}")
    return SPACES[algo]


def validation_seeds(episodes: int, first: int = VALIDATION.start) -> list[int]:
    """``episodes`` validation seeds from ``first``; anything outside the validation split is refused."""
    seeds = list(range(first, first + episodes))
    check_split(seeds, ("validation",), "tuning")
    return seeds


def score_episodes(policy_factory, config: SwarmConfig, seeds: list[int]) -> tuple[float, list[dict[str, Any]]]:
    """Mean ``formation_score`` of a policy over ``seeds`` (validation only) and the episodes' summaries."""
    from baselines.rollout import run_episode
    from swarm_region_env import SwarmRegionEnv

    check_split(seeds, ("validation",), "tuning")
    rows = []
    for seed in seeds:
        env = SwarmRegionEnv(None, config=config)
        rows.append(run_episode(env, policy_factory(), seed=seed).summary)
        env.close()
    return float(np.mean([r["formation_score"] for r in rows])), rows


HEARTBEAT_S = 60  # a running trial's heartbeat; one silent for STALE_AFTER_S is failed when the study resumes
STALE_AFTER_S = 600


def _study(name: str, storage: str | None, seed: int):
    """The study ``name`` in ``storage``, created or resumed.

    A resumed study's sampler is seeded with ``seed`` plus the trials the study holds: seeded as at the start,
    a restarted process would draw the first random trials' configurations again. Trials keep a heartbeat, so
    one whose process died (a machine restarted) is marked failed on resume instead of staying "running".
    """
    import optuna

    if storage is None:
        storage = f"sqlite:///runs/tune/{name}.db"
    if storage.startswith("sqlite:///"):  # SQLite makes the file, not its folder
        Path(storage.removeprefix("sqlite:///")).parent.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():  # the heartbeat is "experimental" in Optuna 5; it is what fails dead trials
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        rdb = optuna.storages.RDBStorage(storage, heartbeat_interval=HEARTBEAT_S, grace_period=STALE_AFTER_S)
    held = 0
    if name in optuna.get_all_study_names(rdb):
        held = len(optuna.load_study(study_name=name, storage=rdb).trials)
    sampler = optuna.samplers.TPESampler(seed=seed + held, n_startup_trials=10)
    return optuna.create_study(study_name=name, storage=rdb, direction="maximize", sampler=sampler,
                               load_if_exists=True)


def _finished(study) -> int:
    import optuna

    return sum(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials)


def _optimize(study, objective, trials: int) -> None:
    """Run trials until ``study`` holds ``trials`` complete ones, counting those of every process on it: the
    same study through one storage URL in several processes or machines stops at the count (each process
    ends after the trial in which it is met, so the study may end a trial or so past it per process)."""
    from optuna.study import MaxTrialsCallback

    remaining = trials - _finished(study)
    if remaining > 0:
        study.optimize(objective, n_trials=remaining, callbacks=[MaxTrialsCallback(trials)])


def tune_reference(kind: str, level: str, num_robots: int, trials: int, episodes: int, storage: str | None = None,
                   seed: int = 0, write: bool = True, period: str = "paper") -> dict[str, Any]:
    """Tune the ``analytic`` controller's gains (at the paper's 2 ms, or at the level's own period with
    ``period="level"``) or the ``analytic-velocity`` gain κ on validation seeds; write the best to the level's
    tuned file (with the default's score on the same seeds); return its entry."""
    from baselines.analytic import AnalyticController, ReferenceVelocityPolicy
    from baselines.evaluate import PAPER_PERIOD, analytic_config
    from baselines.tuned import LEVEL_PERIOD, write_tuned

    if period not in ("paper", "level") or (period == "level" and kind != "analytic"):
        raise SwarmRegionError(f"--period: expected paper, or level with --kind analytic; got {period!r} with "
                               f"--kind {kind}")
    seeds = validation_seeds(episodes)
    task = load_config(level, num_robots=num_robots)
    entry_name = LEVEL_PERIOD if period == "level" else kind
    name = f"{entry_name}_{level}_n{num_robots}"
    study = _study(name, storage, seed)
    if kind == "analytic":
        paper = analytic_config(task, PAPER_PERIOD if period == "paper" else None)

        def configured(params: dict[str, Any]) -> SwarmConfig:
            data = paper.model_dump()
            data["controller"] = {**data["controller"], **params}
            return load_config(None, config=data)

        def objective(trial) -> float:
            print(f"{name} trial {trial.number}: {len(seeds)} validation episodes", flush=True)
            try:
                score, rows = score_episodes(AnalyticController, configured(controller_space(trial)), seeds)
            except NonFiniteStateError:  # gains the 2 ms step cannot integrate: the worst score, said so
                trial.set_user_attr("diverged", True)
                return 0.0
            trial.set_user_attr("collisions_per_robot", float(np.mean([r["collisions_per_robot"] for r in rows])))
            return score

        if not study.trials:
            study.enqueue_trial(PAPER_CONTROLLER)
    elif kind == "analytic-velocity":
        def objective(trial) -> float:
            print(f"{name} trial {trial.number}: {len(seeds)} validation episodes", flush=True)
            gain = velocity_space(trial)["gain"]
            score, rows = score_episodes(lambda: ReferenceVelocityPolicy(gain), task, seeds)
            trial.set_user_attr("collisions_per_robot", float(np.mean([r["collisions_per_robot"] for r in rows])))
            return score

        if not study.trials:
            study.enqueue_trial({"gain": 5.0})
    else:
        raise SwarmRegionError(f"--kind: expected analytic or analytic-velocity, got {kind!r}")
    _optimize(study, objective, trials)
    best = study.best_trial
    default = study.trials[0]
    tuning = {"trials": _finished(study), "seeds": [seeds[0], seeds[-1]], "episodes": len(seeds),
              "score": round(best.value, 6), "default_score": round(default.value, 6),
              "collisions_per_robot": best.user_attrs.get("collisions_per_robot"),
              "study": name, "sampler": "optuna TPE, seed " + str(seed)}
    if kind == "analytic":
        p = best.params
        entry = {"controller": {k: float(p[k]) for k in ("K_s", "k_p", "gamma", "alpha")} | {"L": [p["L"], p["L"]]},
                 "tuning": tuning}
    else:
        entry = {"gain": float(best.params["gain"]), "tuning": tuning}
    if period == "level":
        tuning["control_dt"] = float(task.control_dt)
    if write:
        print(f"wrote {write_tuned(level, num_robots, entry_name, entry)}")
    return entry


def _trial_config(data: dict[str, Any], params: dict[str, Any], level: str, steps: int, seed: int):
    """A composed family config ``data`` with the sampled ``params`` merged, as a TrainConfig of ``steps``
    agent-steps (a sampled window starts anywhere in the level's episode it fits in)."""
    from baselines.train import TrainConfig
    from swarm_region_env.config import deep_merge

    data = deep_merge(data, params)
    duration = (params.get("train_env") or {}).get("duration")
    if duration is not None:
        length = load_config(level).duration
        duration = min(float(duration), length)
        data["train_env"].update(duration=duration, start_time=[0.0, length - duration])
    data.update(total_timesteps=int(steps), seed=int(seed), checkpoint_every=10 ** 12)
    return TrainConfig.model_validate(data)


def learner_stages(family: str, level: str, params: dict[str, Any], trial_steps: int, seed: int) -> list:
    """One trial's training configs, in order: one for a one-stage family; for a family that starts from
    another's run (``first:``), that family's config with ``params["first"]`` merged, then this family's with
    the rest, at half of ``trial_steps`` each (as imitation + PPO splits its budget). The trial sets the second
    stage's ``init_from`` to the first stage's model."""
    from baselines.families import compose

    data, first = compose(family, level, 100, seed)
    if first is None:
        return [_trial_config(data, params, level, trial_steps, seed)]
    head, _ = compose(first, level, 100, seed)
    rest = {k: v for k, v in params.items() if k != "first"}
    half = trial_steps // 2
    return [_trial_config(head, params.get("first") or {}, level, half, seed),
            _trial_config(data, rest, level, trial_steps - half, seed)]


def tune_learner(family: str, level: str, trials: int, trial_steps: int, episodes: int, out: Path,
                 storage: str | None = None, seed: int = 0) -> dict[str, Any]:
    """Search a learned family's hyperparameters: each trial trains ``trial_steps`` agent-steps and is scored on
    validation seeds; writes ``out/<study>/best.yaml`` (a training config; a two-stage family's first stage in
    ``best_first.yaml``) and ``trials.json``."""
    import yaml

    from baselines.evaluate import evaluate
    from baselines.train import train

    space = search_space(family)
    seeds = validation_seeds(episodes)
    name = f"{family}_{level}_n100_{trial_steps // 1000}k"
    study = _study(name, storage, seed)
    folder = out / name

    def objective(trial) -> float:
        stages = learner_stages(family, level, space(trial), trial_steps, LEARNER_SEED_BASE + trial.number)
        run = folder / f"trial{trial.number:03d}"
        start = time.perf_counter()
        for k, cfg in enumerate(stages):  # a first stage trains into run/first/, the last into run/
            if k:
                cfg = cfg.model_copy(update={"init_from": str(run / "first" / "model.zip")})
            train(cfg, run if k == len(stages) - 1 else run / "first", progress=False,
                  report=f"{name} trial {trial.number}")
        trial.set_user_attr("train_s", round(time.perf_counter() - start, 1))
        rows = evaluate([str(run / "model.zip")], [], None, len(seeds), run / "eval", seed=seeds[0], analytic=False)
        score = float(np.mean([r["formation_score"] for r in rows]))
        trial.set_user_attr("collisions_per_robot", float(np.mean([r["collisions_per_robot"] for r in rows])))
        trial.set_user_attr("time_avg_fraction_in_formation",
                            float(np.mean([r["time_avg_fraction_in_formation"] for r in rows])))
        for model in (run / "model.zip", run / "first" / "model.zip"):  # a trial's models are not kept
            model.unlink(missing_ok=True)
        return score if math.isfinite(score) else 0.0

    _optimize(study, objective, trials)
    best = study.best_trial
    tuning = {"trials": _finished(study), "agent_steps_per_trial": trial_steps, "validation_seeds":
              [seeds[0], seeds[-1]], "score": round(best.value, 6), "trial": best.number, "study": name}
    folder.mkdir(parents=True, exist_ok=True)
    stages = learner_stages(family, level, space(best), trial_steps, 0)
    files = ["best_first.yaml", "best.yaml"][-len(stages):]  # a first stage's config, then the family's own
    for cfg, file in zip(stages, files, strict=True):
        data = cfg.model_dump(exclude_none=True)
        for key in ("seed", "checkpoint_every", "init_from"):
            data.pop(key, None)
        data["tuning"] = tuning
        then = "; it starts from best_first.yaml's run of the same seed (init_from)" if len(stages) > 1 and \
            file == "best.yaml" else ""
        (folder / file).write_text(f"# the best of {family}'s search on {level} (python -m baselines.tuning "
                                   f"learner){then}; set total_timesteps for the record runs\n"
                                   + yaml.safe_dump(data, sort_keys=False))
    (folder / "trials.json").write_text(json.dumps(
        [{"number": t.number, "value": t.value, "params": t.params, **t.user_attrs} for t in study.trials
         if t.value is not None], indent=1))
    return {"best": data, "tuning": tuning, "files": [str(folder / f) for f in files]}


def main(argv: list[str] | None = None, prog: str | None = None) -> int:
    p = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="what", required=True)
    r = sub.add_parser("reference", help="the analytic controller's gains or the velocity field's κ")
    r.add_argument("--kind", choices=("analytic", "analytic-velocity"), default="analytic")
    r.add_argument("--no-write", action="store_true", help="do not write configs/tuned/")
    r.add_argument("--period", choices=("paper", "level"), default="paper",
                   help="the controller's period: the paper's 2 ms (default) or the level's own (the learners')")
    lr = sub.add_parser("learner", help="a learned family's hyperparameters")
    lr.add_argument("--family", default="ppo", help="a family of configs/train/families/ (default ppo)")
    lr.add_argument("--trial-steps", type=int, default=2_000_000, help="agent-steps per trial (default 2 M)")
    lr.add_argument("--out", type=Path, default=Path("runs/tune"))
    for q in (r, lr):
        q.add_argument("--level", default="level3_door")
        q.add_argument("--trials", type=int, default=40)
        q.add_argument("--episodes", type=int, default=8, help="validation episodes per trial (seeds 500…)")
        q.add_argument("--storage", default=None, help="an Optuna storage URL (default sqlite:///runs/tune/<study>.db)")
        q.add_argument("--seed", type=int, default=0, help="the sampler's seed")
    r.add_argument("--num-robots", type=int, default=100)
    args = p.parse_args(argv)
    try:
        if args.what == "reference":
            entry = tune_reference(args.kind, args.level, args.num_robots, args.trials, args.episodes, args.storage,
                                   args.seed, write=not args.no_write, period=args.period)
        else:
            entry = tune_learner(args.family, args.level, args.trials, args.trial_steps, args.episodes, args.out,
                                 args.storage, args.seed)
    except SwarmRegionError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(json.dumps(entry, indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
