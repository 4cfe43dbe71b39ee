"""Pick each run's checkpoint on the validation seeds, then evaluate the pick once on the test seeds.

    python scripts/pick_checkpoint.py runs/scale/level3_door_n100_ppo-tuned --episodes 8 --out runs/picked

For every ``<run>/seed<S>/checkpoints/<agent-steps>/`` (``swarm-region train`` saves one a million
agent-steps and at the end), the mean ``formation_score`` over the first ``--episodes`` validation seeds
(500…); the best checkpoint of each run is evaluated on the 20 test seeds into
``OUT/<run>-pick/seed<S>/eval_n<N>/``, beside a ``train_config.yaml`` naming the family ``<family>-pick``
and the checkpoint chosen (``picked_checkpoint``), with the run's whole budget as its agent-steps, and the
checkpoint's model and validation evaluation (so the pick is a run ``ship_models.py`` can ship). The
choice reads validation seeds only; an evaluation already in place is kept.

``--max-collisions C`` picks the best score among the checkpoints with at most C collisions per robot on
the same validation episodes (the fewest collisions where none qualifies), as the family
``<family>-pick-c<C>`` in ``OUT/<run>-pick-c<C>/``: a score-only pick can choose a checkpoint whose
robots collide tens of times each (docs/benchmark.md, "The ranking after review").
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.evaluate import evaluate
from baselines.splits import check_split, split_seeds


def validation_score(checkpoint: Path, episodes: int, n: int) -> tuple[float, float]:
    """The mean formation_score and collisions per robot of a checkpoint over ``episodes`` validation seeds."""
    out = checkpoint / "eval_validation"
    if not (out / "metrics.json").is_file():
        evaluate([str(checkpoint / "model.zip")], [], None, episodes, out, seed=split_seeds("validation")[0],
                 analytic=False, overrides={"num_robots": n})
    rows = json.loads((out / "metrics.json").read_text())["episodes"][:episodes]
    check_split([r["seed"] for r in rows], ("validation",), "pick_checkpoint")
    return (float(np.mean([r["formation_score"] for r in rows])),
            float(np.mean([r["collisions_per_robot"] for r in rows])))


def choose(scores: list[tuple[float, float, int]], max_collisions: float | None) -> tuple[float, float, int]:
    """The (score, collisions, agent-steps) picked: the best score, among those with at most ``max_collisions``
    collisions per robot where a bound is given (the fewest collisions where none has so few)."""
    if max_collisions is None:
        return max(scores, key=lambda x: x[0])
    bounded = [x for x in scores if x[1] <= max_collisions]
    return max(bounded, key=lambda x: x[0]) if bounded else min(scores, key=lambda x: x[1])


def pick(run: Path, episodes: int, out: Path, max_collisions: float | None = None) -> str:
    cfg = yaml.safe_load((run / "train_config.yaml").read_text())
    n = int(cfg["env"]["num_robots"])
    folders = (run / "checkpoints").iterdir() if (run / "checkpoints").is_dir() else ()
    points = dict(sorted((int(p.name), p) for p in folders if p.is_dir() and p.name.isdigit()))
    if not points:  # a run of an earlier trainer, whose checkpoints are not loadable runs
        return f"{run}: no loadable checkpoints (checkpoints/<agent-steps>/), left out"
    scores = [(*validation_score(p, episodes, n), steps) for steps, p in points.items()]
    best, collisions, steps = choose(scores, max_collisions)
    chosen = points[steps]
    suffix = "-pick" if max_collisions is None else f"-pick-c{max_collisions:g}"
    target = out / f"{run.parent.name}{suffix}" / run.name
    target.mkdir(parents=True, exist_ok=True)
    rule = {"validation_episodes": episodes, "scores": {s: round(v, 6) for v, _, s in scores}}
    if max_collisions is not None:
        rule.update(max_collisions_per_robot=max_collisions, collisions={s: round(c, 4) for _, c, s in scores})
    picked = {**cfg, "family": f"{cfg.get('family') or run.parent.name}{suffix}", "picked_checkpoint": steps,
              "picked_by": rule}
    (target / "train_config.yaml").write_text(yaml.safe_dump(picked, sort_keys=False))
    for name in ("model.zip", "obs_rms.npz"):  # the pick is a loadable run (scripts/ship_models.py reads it)
        if (chosen / name).is_file():
            shutil.copy2(chosen / name, target / name)
    validation = target / f"eval_n{n}_validation"
    validation.mkdir(exist_ok=True)
    shutil.copy2(chosen / "eval_validation" / "metrics.json", validation / "metrics.json")
    if not (target / f"eval_n{n}" / "metrics.json").is_file():
        evaluate([str(chosen / "model.zip")], [], None, 20, target / f"eval_n{n}", seed=split_seeds("test")[0],
                 analytic=False, overrides={"num_robots": n})
    trail = ", ".join(f"{s / 1e6:g} M {v:.3f} ({c:.2f})" for v, c, s in scores)
    return (f"{run}: picked {steps / 1e6:g} M ({best:.3f}, {collisions:.2f} collisions per robot on validation; "
            f"{trail})")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", type=Path, nargs="+", help="run folders (each holding seed<S>/ with checkpoints/)")
    p.add_argument("--episodes", type=int, default=8, help="validation episodes per checkpoint (seeds 500…)")
    p.add_argument("--out", type=Path, default=Path("runs/picked"))
    p.add_argument("--max-collisions", type=float, default=None,
                   help="pick among the checkpoints with at most this many collisions per robot on validation")
    args = p.parse_args(argv)
    for folder in args.runs:
        for run in sorted(folder.glob("seed*")):
            print(pick(run, args.episodes, args.out, args.max_collisions), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
