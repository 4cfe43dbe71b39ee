"""Evaluate saved models and built-in policies on the same scenario and seeds.

    swarm-region evaluate --model runs/ppo/model.zip --scenario door_circle --episodes 5 --out runs/eval
    python -m baselines.evaluate --model runs/ppo/model.zip --policy zero --policy random --out runs/eval

The analytic baseline is always the reference row. Writes ``metrics.json`` (per-episode and
mean values under the metrics module's names), ``table.md`` and, with ``--gif``, one GIF per entry.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from baselines.results import jsonable, markdown_table, write_gif
from baselines.rollout import frame_stride, run_episode
from swarm_region_env import make

COLUMNS = [
    ("return_per_robot", "return/robot", "{:.3f}"),
    ("final_fraction_inside", "within 2 cm", "{:.0%}"),
    ("final_fraction_strictly_inside", "strictly inside", "{:.0%}"),
    ("final_min_pair_distance_over_rs", "min dist/(r·s)", "{:.2f}"),
    ("final_max_outside_distance", "max outside (m)", "{:.3f}"),
    ("collisions", "collisions", "{:.1f}"),
    ("wall_contacts", "wall contacts", "{:.1f}"),
    ("effort_integral", "∫‖u‖² dt", "{:.0f}"),
    ("time_to_convergence", "converged (s)", "{:.2f}"),
]


def _policy(entry: str):
    from baselines.cli import make_policy

    return make_policy(entry)


def evaluate(entries: list[str], scenario: str, episodes: int, out: Path, seed: int = 0,
             overrides: dict[str, Any] | None = None, gif: bool = False, progress: bool = True) -> str:
    """Run every entry (model path or built-in name; 'analytic' added first) on seeds seed..seed+episodes-1."""
    out.mkdir(parents=True, exist_ok=True)
    entries = ["analytic", *[e for e in entries if e != "analytic"]]
    results: dict[str, Any] = {}
    for entry in entries:
        episodes_out = []
        for k in range(episodes):
            env = make(scenario, render_mode="rgb_array" if gif and k == 0 else None, **(overrides or {}))
            policy = _policy(entry)
            roll = run_episode(env, policy, seed=seed + k, gif_every=frame_stride(env) if gif and k == 0 else 0,
                               progress=progress)
            row = dict(roll.summary)
            row["return_per_robot"] = float(np.mean(env.episode_returns()))
            row["seed"] = seed + k
            episodes_out.append(jsonable(row))
            if gif and k == 0:
                write_gif(roll.frames, out / f"{_slug(entry)}.gif")
            env.close()
        results[entry] = {"episodes": episodes_out, "mean": _mean(episodes_out)}
    (out / "metrics.json").write_text(json.dumps({"scenario": scenario, "seeds": list(range(seed, seed + episodes)),
                                                  "overrides": overrides or {}, "results": results}, indent=1))
    table = format_table(results)
    (out / "table.md").write_text(table + "\n")
    return table


def _slug(entry: str) -> str:
    return Path(entry).parent.name if entry.endswith(".zip") else entry


def _mean(rows: list[dict[str, Any]]) -> dict[str, float]:
    keys = [k for k, _, _ in COLUMNS]
    out = {}
    for k in keys:
        vals = [r[k] for r in rows if isinstance(r.get(k), (int, float))]
        out[k] = float(np.mean(vals)) if vals else float("nan")
    return out


def format_table(results: dict[str, Any]) -> str:
    """Markdown: one row per policy, means over the episodes."""
    return markdown_table("policy", [(_slug(entry), res["mean"]) for entry, res in results.items()], COLUMNS)
