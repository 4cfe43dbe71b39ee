"""Snapshot Optuna studies in SQLite, running or not, into a folder to commit: each database copied whole
(SQLite's online backup, so a search writing to it meanwhile leaves a consistent copy), and beside it
``<study>.trials.json``: every trial that has a score, with its number, score, parameters and the
user attributes the search recorded (collisions per robot, training seconds, …).

    python scripts/snapshot_studies.py /work/clones/q3/runs/tune/imitation_level3_door_n100_2000k.db \\
        --out docs/leaderboard/review/tuning

Prints, per study, the trials by state and the best trial.
"""

from __future__ import annotations

import argparse
import json
import sqlite3
from collections import Counter
from contextlib import closing
from pathlib import Path


def backup(source: Path, target: Path) -> None:
    """Copy the SQLite database ``source`` to ``target`` through SQLite's backup API."""
    target.parent.mkdir(parents=True, exist_ok=True)
    target.unlink(missing_ok=True)
    with closing(sqlite3.connect(f"file:{source}?mode=ro", uri=True)) as src, closing(sqlite3.connect(target)) as dst:
        src.backup(dst)


def scored_trials(storage: str) -> tuple[str, list[dict], Counter]:
    """(study name, the trials with a score as mappings, the count of trials by state) of the one study in
    ``storage``."""
    import optuna

    names = optuna.get_all_study_names(storage)
    if len(names) != 1:
        raise SystemExit(f"{storage}: expected one study, found {len(names)} ({', '.join(names)})")
    study = optuna.load_study(study_name=names[0], storage=storage)
    rows = [{"number": t.number, "value": t.value, "params": t.params, **t.user_attrs}
            for t in study.trials if t.value is not None]
    return names[0], rows, Counter(t.state.name for t in study.trials)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("databases", type=Path, nargs="+", help="SQLite files of Optuna studies")
    p.add_argument("--out", type=Path, required=True, help="the folder the copies and trials.json go in")
    args = p.parse_args(argv)
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    for db in args.databases:
        if not db.is_file():
            raise SystemExit(f"{db}: no such file")
        copy = args.out / db.name
        backup(db, copy)
        name, rows, states = scored_trials(f"sqlite:///{copy}")
        (args.out / f"{copy.stem}.trials.json").write_text(json.dumps(rows, indent=1) + "\n")
        best = max(rows, key=lambda r: r["value"], default=None)
        said = f"best trial {best['number']}: {best['value']:.3f}" if best else "no trial scored yet"
        print(f"{name}: {dict(sorted(states.items()))}; {said}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
