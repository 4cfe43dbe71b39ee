"""Copy the small files of training runs (what the leaderboard reads) into one tree to commit.

    python scripts/collect_runs.py runs/scale other_clone/runs/scale --out docs/leaderboard/runs

From every ``<run>/seed<S>/`` (and every ``<level>/reference/``) under the sources: ``train_config.yaml``,
``curve.csv``, ``imitation.csv``, ``train.log``, ``provenance.json``, ``curve_validation.json`` and each
``eval*/metrics.json`` and ``table.md``; not
the models, checkpoints or tensorboard logs (``docs/leaderboard/models/`` holds the shipped models).
A file already in the destination is replaced by a newer source's.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

FILES = ("train_config.yaml", "curve.csv", "imitation.csv", "train.log", "ceiling.json", "provenance.json",
         "curve_validation.json")


def collect(sources: list[Path], out: Path) -> int:
    copied = 0
    for source in sources:
        for path in sorted(source.rglob("*")):
            if not path.is_file():
                continue
            rel = path.relative_to(source)
            keep = path.name in FILES or (path.parent.name.startswith("eval") and path.name in ("metrics.json",
                                                                                              "table.md"))
            if not keep or "checkpoints" in rel.parts or "tb" in rel.parts:
                continue
            target = out / rel
            if target.is_file() and target.stat().st_mtime >= path.stat().st_mtime:
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, target)
            copied += 1
    return copied


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("sources", type=Path, nargs="+", help="folders of runs (scale_runs' --out)")
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args()
    print(f"copied {collect(args.sources, args.out)} files into {args.out}")


if __name__ == "__main__":
    main()
