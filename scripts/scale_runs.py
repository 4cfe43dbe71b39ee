"""Train and evaluate the learning-at-scale runs: training YAMLs × seeds, each evaluated at several N.

    python scripts/scale_runs.py --configs level3_door_n100_ppo level3_door_n100_set --seeds 0 --out runs/scale
    python scripts/scale_runs.py --configs level3_door_n100_ppo --seeds 0 1 2 3 4 --sizes 100 --parallel 2
    python scripts/scale_runs.py --references level3_door --sizes 10 20 50 100 200 --out runs/scale
    python scripts/scale_runs.py --families ppo-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100

Per run: ``swarm-region train --config configs/train/<name>.yaml --seed S --out OUT/<name>/seed<S>``
(a config that starts from another run's model, ``init_from: runs/scale/<first>/seed{seed}/model.zip``,
has its first stage trained and evaluated under OUT first), then ``swarm-region evaluate`` of its model
on the held-out seeds
1000..1000+episodes−1 at each ``--sizes`` N (``eval_n<N>/``; the model's own task, with num_robots
set). ``--references LEVEL``: the reference rows of a level (analytic at 2 ms and at the level's
period, analytic-velocity, zero, random, and analytic-tuned, analytic-tuned@<ms>ms and
analytic-velocity-tuned where configs/tuned/ has gains for the level and N) at each N, in
``OUT/<level>/reference/eval_n<N>/``. Jobs run ``--parallel`` at a time, each its own process; a model or an
evaluation already in place is kept, so an interrupted batch resumes where it stopped.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

REFERENCE_POLICIES = ["analytic-velocity", "zero", "random"]


def run_job(job: tuple) -> str:
    kind, name, seed, out, episodes, sizes, first_seed = job
    from baselines.evaluate import evaluate
    from baselines.families import compose, run_name
    from baselines.splits import split_of
    from baselines.train import TrainConfig, train
    from baselines.tuned import available

    split = split_of(first_seed)

    def folder(n: int) -> str:  # eval_n<N> holds a run's test rows, eval_n<N>_validation its validation rows
        return f"eval_n{n}" if split == "test" else f"eval_n{n}_{split}"

    start = time.perf_counter()
    if kind == "reference":
        for n in sizes:
            if not (out / folder(n) / "metrics.json").is_file():
                print(f"reference {name}: evaluating at N = {n} on {episodes} {split} episodes", flush=True)
                tuned = [p for p in available(name, n) if p not in REFERENCE_POLICIES]
                evaluate([], [*REFERENCE_POLICIES, *tuned], name, episodes, out / folder(n), seed=first_seed,
                         overrides={"num_robots": n})
        return f"reference {name}: {time.perf_counter() - start:.0f} s"
    model = out / "model.zip"
    if kind == "family" and not model.is_file():  # name = (family, level, size): composed, its first stage first
        family, level, size = name
        _, first = compose(family, level, size)
        if first is not None:
            run_job(("family", (first, level, size), seed, out.parent.parent / run_name(first, level, size)
                     / f"seed{seed}", episodes, sizes, first_seed))
        out.mkdir(parents=True, exist_ok=True)
        train(TrainConfig.from_family(family, level, size, seed, runs=out.parent.parent), out, progress=False,
              report=f"{run_name(family, level, size)} seed {seed}")
    elif not model.is_file():
        cfg = TrainConfig.from_sources(Path(f"configs/train/{name}.yaml"), seed=seed)
        if cfg.init_from is not None:  # a second stage: the first (…/<first>/seed<S>/model.zip) under OUT, first
            first = Path(cfg.init_from).parts[-3]
            run_job(("train", first, seed, out.parent.parent / first / f"seed{seed}", episodes, sizes, first_seed))
            cfg = TrainConfig.from_sources(Path(f"configs/train/{name}.yaml"), seed=seed,
                                           init_from=str(out.parent.parent / first / f"seed{seed}" / "model.zip"))
        out.mkdir(parents=True, exist_ok=True)
        train(cfg, out, progress=False, report=f"{name} seed {seed}")
    trained = time.perf_counter() - start
    for n in sizes:
        if not (out / folder(n) / "metrics.json").is_file():
            print(f"{out}: evaluating at N = {n} on {episodes} {split} episodes", flush=True)
            evaluate([str(model)], [], None, episodes, out / folder(n), seed=first_seed, overrides={"num_robots": n},
                     analytic=False)
    return f"train {name} seed {seed}: {trained:.0f} s training, {time.perf_counter() - start:.0f} s in all"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--configs", nargs="*", default=[], help="training YAML names in configs/train/")
    p.add_argument("--families", nargs="*", default=[], metavar="FAMILY:LEVEL:SIZE",
                   help="composed runs (configs/train/families/), e.g. ppo-tuned:level3_door:100; their folders "
                   "are <level>_n<size>_<family>")
    p.add_argument("--references", nargs="*", default=[], help="levels whose reference rows to evaluate")
    p.add_argument("--seeds", type=int, nargs="+", default=[0], help="training seeds (default 0)")
    p.add_argument("--episodes", type=int, default=20, help="evaluation episodes per run and size (default 20)")
    p.add_argument("--sizes", type=int, nargs="+", default=[100], help="robots N to evaluate at (default 100)")
    p.add_argument("--parallel", type=int, default=2)
    p.add_argument("--split", choices=("test", "validation"), default="test",
                   help="the evaluation seeds: test (1000-1019, final rows) or validation (500-599, choices)")
    p.add_argument("--out", type=Path, default=Path("runs/scale"))
    args = p.parse_args(argv)
    from baselines.splits import split_seeds

    first = split_seeds(args.split, args.episodes)[0]
    jobs = [("reference", lv, 0, args.out / lv / "reference", args.episodes, args.sizes, first)
            for lv in args.references]
    jobs += [("train", name, s, args.out / name / f"seed{s}", args.episodes, args.sizes, first)
             for s in args.seeds for name in args.configs]
    from baselines.families import run_name

    for spec in args.families:
        family, level, size = spec.split(":")
        jobs += [("family", (family, level, size), s, args.out / run_name(family, level, size) / f"seed{s}",
                  args.episodes, args.sizes, first) for s in args.seeds]
    from baselines.batches import run_reported

    run_reported(run_job, jobs, args.parallel, describe=lambda job: job[:3])
    return 0


if __name__ == "__main__":
    sys.exit(main())
