"""Ship the best trained model of each training config as a small zip with its config beside it.

    python scripts/scale_runs.py --families ppo-tuned:level3_door:100 --seeds 0 1 2 3 4 --split validation
    python scripts/ship_models.py runs/scale --configs level3_door_n100_ppo-tuned --out docs/leaderboard/models

For each config name, of its runs ``<source>/<name>/seed<S>/`` the one whose evaluation on the
**validation** seeds at its training size (``eval_n<N>_validation/metrics.json``) has the highest mean
``formation_score`` is copied to ``OUT/<name>.zip`` with ``OUT/<name>.yaml`` (its training config) and,
when it normalised observations, ``OUT/<name>.obs_rms.npz``; its test evaluation's episodes
(``eval_n<N>/metrics.json``, where there is one) go beside it as ``OUT/<name>.episodes.json``, with the
commit that made them, so that ``swarm-region evaluate --model OUT/<name>.zip`` can be held to them.
The pick is made on validation seeds only (baselines.splits); the leaderboard's rows are over every run.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np

from baselines.splits import check_split
from swarm_region_env.config import load_config, load_yaml

SCORE = "formation_score"


def best_run(folders: list[Path]) -> tuple[Path, float] | None:
    """The run folder whose evaluation on the validation seeds at its training size scores best, and that
    score (None when no run has a validation evaluation)."""
    found = []
    for run in folders:
        cfg_path, model = run / "train_config.yaml", run / "model.zip"
        if not (cfg_path.is_file() and model.is_file()):
            continue
        cfg = load_yaml(cfg_path.read_text())
        n = (cfg.get("env") or {}).get("num_robots") or load_config(cfg["scenario"]).num_robots
        metrics = run / f"eval_n{n}_validation" / "metrics.json"
        if metrics.is_file():
            episodes = json.loads(metrics.read_text())["episodes"]
            check_split([e["seed"] for e in episodes], ("validation",), "ship_models")
            found.append((float(np.mean([e[SCORE] for e in episodes])), run))
    if not found:
        return None
    score, run = max(found, key=lambda x: x[0])
    return run, score


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("sources", type=Path, nargs="+", help="folders of runs (scale_runs' --out)")
    p.add_argument("--configs", nargs="+", required=True)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for name in args.configs:
        picked = best_run([run for src in args.sources for run in sorted((src / name).glob("seed*"))])
        if picked is None:
            print(f"{name}: no evaluated run found")
            continue
        run, score = picked
        shutil.copy2(run / "model.zip", args.out / f"{name}.zip")
        shutil.copy2(run / "train_config.yaml", args.out / f"{name}.yaml")
        if (run / "obs_rms.npz").is_file():
            shutil.copy2(run / "obs_rms.npz", args.out / f"{name}.obs_rms.npz")
        cfg = load_yaml((run / "train_config.yaml").read_text())
        n = (cfg.get("env") or {}).get("num_robots") or load_config(cfg["scenario"]).num_robots
        test = run / f"eval_n{n}" / "metrics.json"
        if test.is_file():
            data = json.loads(test.read_text())
            (args.out / f"{name}.episodes.json").write_text(json.dumps(
                {"provenance": data.get("provenance"), "episodes": data["episodes"]}, indent=1))
        size = (args.out / f"{name}.zip").stat().st_size
        print(f"{name}: {run.name}, formation score {score:.3f} on the validation seeds at its training size, "
              f"{size / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
