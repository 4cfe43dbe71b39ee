"""Train and evaluate the leaderboard: every (level, algorithm, seed), then the table and the curves.

    python scripts/leaderboard_runs.py --out runs/leaderboard                   # all levels, ppo + residual, 5 seeds
    python scripts/leaderboard_runs.py --levels level0_static --algos ppo --seeds 2 --out runs/lb_small

Per run: ``swarm-region train --config configs/train/<level>_<algo>.yaml --seed S --out
OUT/<level>/<algo>/seed<S>``, then ``swarm-region evaluate`` of its model on the held-out seeds
1000..1000+episodes−1 (``eval/``) and, for PPO from scratch, zero-shot at the transfer sizes
(``eval_n<N>/``). The reference rows (analytic at 2 ms and at the level's period, zero, random) are
evaluated once per level and size (``OUT/<level>/reference/``). Finally ``swarm-region leaderboard
--runs OUT --out OUT/board``. Jobs run ``--parallel`` at a time; each job is one process. A model or an
evaluation already in place is kept, so an interrupted batch resumes where it stopped.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines import board
from baselines.evaluate import evaluate
from baselines.train import TrainConfig, train
from swarm_region_env import list_scenarios


def _eval_dir(n: int, base: int) -> str:
    return "eval" if n == base else f"eval_n{n}"


def run_job(job: tuple) -> str:
    kind, level, algo, seed, out, episodes, sizes = job
    start = time.perf_counter()
    if kind == "reference":
        for n in sizes:
            if not (out / _eval_dir(n, sizes[0]) / "metrics.json").is_file():
                evaluate([], ["zero", "random"], level, episodes, out / _eval_dir(n, sizes[0]), seed=1000,
                         overrides={"num_robots": n})
    else:
        cfg = TrainConfig.from_sources(Path(f"configs/train/{level}_{algo}.yaml"), seed=seed)
        model = out / "model.zip"
        if not model.is_file():
            train(cfg, out, progress=False)
        for n in sizes if algo == "ppo" else sizes[:1]:
            if (out / _eval_dir(n, sizes[0]) / "metrics.json").is_file():
                continue
            evaluate([str(model)], [], None, episodes, out / _eval_dir(n, sizes[0]), seed=1000,
                     overrides={"num_robots": n}, analytic=False)
    return f"{kind} {level} {algo} {seed}: {time.perf_counter() - start:.0f} s"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--levels", nargs="+", default=list_scenarios("level"))
    p.add_argument("--algos", nargs="+", default=["ppo", "residual"])
    p.add_argument("--seeds", type=int, default=5, help="training seeds 0..SEEDS−1 (default 5)")
    p.add_argument("--episodes", type=int, default=20, help="evaluation episodes per run (default 20)")
    p.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 100],
                   help="robots: the training size first, then the zero-shot transfer sizes")
    p.add_argument("--parallel", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("runs/leaderboard"))
    args = p.parse_args(argv)
    jobs = [("reference", lv, "reference", 0, args.out / lv / "reference", args.episodes, args.sizes)
            for lv in args.levels]
    jobs += [("train", lv, algo, s, args.out / lv / algo / f"seed{s}", args.episodes, args.sizes)
             for s in range(args.seeds) for lv in args.levels for algo in args.algos]
    with ProcessPoolExecutor(args.parallel) as pool:
        for done in as_completed([pool.submit(run_job, j) for j in jobs]):
            print(done.result(), flush=True)
    print(board.build(args.out, args.out / "board"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
