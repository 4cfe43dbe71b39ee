"""Reproduce the paper's four simulations with the analytic baseline, over many seeds.

    python -m baselines.reproduce --scenario door_circle --out runs/door_circle
    python -m baselines.reproduce --scenario all --out runs/paper --seeds 20 --gif

Seed 0 gives the figures: ``snapshots.png`` (the paper's panels), ``timeseries.png`` and, with
``--gif``, ``episode.gif``. Every metric is reported for seed 0 and as median [min–max] over seeds
0..seeds−1: a late rearrangement of robots at packing capacity moves one seed's final instant a
lot, so the windowed metrics (the worst of the last 2 s) stand beside the final ones.
Writes ``metrics.json`` (schema of :mod:`baselines.results`) and ``table.md``.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
from tqdm.auto import tqdm

from baselines.analytic import AnalyticController
from baselines.figures import snapshot_figure, timeseries_figure
from baselines.results import fmt, jsonable, statistics, write_gif, write_metrics
from baselines.rollout import frame_stride, run_episode
from swarm_region_env import make
from swarm_region_env.config import ConfigError, parse_set, scenario_names
from swarm_region_env.errors import SwarmRegionError

TABLE_COLUMNS = [
    ("final_max_s", "max‖s‖ at end", "{:.4f}"),
    ("window_max_s", "max‖s‖ last 2 s", "{:.4f}"),
    ("final_max_delta_eps", "max‖Δε‖ at end", "{:.4f}"),
    ("window_max_delta_eps", "max‖Δε‖ last 2 s", "{:.4f}"),
    ("final_fraction_strictly_inside", "strictly inside", "{:.0%}"),
    ("final_fraction_inside", "within 2 cm", "{:.0%}"),
    ("final_min_pair_distance_over_rs", "min dist/(r·s) at end", "{:.2f}"),
    ("min_pair_distance_over_rs", "min dist/(r·s) ever", "{:.2f}"),
    ("peak_force", "peak ‖u‖ (N)", "{:.0f}"),
    ("collisions", "collisions", "{:.0f}"),
    ("wall_contacts", "wall contacts", "{:.0f}"),
    ("last_clear_time", "last clears (s)", "{:.2f}"),
    ("time_to_convergence", "converged (s)", "{:.2f}"),
]
KEYS = [k for k, _, _ in TABLE_COLUMNS]


def episode(scenario: str, seed: int, overrides: dict[str, Any], out: Path | None = None, gif: bool = False,
            progress: bool = False) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """One episode of the analytic baseline: its summary row and, with ``out``, its per-step series
    (figures, and the GIF with ``gif``, are written there)."""
    env = make(scenario, render_mode="rgb_array" if gif else None, **overrides)
    roll = run_episode(env, AnalyticController(), seed=seed, snapshot_times=env.config.snapshots if out else (),
                       gif_every=frame_stride(env) if gif else 0, progress=progress)
    row = {"scenario": scenario, "policy": "analytic", "seed": seed, "num_robots": env.config.num_robots,
           "control_dt": env.config.control_dt, "physics_dt": env.config.physics_dt, **roll.summary,
           "robots_inside_walls_ever": int(np.max(env.episode_metrics.series("robots_inside_walls"))),
           "finite": bool(np.all(np.isfinite(env.positions)))}
    per_step = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        snapshot_figure(roll, out / "snapshots.png", scenario)
        timeseries_figure(roll, out / "timeseries.png", scenario)
        if gif:
            write_gif(roll.frames, out / "episode.gif")
        per_step = {"time": roll.times, **roll.series}
    env.close()
    return jsonable(row), per_step


def _quiet_episode(job: tuple[str, int, dict[str, Any]]) -> dict[str, Any]:
    return episode(*job)[0]


def reproduce(scenario: str, out: Path, seeds: int = 20, gif: bool = False, progress: bool = True,
              workers: int = 2, **overrides: Any) -> list[dict[str, Any]]:
    """One scenario over seeds 0..seeds−1: figures of seed 0 in ``out``, ``metrics.json``; the rows."""
    bar = tqdm(total=seeds, desc=f"reproduce {scenario}", unit="seed", disable=not progress, mininterval=1.0)
    bar.set_postfix_str("seed 0, with its figures")
    first, per_step = episode(scenario, 0, overrides, out, gif, progress)
    bar.update(1)
    rows = [first]
    if seeds > 1:
        jobs = [(scenario, s, overrides) for s in range(1, seeds)]
        bar.set_postfix_str(f"seeds 1–{seeds - 1} on {max(1, workers)} processes")
        with ProcessPoolExecutor(max(1, workers)) as pool:
            for row in pool.map(_quiet_episode, jobs):
                rows.append(row)
                bar.update(1)
    bar.close()
    write_metrics(out / "metrics.json", "reproduce", rows, KEYS, overrides, per_step)
    return rows


def format_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: per scenario the seed-0 row and, over several seeds, the median [min–max] row."""
    head = "| scenario | seeds | " + " | ".join(h for _, h, _ in TABLE_COLUMNS) + " |"
    lines = [head, "|" + "---|" * (len(TABLE_COLUMNS) + 2)]
    for name in dict.fromkeys(r["scenario"] for r in rows):
        group = [r for r in rows if r["scenario"] == name]
        seed0 = next((r for r in group if r["seed"] == 0), group[0])
        lines.append(f"| {name} | seed {seed0['seed']} | " + " | ".join(fmt(seed0.get(k), f) for k, _, f in
                                                                       TABLE_COLUMNS) + " |")
        if len(group) > 1:
            cells = []
            for key, _, spec in TABLE_COLUMNS:
                st = statistics(r.get(key) for r in group)
                cells.append("–" if st["median"] is None else
                             f"{fmt(st['median'], spec)} [{fmt(st['min'], spec)}–{fmt(st['max'], spec)}]")
            lines.append(f"| {name} | {len(group)}: median [min–max] | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def run(scenario: str, out: Path, seeds: int = 20, gif: bool = False, progress: bool = True,
        overrides: dict[str, Any] | None = None) -> str:
    """Reproduce one scenario or ``"all"`` (a sub-folder each); print and write ``table.md``; the table."""
    names = scenario_names(scenario, allow_all=True)
    rows = []
    for name in names:
        folder = out / name if scenario == "all" else out
        rows += reproduce(name, folder, seeds, gif, progress, **(overrides or {}))
        print(f"wrote {folder}/snapshots.png, timeseries.png, metrics.json" + (", episode.gif" if gif else ""))
    table = format_table(rows)
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text(table + "\n")
    return table


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    parser = parser or argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="door_circle", help="a scenario name, or 'all' for the paper's four "
                        "(default door_circle)")
    parser.add_argument("--out", type=Path, default=Path("runs/reproduce"),
                        help="output folder (one sub-folder per scenario with 'all'; default runs/reproduce)")
    parser.add_argument("--seeds", type=int, default=20, help="episodes with seeds 0..SEEDS−1 (default 20; "
                        "seed 0 draws the figures)")
    parser.add_argument("--gif", action="store_true", help="also write episode.gif of seed 0")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="config override, repeatable (e.g. --set substeps=1 --set robot.radius=0.04)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.seeds < 1:
            raise ConfigError(f"--seeds: expected a positive number of episodes, got {args.seeds}")
        print(run(args.scenario, args.out, args.seeds, args.gif, not args.quiet, parse_set(args.set)))
    except SwarmRegionError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
