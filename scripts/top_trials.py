"""A search's best trials trained again at the full budget, every checkpoint scored on validation seeds.

    python scripts/top_trials.py docs/leaderboard/review/tuning/ppo_level3_door_n100_2000k.db --family ppo \\
        --level level3_door --top 4 --skip 23 --agent-steps 5000000 --episodes 8 --out runs/top_trials

A search's trial trains a short budget (2 M agent-steps here), so the search ranks configurations by where
they stand at that budget: one that peaks early ranks above one still climbing, and the record runs then
train the winner for longer. This is the search's second rung (as in successive halving): its ``--top``
completed trials by validation score (``--skip``: trials whose long run is elsewhere, such as the shipped
family's), each trained again for ``--agent-steps`` at training seed ``--seed`` (0: the record runs' first)
with a checkpoint every million, each checkpoint scored on the first ``--episodes`` validation seeds.
Writes ``OUT/<study>/trial<NNN>/`` (the run, with ``curve_validation.json``) and ``OUT/<study>/top_trials.md``
(the search's score beside every checkpoint's). Every choice made from it is made on validation seeds. A run
or an evaluation already in place is kept, so an interrupted batch resumes.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path[:0] = [str(Path(__file__).resolve().parents[1]), str(Path(__file__).resolve().parent)]

from curve_runs import checkpoint_curve  # noqa: E402  (beside this script)

# the search's keys a table row shows, with their short names
SHOWN = (("log_std_init", "std", lambda v: f"{math.exp(v):.2f}"), ("learning_rate", "lr", "{:.1e}".format),
         ("window", "window", "{:g} s".format), ("n_steps", "n_steps", str), ("num_swarms", "swarms", str),
         ("width", "width", str), ("n_epochs", "epochs", str))


def load_trials(storage: str, study_name: str | None) -> tuple[str, list]:
    """The study's name and its completed trials, best first."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    names = [s.study_name for s in optuna.get_all_study_summaries(storage)]
    if study_name is None:
        if len(names) != 1:
            raise SystemExit(f"--study: the storage holds {len(names)} studies {names}; name one")
        study_name = names[0]
    elif study_name not in names:
        raise SystemExit(f"--study: {study_name!r} is not in the storage; it holds {names}")
    study = optuna.load_study(study_name=study_name, storage=storage)
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE and t.value is not None]
    return study_name, sorted(done, key=lambda t: (-t.value, t.number))


def chosen(trials: list, top: int, skip: list[int]) -> list:
    """The first ``top`` of ``trials`` (best first), leaving out those numbered in ``skip``."""
    known = {t.number for t in trials}
    unknown = sorted(set(skip) - known)
    if unknown:
        raise SystemExit(f"--skip: no completed trial numbered {unknown}; completed: {sorted(known)}")
    return [t for t in trials[:top] if t.number not in set(skip)]


def stages(family: str, level: str, params: dict, steps: int, seed: int) -> list:
    """The trial's training configs at ``steps`` agent-steps with a checkpoint every million in the last stage
    (the search's own configs, :func:`baselines.tuning.learner_stages`)."""
    import optuna

    from baselines.tuning import learner_stages, search_space

    configs = learner_stages(family, level, search_space(family)(optuna.trial.FixedTrial(params)), steps, seed)
    return [*configs[:-1], configs[-1].model_copy(update={"checkpoint_every": 1_000_000})]


def train_trial(family: str, level: str, trial, steps: int, seed: int, folder: Path) -> None:
    from baselines.train import train

    if (folder / "model.zip").is_file():
        return
    configs = stages(family, level, trial.params, steps, seed)
    for k, cfg in enumerate(configs):  # a first stage trains into folder/first/, the last into folder/
        last = k == len(configs) - 1
        if k:
            cfg = cfg.model_copy(update={"init_from": str(folder / "first" / "model.zip")})
        train(cfg, folder if last else folder / "first", progress=False, report=f"trial {trial.number}")


def table(rows: list[tuple]) -> str:
    """Markdown: per trial its keys, the search's score and each checkpoint's (a column per million, the nearest
    checkpoint; the run's last one under "end")."""
    def columns(curve: list[dict]) -> dict[str, dict]:
        out = {f"{round(c['agent_steps'] / 1e6):g} M": c for c in curve[:-1]}
        return {**out, "end": curve[-1]} if curve else out

    per_trial = [(trial, columns(curve)) for trial, curve in rows]
    millions = sorted({k for _, cols in per_trial for k in cols if k != "end"}, key=lambda k: float(k[:-2]))
    head = ["trial", *(name for _, name, _ in SHOWN), "search score", *millions, "end"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for trial, cols in per_trial:
        cells = [str(trial.number), *(fmt(trial.params[k]) if k in trial.params else "–" for k, _, fmt in SHOWN),
                 f"{trial.value:.3f}",
                 *(f"{cols[m]['formation_score']:.3f} ({cols[m]['collisions_per_robot']:.2f})" if m in cols else "–"
                   for m in [*millions, "end"])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("db", help="the search's SQLite file (or an Optuna storage URL)")
    p.add_argument("--study", default=None, help="the study's name (needed when the storage holds several)")
    p.add_argument("--family", required=True, help="the family the search tuned (baselines.tuning's spaces)")
    p.add_argument("--level", default="level3_door")
    p.add_argument("--top", type=int, default=4)
    p.add_argument("--skip", type=int, nargs="*", default=[], help="trial numbers to leave out")
    p.add_argument("--agent-steps", type=int, default=5_000_000)
    p.add_argument("--seed", type=int, default=0, help="the training seed of every run")
    p.add_argument("--episodes", type=int, default=8, help="validation episodes per checkpoint (seeds 500…)")
    p.add_argument("--out", type=Path, default=Path("runs/top_trials"))
    args = p.parse_args(argv)
    if args.top < 1:
        p.error(f"--top: expected at least 1, got {args.top}")
    storage = args.db if "://" in args.db else f"sqlite:///{Path(args.db).resolve()}"
    if "://" not in args.db and not Path(args.db).is_file():
        p.error(f"db: no such file {args.db}")
    name, trials = load_trials(storage, args.study)
    picked = chosen(trials, args.top, args.skip)
    if not picked:
        p.error(f"--top {args.top} with --skip {' '.join(map(str, args.skip))}: the skipped trials are the first "
                f"{args.top}, so none is left; --top counts the skipped ones (raise it)")
    rows = []
    for trial in picked:
        folder = args.out / name / f"trial{trial.number:03d}"
        train_trial(args.family, args.level, trial, args.agent_steps, args.seed, folder)
        curve = checkpoint_curve(folder, None, args.episodes, 100, f"{name} trial {trial.number}")
        rows.append((trial, curve))
        (args.out / name / "top_trials.md").write_text(
            f"# {name}: its best trials at {args.agent_steps / 1e6:g} M agent-steps (training seed {args.seed}), "
            f"each checkpoint's mean formation score on validation seeds (collisions per robot)\n\n" + table(rows))
        print(f"{name} trial {trial.number}: " + ", ".join(
            f"{c['agent_steps'] / 1e6:g} M {c['formation_score']:.3f}" for c in curve), flush=True)
    (args.out / name / "top_trials.json").write_text(json.dumps(
        [{"trial": t.number, "search_score": t.value, "params": t.params, "curve": c} for t, c in rows], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
