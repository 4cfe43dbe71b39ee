"""The ``swarm-region`` command line: parses, checks every option, then calls one library function.

The error contract: a user's mistake (a config, an option, a path the user gave, a missing extra,
each raised as a :class:`~swarm_region_env.errors.SwarmRegionError` or an import of an optional
module that failed) is one line on stderr with exit status 2, before any simulation where it can
be checked first. Anything else is a fault of the package: its traceback is printed and the exit
status is 1, so that it can be reported and found.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from swarm_region_env.config import ConfigError, list_scenarios, load_config, parse_set, scenario_names
from swarm_region_env.errors import SwarmRegionError, UsageError, missing_extra

EXAMPLES = """examples:
  swarm-region scenarios
  swarm-region run --scenario door_circle --seed 0 --out runs/circle --figures
  swarm-region reproduce --scenario all --seeds 20 --out runs/paper
  swarm-region train --config configs/train/smoke.yaml --seed 0 --out runs/smoke
  swarm-region evaluate --model runs/smoke/model.zip --episodes 20 --split test --out runs/smoke/eval
  swarm-region evaluate --scenario level3_door --set num_robots=100 --policy my_module:act --name mine
  swarm-region tune reference --kind analytic --level level3_door --num-robots 100 --trials 60
  swarm-region leaderboard --runs runs/leaderboard --out runs/leaderboard/board
  swarm-region bench --sizes 10 100 --out runs/bench
  SWARM_REGION_SCENARIOS=my_scenarios swarm-region run --scenario mine   # my_scenarios/mine.yaml
"""


class Parser(argparse.ArgumentParser):
    """argparse, with its errors as one line (no usage block) and exit status 2."""

    def error(self, message: str):
        raise UsageError(message)


def _int_at_least(low: int, name: str):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"expected {name}, got {value}")
        return value
    return parse


SEED = _int_at_least(0, "a non-negative integer")
POSITIVE = _int_at_least(1, "a positive integer")


def _free_folder(path: Path, option: str = "--out") -> Path:
    """``path`` as an output folder: refused if a file stands there."""
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option}: {str(path)!r} is a file, not a folder; give a folder to write into")
    return path


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    try:
        return parse_set(args.set)
    except ConfigError as err:
        raise UsageError(str(err)) from None


# ----- commands ------------------------------------------------------------------------------

def cmd_scenarios(args: argparse.Namespace) -> int:
    for name in list_scenarios():
        cfg = load_config(name)
        print(f"{name:20s} {cfg.kind:6s} {cfg.interface.name:7s} {cfg.num_robots:4d} robots, {cfg.duration:g} s: "
              f"{cfg.description}")
    return 0


def cmd_show(args: argparse.Namespace) -> int:
    from baselines.show import show

    names = list_scenarios() if args.scenario == "all" else scenario_names(args.scenario)
    for name in names:
        print(show(name, _free_folder(args.out), args.seed))
    return 0


def run_config(scenario: str, policy: str, overrides: dict[str, Any]):
    """The config ``swarm-region run`` simulates, and a note saying how it differs from the scenario's.

    The analytic controller reads the paper's interface and commands forces at the paper's 2 ms period:
    on a learning level (or any config that is not that) it runs as evaluate's ``analytic`` row does,
    on the level's geometry and starts; a physics_dt or substeps the user set is kept."""
    from baselines.evaluate import PAPER_PERIOD, analytic_config

    cfg = load_config(scenario, **overrides)
    level = scenario in list_scenarios("level")
    if policy != "analytic" or not (level or cfg.interface.name != "paper" or cfg.action.kind != "force"):
        return cfg, None
    period = None if {"physics_dt", "substeps"} & set(overrides) else PAPER_PERIOD
    cfg = analytic_config(cfg, period)
    return cfg, (f"the analytic controller on {scenario} as evaluate's analytic row: paper interface, force "
                 f"actions, {cfg.control_dt * 1000:g} ms control period, the level's geometry and starts")


def cmd_run(args: argparse.Namespace) -> int:
    from baselines import evaluate, reproduce
    from baselines.figures import snapshot_figure, timeseries_figure
    from baselines.policies import make_policy
    from baselines.results import write_gif, write_metrics
    from baselines.rollout import frame_stride, run_episode
    from swarm_region_env import SwarmRegionEnv

    out = _free_folder(args.out)
    overrides = _overrides(args)
    cfg, note = run_config(args.scenario, args.policy, overrides)  # checks the config
    policy = make_policy(args.policy)
    if note:
        print(note)
    env = SwarmRegionEnv(None, config=cfg, render_mode="rgb_array" if args.gif else None)
    roll = run_episode(env, policy, seed=args.seed, snapshot_times=env.config.snapshots,
                       gif_every=frame_stride(env) if args.gif else 0, progress=not args.quiet)
    out.mkdir(parents=True, exist_ok=True)
    row = {"scenario": args.scenario, "policy": policy.name, "seed": args.seed, **roll.summary}
    write_metrics(out / "metrics.json", "run", [row], [k for k in roll.summary if isinstance(roll.summary[k], float)],
                  overrides, {"time": roll.times, **roll.series})
    written = ["metrics.json"]
    if args.figures:
        snapshot_figure(roll, out / "snapshots.png", args.scenario)
        timeseries_figure(roll, out / "timeseries.png", args.scenario)
        written += ["snapshots.png", "timeseries.png"]
    if args.gif:
        write_gif(roll.frames, out / "episode.gif")
        written.append("episode.gif")
    env.close()
    level = args.scenario in list_scenarios("level")
    print((evaluate if level else reproduce).format_table([row]))
    print(f"wrote {', '.join(str(out / w) for w in written)}")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    from baselines import reproduce

    overrides = _overrides(args)
    for name in scenario_names(args.scenario, allow_all=True):
        load_config(name, **overrides)
    print(reproduce.run(args.scenario, _free_folder(args.out), args.seeds, args.gif, not args.quiet, overrides))
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    from baselines.train import TrainConfig, train

    if args.family is not None:
        if args.config is not None:
            raise UsageError("train: give --config FILE or --family NAME --level LEVEL --size N, not both")
        if args.scenario is None or args.size is None:
            raise UsageError("train --family: also give --scenario (the level) and --size (N, or mixed)")
        cfg = TrainConfig.from_family(args.family, args.scenario, args.size, args.seed or 0, runs=args.runs,
                                      overrides={**_overrides(args), **({"total_timesteps": args.timesteps}
                                                                        if args.timesteps else {}),
                                                 **({"algo": args.algo} if args.algo else {})})
    else:
        cfg = TrainConfig.from_sources(args.config, overrides=_overrides(args), scenario=args.scenario,
                                       total_timesteps=args.timesteps, seed=args.seed, algo=args.algo)
    print(f"wrote {train(cfg, _free_folder(args.out), progress=not args.quiet)}")
    return 0


def cmd_evaluate(args: argparse.Namespace) -> int:
    from baselines.evaluate import evaluate, format_table
    from baselines.external import TORCH_SUFFIXES, Outside
    from baselines.policies import POLICIES
    from baselines.splits import split_seeds

    for model in args.model:
        if not Path(model).is_file():
            raise UsageError(f"--model: file {model!r} not found")
    zips = [m for m in args.model if not m.endswith(TORCH_SUFFIXES)]
    modules = [m for m in args.model if m.endswith(TORCH_SUFFIXES)]
    for policy in args.policy:
        if ":" not in policy and policy not in POLICIES:
            raise UsageError(f"--policy: {policy!r} is not one of {', '.join(POLICIES)} nor MODULE:ATTR or "
                             "path/to/file.py:ATTR")
    if not zips and args.scenario is None:
        raise UsageError("evaluate needs --model PATH.zip (the task is the model's) or --scenario NAME")
    if args.scenario is not None:
        scenario_names(args.scenario)
    out = _free_folder(args.out)
    seed = args.seed if args.seed is not None else split_seeds(args.split, args.episodes)[0]
    outside = Outside(name=args.name, agent_steps=args.agent_steps, expert_labels=args.expert_labels)
    rows = evaluate(zips, [*args.policy, *modules], args.scenario, args.episodes, out, seed=seed,
                    overrides=_overrides(args), gif=args.gif, workers=args.workers, analytic=not args.no_analytic,
                    outside=outside, progress=not args.quiet)
    print(format_table(rows))
    print(f"wrote {out / 'metrics.json'}, {out / 'table.md'}")
    return 0


def cmd_leaderboard(args: argparse.Namespace) -> int:
    from baselines.board import build

    if not args.runs.is_dir():
        raise UsageError(f"--runs: {str(args.runs)!r} is not a folder")
    print(build(args.runs, _free_folder(args.out), progress=not args.quiet))
    return 0


def cmd_tune(args: argparse.Namespace) -> int:
    from baselines.tuning import main as tuning_main

    return tuning_main(args.rest, prog="swarm-region tune")


def cmd_bench(args: argparse.Namespace) -> int:
    from baselines.bench import run as bench_run

    bench_run(args.sizes, _free_folder(args.out), args.repeats, args.swarms, args.vmas, args.ppo)
    return 0


# ----- parser --------------------------------------------------------------------------------

def build_parser() -> Parser:
    parser = Parser(prog="swarm-region", description="Dynamic region following for robot swarms (Hou, Cheah, "
                    "Slotine, ICRA 2009): run, reproduce, train, evaluate, rank, benchmark.",
                    formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EXAMPLES)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)

    def scenario(p, default: str | None = "door_circle", allow_all: bool = False) -> None:
        extra = ", or 'all' (the paper's four)" if allow_all else ""
        p.add_argument("--scenario", default=default, metavar="NAME",
                       help=f"scenario name (default {default}){extra}; see 'swarm-region scenarios'")

    def overrides(p, training: bool = False) -> None:
        what = ("a training key (--set num_swarms=4 --set hyperparams.learning_rate=1e-4) or a task key, "
                "merged into the config's env (--set num_robots=100 --set 'motion.s1.knots=[[0, 0.5]]')"
                if training else "a config key at any depth (--set num_robots=60 --set robot.radius=0.04 "
                "--set 'motion.s1.knots=[[0, 0.5]]')")
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help=f"override {what}; repeatable, values are YAML")

    def quiet(p) -> None:
        p.add_argument("--quiet", action="store_true", help="no progress bar")

    p = sub.add_parser("scenarios", help="list the scenarios, one line each")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("show", help="render scenarios' start states to PNG")
    scenario(p, "all")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the start placement (default 0)")
    p.add_argument("--out", type=Path, default=Path("runs/scenarios"), help="output folder (default runs/scenarios)")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("run", help="run one policy for one episode; print and write its metrics")
    scenario(p)
    p.add_argument("--policy", default="analytic", help="analytic, zero, random, or a saved model .zip")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the episode (default 0)")
    p.add_argument("--out", type=Path, default=Path("runs/run"), help="output folder (default runs/run)")
    p.add_argument("--gif", action="store_true", help="also write episode.gif")
    p.add_argument("--figures", action="store_true", help="also write snapshots.png and timeseries.png")
    overrides(p)
    quiet(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("reproduce", help="the paper's figures and metrics table over many seeds")
    scenario(p, "all", allow_all=True)
    p.add_argument("--seeds", type=POSITIVE, default=20, help="episodes with seeds 0..SEEDS−1 (default 20)")
    p.add_argument("--out", type=Path, default=Path("runs/paper"), help="output folder (default runs/paper)")
    p.add_argument("--gif", action="store_true", help="also write episode.gif of seed 0 per scenario")
    overrides(p)
    quiet(p)
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("train", help="train a shared policy with Stable-Baselines3 (the 'rl' extra)")
    p.add_argument("--config", type=Path, default=None, help="training YAML (configs/train/)")
    p.add_argument("--family", default=None, help="a family of configs/train/families/ instead of --config: composed "
                   "with --scenario (the level) and --size (baselines.families)")
    p.add_argument("--size", default=None, help="with --family: the swarm size N to train at, or mixed")
    p.add_argument("--runs", type=Path, default=Path("runs/scale"),
                   help="with --family: where a second stage finds its first stage's run (default runs/scale)")
    scenario(p, None)
    p.add_argument("--timesteps", type=POSITIVE, default=None, help="total agent-steps (overrides the config)")
    p.add_argument("--seed", type=SEED, default=None, help="seed of the run (overrides the config)")
    p.add_argument("--algo", choices=("ppo", "sac", "td3"), default=None, help="algorithm (default: the config's)")
    p.add_argument("--out", type=Path, default=Path("runs/train"), help="output folder (default runs/train)")
    overrides(p, training=True)
    quiet(p)
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("evaluate", help="saved models, reference and outside policies on the same held-out seeds")
    p.add_argument("--model", action="append", default=[], metavar="PATH",
                   help="a saved SB3 model .zip (the task is its own), or a torch module .pt/.pth/.ts (TorchScript "
                   "or torch.save'd) whose forward maps observations (N, D) to actions (N, 2); repeatable")
    p.add_argument("--policy", action="append", default=[], metavar="NAME|MODULE:ATTR|FILE.py:ATTR",
                   help="a reference policy (analytic-velocity, analytic-velocity-tuned, analytic-tuned@level, zero, "
                   "random), or an outside one: a Policy subclass or instance, or a callable observations (N, D) -> "
                   "actions (N, 2); repeatable (the analytic rows, and analytic-tuned and analytic-tuned@<ms>ms where "
                   "the level and N have gains tuned at 2 ms or at the level's period, are always there)")
    p.add_argument("--name", default=None, help="the row's name for the one outside policy (default its ATTR)")
    p.add_argument("--agent-steps", type=POSITIVE, default=None,
                   help="an outside policy's training budget in agent-steps, stated in its row")
    p.add_argument("--expert-labels", type=POSITIVE, default=None,
                   help="an outside policy's expert labels (imitation), stated in its row")
    p.add_argument("--no-analytic", action="store_true", help="leave out the analytic rows")
    scenario(p, None)
    p.add_argument("--episodes", type=POSITIVE, default=20, help="episodes, seeds seed..seed+episodes−1 (default 20)")
    p.add_argument("--split", choices=("validation", "test"), default="test",
                   help="the seeds: test (1000-1019, for final rows; the default) or validation (500-599, for every "
                   "choice); --seed overrides the first seed")
    p.add_argument("--seed", type=SEED, default=None, help="first seed (default: the split's first, 1000 or 500)")
    p.add_argument("--out", type=Path, default=Path("runs/eval"), help="output folder (default runs/eval)")
    p.add_argument("--gif", action="store_true", help="GIF of the first episode of each row")
    p.add_argument("--workers", type=POSITIVE, default=1, help="processes running episodes (default 1)")
    overrides(p)
    quiet(p)
    p.set_defaults(func=cmd_evaluate)

    p = sub.add_parser("leaderboard", help="IQM and 95 %% CIs over training runs, with learning curves")
    p.add_argument("--runs", type=Path, default=Path("runs/leaderboard"),
                   help="folder holding the runs' evaluate output (default runs/leaderboard)")
    p.add_argument("--out", type=Path, default=Path("runs/leaderboard/board"),
                   help="output folder (default runs/leaderboard/board)")
    quiet(p)
    p.set_defaults(func=cmd_leaderboard)

    p = sub.add_parser("tune", help="searches on the validation seeds (Optuna): the references' gains, a family's "
                       "hyperparameters; the same as python -m baselines.tuning", add_help=False)
    p.add_argument("rest", nargs=argparse.REMAINDER, help="reference|learner and their options (tune reference -h)")
    p.set_defaults(func=cmd_tune)

    p = sub.add_parser("bench", help="performance benchmark: steps/s against N and swarms, VMAS, PPO")
    p.add_argument("--out", type=Path, default=Path("runs/bench"), help="output folder (default runs/bench)")
    p.add_argument("--sizes", type=POSITIVE, nargs="+", default=[10, 100, 1000, 10000], help="robots N")
    p.add_argument("--swarms", type=POSITIVE, nargs="+", default=[1, 16, 64, 256],
                   help="swarms K of make_vector (at N = 10 and 100)")
    p.add_argument("--repeats", type=POSITIVE, default=5, help="repeats per timing; the median is reported")
    p.add_argument("--vmas", action=argparse.BooleanOptionalAction, default=True,
                   help="also time VMAS navigation where installed (default on)")
    p.add_argument("--ppo", action=argparse.BooleanOptionalAction, default=True,
                   help="also time SB3 PPO end to end at K = 32 × N = 10 (default on)")
    p.set_defaults(func=cmd_bench)
    return parser


def _given_paths(args: argparse.Namespace | None) -> list[Path]:
    """The paths the user gave on the command line (--out, --config, --runs, --model, a policy .zip)."""
    if args is None:
        return []
    values = []
    for value in vars(args).values():
        for item in value if isinstance(value, list) else [value]:
            if isinstance(item, Path) or (isinstance(item, str) and item.endswith((".zip", ".yaml", ".yml"))):
                values.append(Path(item))
    return [p.resolve() for p in values]


def _about_given_path(err: OSError, args: argparse.Namespace | None) -> bool:
    """Whether an OSError is about a path the user gave (or one inside a folder the user gave)."""
    if err.filename is None:
        return False
    where = Path(os.fsdecode(err.filename)).resolve()
    return any(where == p or where.is_relative_to(p) for p in _given_paths(args))


def _user_error(prefix: str, err: BaseException) -> int:
    print(f"{prefix}: error: {err}".replace("\n", " "), file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    """The console script: see the module docstring for what exits 2 (one line) and what exits 1."""
    parser = build_parser()
    command = (argv if argv is not None else sys.argv[1:])[:1]
    prefix = f"swarm-region {command[0]}" if command and not command[0].startswith("-") else "swarm-region"
    args = None
    try:
        args = parser.parse_args(argv)
        return args.func(args)
    except SwarmRegionError as err:
        return _user_error(prefix, err)
    except ModuleNotFoundError as err:
        extra = missing_extra(err)
        if extra is None:
            raise
        return _user_error(prefix, extra)
    except BrokenPipeError:  # `swarm-region scenarios | head -2`: the reader went away, which is fine
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as err:
        if not _about_given_path(err, args):
            raise
        return _user_error(prefix, err)
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
