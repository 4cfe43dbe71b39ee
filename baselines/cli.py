"""The ``swarm-region`` command line: every job of the project without writing Python.

    swarm-region scenarios
    swarm-region show --scenario door_circle --out docs/scenarios
    swarm-region run --scenario door_circle --policy analytic --seed 0 --out runs/circle [--set num_robots=300] [--gif]
    swarm-region reproduce --scenario all --out runs/paper
    swarm-region train --scenario door_circle --timesteps 200000 --seed 0 --out runs/ppo [--config train.yaml]
    swarm-region evaluate --model runs/ppo/model.zip --scenario door_circle --episodes 5 --out runs/eval
    swarm-region bench --out runs/bench

Errors print one line and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from swarm_region_env import list_scenarios, load_config
from swarm_region_env.config import parse_set

POLICIES = ("analytic", "zero", "random")


class UsageError(Exception):
    """A bad command line; printed as one line."""


def _check_scenario(name: str, allow_all: bool = False) -> list[str]:
    names = list_scenarios()
    if allow_all and name == "all":
        return names
    if name not in names:
        allowed = (["all"] if allow_all else []) + names
        raise UsageError(f"--scenario: unknown scenario {name!r}; allowed: {', '.join(allowed)}")
    return [name]


def cmd_scenarios(args: argparse.Namespace) -> int:
    for name in list_scenarios():
        cfg = load_config(name)
        print(f"{name:16s} {cfg.num_robots} robots, {cfg.duration:g} s: {cfg.description}")
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    from baselines.show import show

    for name in _check_scenario(args.scenario, allow_all=True):
        print(show(name, args.out, args.seed))
    return 0


def make_policy(name: str, env=None):
    """A built-in policy by name, or a saved SB3 model (a path ending in .zip)."""
    from baselines.analytic import AnalyticController
    from baselines.policies import RandomPolicy, ZeroPolicy

    builtin = {"analytic": AnalyticController, "zero": ZeroPolicy, "random": RandomPolicy}
    if name in builtin:
        return builtin[name]()
    if name.endswith(".zip"):
        from baselines.learned import LearnedPolicy

        if not Path(name).is_file():
            raise UsageError(f"--policy: model file {name!r} not found")
        return LearnedPolicy.load(name)
    raise UsageError(f"--policy: unknown policy {name!r}; allowed: {', '.join(POLICIES)} or a saved model .zip")


def cmd_run(args: argparse.Namespace) -> int:
    from baselines.figures import snapshot_figure, timeseries_figure
    from baselines.reproduce import format_table
    from baselines.results import jsonable, write_gif
    from baselines.rollout import frame_stride, run_episode
    from swarm_region_env import make

    _check_scenario(args.scenario)
    overrides = parse_set(args.set)
    policy = make_policy(args.policy)
    env = make(args.scenario, render_mode="rgb_array" if args.gif else None, **overrides)
    gif_every = frame_stride(env) if args.gif else 0
    roll = run_episode(env, policy, seed=args.seed, snapshot_times=env.config.snapshots, gif_every=gif_every,
                       progress=not args.quiet)
    args.out.mkdir(parents=True, exist_ok=True)
    summary = {"scenario": args.scenario, "policy": args.policy, "seed": args.seed, **roll.summary}
    metrics = {"final": jsonable(summary), "per_step": {"time": roll.times, **roll.series}}
    (args.out / "metrics.json").write_text(json.dumps(metrics, indent=1))
    written = ["metrics.json"]
    if args.figures:
        snapshot_figure(roll, args.out / "snapshots.png", f"{args.scenario} · {args.policy}")
        timeseries_figure(roll, args.out / "timeseries.png", f"{args.scenario} · {args.policy}")
        written += ["snapshots.png", "timeseries.png"]
    if args.gif:
        write_gif(roll.frames, args.out / "episode.gif")
        written.append("episode.gif")
    env.close()
    print(format_table([summary]))
    print(f"wrote {', '.join(str(args.out / w) for w in written)}")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    from baselines import reproduce

    print(reproduce.run(args.scenario, args.out, args.seeds, args.gif, not args.quiet, parse_set(args.set)))
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    from baselines.train import TrainConfig, train

    _check_scenario(args.scenario)
    cfg = TrainConfig.from_sources(args.config, scenario=args.scenario, total_timesteps=args.timesteps,
                                   seed=args.seed, algo=args.algo, overrides=parse_set(args.set))
    path = train(cfg, args.out, progress=not args.quiet)
    print(f"wrote {path}")
    return 0


def cmd_evaluate(args: argparse.Namespace) -> int:
    from baselines.evaluate import evaluate

    _check_scenario(args.scenario)
    entries = []
    for model in args.model or []:
        if not Path(model).is_file():
            raise UsageError(f"--model: file {model!r} not found")
        entries.append(model)
    for name in args.policy or []:
        make_policy(name)  # validates the name
        entries.append(name)
    if not entries:
        raise UsageError("evaluate needs --model PATH and/or --policy NAME")
    table = evaluate(entries, args.scenario, args.episodes, args.out, seed=args.seed, overrides=parse_set(args.set),
                     gif=args.gif, progress=not args.quiet)
    print(table)
    print(f"wrote {args.out / 'metrics.json'}, {args.out / 'table.md'}")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from benchmarks.bench_step import main as bench_main

    argv = ["--out", str(args.out), "--sizes", *[str(n) for n in args.sizes]]
    return bench_main(argv)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="swarm-region", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def common(p: argparse.ArgumentParser, scenario_default: str = "door_circle", out: str | None = None) -> None:
        p.add_argument("--scenario", default=scenario_default, help=f"scenario name (default {scenario_default}); "
                       "see 'swarm-region scenarios'")
        p.add_argument("--seed", type=int, default=0, help="seed of the start placement (default 0)")
        if out:
            p.add_argument("--out", type=Path, default=Path(out), help=f"output folder (default {out})")

    def overrides(p: argparse.ArgumentParser) -> None:
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a config key, repeatable: --set num_robots=300 --set robot.radius=0.04")

    p = sub.add_parser("scenarios", help="list the scenarios, one line each")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("show", help="render a scenario's start and region to PNG")
    common(p, "all", "docs/scenarios")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("run", help="run a policy on a scenario, print and write its metrics")
    common(p, out="runs/run")
    p.add_argument("--policy", default="analytic", help="analytic, zero, random, or a saved model .zip")
    p.add_argument("--gif", action="store_true", help="also write episode.gif")
    p.add_argument("--figures", action="store_true", help="also write snapshots.png and timeseries.png")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    overrides(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("reproduce", help="the paper's figures and metrics table (one scenario or all)")
    common(p, "all", "runs/paper")
    p.add_argument("--seeds", type=int, default=20, help="episodes with seeds 0..SEEDS−1 (default 20)")
    p.add_argument("--gif", action="store_true", help="also write episode.gif per scenario")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    overrides(p)
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("train", help="train a policy with Stable-Baselines3 (needs the 'rl' extra)")
    common(p, out="runs/train")
    p.add_argument("--timesteps", type=int, default=None, help="total agent-steps (overrides the config)")
    p.add_argument("--algo", choices=("ppo", "sac", "td3"), default=None, help="algorithm (default ppo)")
    p.add_argument("--config", type=Path, default=None, help="training YAML (see configs/train/)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    overrides(p)
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("evaluate", help="compare a saved model and built-in policies on the same seeds")
    common(p, out="runs/eval")
    p.add_argument("--model", action="append", help="a saved model .zip (from 'train'), repeatable")
    p.add_argument("--policy", action="append", choices=POLICIES, help="also evaluate a built-in policy (repeatable)")
    p.add_argument("--episodes", type=int, default=5, help="episodes, seeds seed..seed+episodes-1 (default 5)")
    p.add_argument("--gif", action="store_true", help="GIF of the first episode of each entry")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    overrides(p)
    p.set_defaults(func=cmd_evaluate)

    p = sub.add_parser("bench", help="performance benchmark (benchmarks/bench_step.py)")
    p.add_argument("--out", type=Path, default=Path("runs/bench"))
    p.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    p.set_defaults(func=cmd_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (UsageError, ValueError, FileNotFoundError, FloatingPointError) as err:
        print(f"swarm-region {args.command}: error: {err}".replace("\n", " "), file=sys.stderr)
        return 2
    except ImportError as err:
        print(f"swarm-region {args.command}: error: {err}; install the extra: pip install -e '.[rl]'",
              file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
