"""Learning curves to flat: a family's runs at a long budget, their checkpoints evaluated on validation seeds.

    python scripts/curve_runs.py --family ppo-tuned --level level3_door --seeds 0 1 2 --agent-steps 20000000 \\
        --at 1 2 5 10 20 --episodes 8 --out runs/curves
    python scripts/curve_runs.py --out runs/curves --plot docs/leaderboard/review/curves_l3_n100.png

Each run trains ``--agent-steps`` with a checkpoint every million (``checkpoints/<agent-steps>/``, each a
loadable run), then evaluates the checkpoints nearest to ``--at`` (millions) on the first ``--episodes``
validation seeds: its curve is the formation score against agent-steps, one point per checkpoint
(``OUT/<run>/seed<S>/curve_validation.json``). ``--plot`` draws every curve under ``OUT``: the IQM over seeds
with a 95 % interval (rliable, as the board's), one line per family. A run or an evaluation already in place
is kept, so an interrupted batch resumes. ``--set KEY=VALUE --tag T``: the family with those training keys
over its own (a probe of one change), its runs in ``OUT/<level>_n<size>_<family>+T/``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def run(job: tuple) -> str:
    family, level, size, seed, steps, at, episodes, out, sets, tag = job
    from baselines.families import run_name
    from baselines.train import TrainConfig, train

    folder = out / (run_name(family, level, size) + (f"+{tag}" if tag else "")) / f"seed{seed}"
    label = f"{folder.parent.name} seed {seed}"
    if not (folder / "model.zip").is_file():
        cfg = TrainConfig.from_family(family, level, size, seed, runs=out, overrides={
            **sets, "total_timesteps": steps, "checkpoint_every": 1_000_000})
        folder.mkdir(parents=True, exist_ok=True)
        train(cfg, folder, progress=False, report=label)
    curve = checkpoint_curve(folder, at, episodes, size, label)
    return f"{label}: " + ", ".join(f"{c['agent_steps'] / 1e6:g} M {c['formation_score']:.3f}" for c in curve)


def checkpoint_curve(folder: Path, at: list[float] | None, episodes: int, size: int, label: str) -> list[dict]:
    """A run's checkpoints nearest to ``at`` (millions of agent-steps; every checkpoint when None), each scored
    on the first ``episodes`` validation seeds at ``size`` robots: ``[{agent_steps, formation_score,
    collisions_per_robot}]``, means over the episodes, also written to ``folder/curve_validation.json``. An
    evaluation already in place is read, not rerun."""
    from baselines.evaluate import evaluate
    from baselines.splits import split_seeds

    points = sorted(int(p.name) for p in (folder / "checkpoints").iterdir() if p.is_dir())
    chosen = points if at is None else sorted({min(points, key=lambda p, m=m: abs(p - m * 1_000_000)) for m in at})
    seeds = split_seeds("validation", episodes)
    curve = []
    for steps_at in chosen:
        ev = folder / "checkpoints" / str(steps_at) / "eval_validation"
        if not (ev / "metrics.json").is_file():
            print(f"{label}: evaluating {steps_at / 1e6:g} M on {episodes} validation episodes", flush=True)
            evaluate([str(ev.parent / "model.zip")], [], None, episodes, ev, seed=seeds[0], analytic=False,
                     overrides={"num_robots": size})
        rows = json.loads((ev / "metrics.json").read_text())["episodes"]
        curve.append({"agent_steps": steps_at, "formation_score": float(np.mean([r["formation_score"] for r in rows])),
                      "collisions_per_robot": float(np.mean([r["collisions_per_robot"] for r in rows]))})
    (folder / "curve_validation.json").write_text(json.dumps(curve, indent=1))
    return curve


def plot(out: Path, path: Path, references: dict[str, float]) -> None:
    """Every curve under ``out``: per run folder (a family), IQM over its seeds at each checkpoint, 95 % band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from baselines.leaderboard import iqm_interval

    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for family in sorted(p for p in out.iterdir() if p.is_dir()):
        curves = [json.loads(c.read_text()) for c in sorted(family.glob("seed*/curve_validation.json"))]
        if not curves:
            continue
        steps = sorted({c["agent_steps"] for curve in curves for c in curve})
        x, est, lo, hi = [], [], [], []
        for s in steps:
            values = [c["formation_score"] for curve in curves for c in curve if c["agent_steps"] == s]
            e, low, high = iqm_interval(np.array(values), reps=500)
            x.append(s)
            est.append(e)
            lo.append(low)
            hi.append(high)
        n = len(curves)
        ax.plot(x, est, marker="o", markersize=3, label=f"{family.name} ({n} seed{'s' if n != 1 else ''})")
        ax.fill_between(x, lo, hi, alpha=0.25)
    for name, value in references.items():
        ax.axhline(float(value), ls="--", lw=0.8, color="0.4", label=f"{name} ({float(value):.3f})")
    ax.set_xscale("log")
    ax.set_xlabel("agent-steps", fontsize=8)
    ax.set_ylabel("formation score (validation seeds)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=7, loc="best")
    ax.set_title("learning curves, checkpoints evaluated on validation seeds", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--family", default=None)
    p.add_argument("--level", default="level3_door")
    p.add_argument("--size", type=int, default=100)
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--agent-steps", type=int, default=20_000_000)
    p.add_argument("--at", type=float, nargs="+", default=[1, 2, 5, 10, 20], help="millions of agent-steps")
    p.add_argument("--episodes", type=int, default=8, help="validation episodes per checkpoint (seeds 500…)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a training key over the family's (std_schedule.fraction=0.5), repeatable; needs --tag")
    p.add_argument("--tag", default=None, help="with --set: the runs go to <level>_n<size>_<family>+<tag>/")
    p.add_argument("--parallel", type=int, default=1)
    p.add_argument("--out", type=Path, default=Path("runs/curves"))
    p.add_argument("--plot", type=Path, default=None, help="draw every curve under --out here")
    p.add_argument("--reference", action="append", default=[], metavar="NAME=SCORE",
                   help="a horizontal line on the plot (a reference's validation score), repeatable")
    args = p.parse_args(argv)
    if bool(args.set) != bool(args.tag):
        p.error("--set and --tag go together: the tag names the folder of the family's runs with those keys")
    if args.family:
        from swarm_region_env.config import parse_set

        sets = parse_set(args.set)
        jobs = [(args.family, args.level, args.size, s, args.agent_steps, args.at, args.episodes, args.out, sets,
                 args.tag) for s in args.seeds]
        from baselines.batches import run_reported

        run_reported(run, jobs, args.parallel, describe=lambda job: job[:4])
    if args.plot:
        refs = dict(r.split("=", 1) for r in args.reference)
        plot(args.out, args.plot, {k: float(v) for k, v in refs.items()})
        print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
