"""Reproduce the paper's four simulations with the analytic baseline.

    python -m baselines.reproduce --scenario door_circle --out runs/door_circle
    python -m baselines.reproduce --scenario all --out runs/paper --gif

Writes per scenario: ``snapshots.png`` (the paper's panels), ``timeseries.png``,
``metrics.json`` and, with ``--gif``, ``episode.gif``; prints the metrics table.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import imageio.v3 as iio
import numpy as np

from baselines.analytic import AnalyticController
from baselines.figures import snapshot_figure, timeseries_figure
from baselines.rollout import frame_stride, run_episode
from swarm_region_env import ConfigError, list_scenarios, make

TABLE_COLUMNS = [
    ("final_max_s", "max‖s‖", "{:.4f}"),
    ("final_max_delta_eps", "max‖Δε‖", "{:.4f}"),
    ("final_fraction_strictly_inside", "strictly inside", "{:.0%}"),
    ("final_fraction_inside", "within 2 cm", "{:.0%}"),
    ("final_min_pair_distance_over_rs", "min dist/(r·s)", "{:.2f}"),
    ("peak_force", "peak ‖u‖ (N)", "{:.0f}"),
    ("collisions", "collisions", "{:d}"),
    ("wall_contacts", "wall contacts", "{:d}"),
    ("last_clear_time", "last clears (s)", "{:.2f}"),
    ("time_to_convergence", "converged (s)", "{:.2f}"),
]


def reproduce(scenario: str, out: Path, seed: int = 0, gif: bool = False, progress: bool = True,
              **overrides: Any) -> dict[str, Any]:
    """Run one scenario's full episode with the analytic baseline; write figures and metrics."""
    out.mkdir(parents=True, exist_ok=True)
    env = make(scenario, render_mode="rgb_array" if gif else None, **overrides)
    rollout = run_episode(env, AnalyticController(), seed=seed, snapshot_times=env.config.snapshots,
                          gif_every=frame_stride(env) if gif else 0, progress=progress)
    summary = {"scenario": scenario, "seed": seed, "num_robots": env.config.num_robots,
               "control_dt": env.config.control_dt, "physics_dt": env.config.physics_dt, **rollout.summary}
    summary["robots_inside_walls_ever"] = int(np.max(env.episode_metrics.series("robots_inside_walls")))
    summary["finite"] = bool(np.all(np.isfinite(env.positions)))
    snapshot_figure(rollout, out / "snapshots.png", scenario)
    timeseries_figure(rollout, out / "timeseries.png", scenario)
    if gif:
        write_gif(rollout.frames, out / "episode.gif")
    (out / "metrics.json").write_text(json.dumps(jsonable(summary), indent=2))
    env.close()
    return summary


def write_gif(frames: list[np.ndarray], path: Path, fps: float = 10.0) -> None:
    """Frames (H, W, 3) uint8 to a looping GIF."""
    if frames:
        iio.imwrite(path, np.stack(frames), duration=1000 / fps, loop=0)


def jsonable(d: dict[str, Any]) -> dict[str, Any]:
    """Floats and ints as JSON numbers, nan as null."""
    out = {}
    for k, v in d.items():
        if isinstance(v, (np.floating, float)):
            v = float(v)
            out[k] = None if math.isnan(v) else v
        elif isinstance(v, np.integer):
            out[k] = int(v)
        else:
            out[k] = v
    return out


def markdown_table(first: str, rows: list[tuple[str, dict[str, Any]]],
                   columns: list[tuple[str, str, str]]) -> str:
    """Markdown: a ``first`` column of row names, then (key, header, format) columns; nan/None as –."""
    lines = [f"| {first} | " + " | ".join(c[1] for c in columns) + " |", "|" + "---|" * (len(columns) + 1)]
    for name, values in rows:
        cells = []
        for key, _, fmt in columns:
            v = values.get(key)
            cells.append("–" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def format_table(rows: list[dict[str, Any]]) -> str:
    """Markdown table of the reproduction metrics, one row per scenario."""
    return markdown_table("scenario", [(row["scenario"], row) for row in rows], TABLE_COLUMNS)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--scenario", default="door_circle", help="a scenario name, or 'all' (default door_circle)")
    parser.add_argument("--out", type=Path, default=Path("runs/reproduce"), help="output folder (one sub-folder per "
                        "scenario with 'all')")
    parser.add_argument("--seed", type=int, default=0, help="start-placement seed (default 0)")
    parser.add_argument("--gif", action="store_true", help="also write episode.gif")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="config override, repeatable (e.g. --set substeps=1 --set robot.radius=0.04)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    from baselines.cli import UsageError, parse_set

    try:
        overrides = parse_set(args.set)
        names = list_scenarios() if args.scenario == "all" else [args.scenario]
        if args.scenario != "all" and args.scenario not in list_scenarios():
            raise ConfigError(f"--scenario: unknown scenario {args.scenario!r}; allowed: all, "
                              + ", ".join(list_scenarios()))
        rows = []
        for name in names:
            out = args.out / name if args.scenario == "all" else args.out
            rows.append(reproduce(name, out, args.seed, args.gif, not args.quiet, **overrides))
            print(f"wrote {out}/snapshots.png, timeseries.png, metrics.json" + (", episode.gif" if args.gif else ""))
    except (ConfigError, UsageError, ValueError, FloatingPointError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(format_table(rows))
    if args.scenario == "all":
        (args.out / "table.md").write_text(format_table(rows) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
