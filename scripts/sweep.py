"""Long-run sweep: the four scenarios × many seeds × full duration with the analytic baseline,
plus one 1,000-robot episode (door_circle with ``scale_geometry``). Not part of the quick tests (a
two-seed, short slice is).

    python scripts/sweep.py --seeds 20 --out runs/sweep                  # a few minutes on 2 cores
    python scripts/sweep.py --seeds 20 --derive-bounds                   # prints baselines/bounds.py's values
    python scripts/sweep.py --seeds 2 --duration 2 --no-large            # the CI slice

Checks per episode: no NaN, no robot centre inside a wall, and the bounds of baselines/bounds.py
(full-length default episodes only). Writes summary.json and table.md.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.analytic import AnalyticController
from baselines.bounds import BOUNDS
from baselines.results import jsonable
from baselines.rollout import run_episode
from swarm_region_env import list_scenarios, make


def episode(args: tuple[str, int, float | None, dict]) -> dict:
    scenario, seed, duration, overrides = args
    kw = dict(overrides)
    if duration is not None:
        kw["duration"] = duration
    env = make(scenario, **kw)
    try:
        roll = run_episode(env, AnalyticController(), seed=seed)
        row = {"scenario": scenario, "seed": seed, "num_robots": env.config.num_robots, **roll.summary,
               "nan": bool(not np.all(np.isfinite(env.positions))),
               "inside_walls": int(env.episode_metrics.series("robots_inside_walls").max())}
    except FloatingPointError as err:
        row = {"scenario": scenario, "seed": seed, "nan": True, "error": str(err)}
    if duration is None and not overrides and scenario in BOUNDS and not row["nan"]:
        row["bounds_missed"] = BOUNDS[scenario].check(row)
        row["within_bounds"] = not row["bounds_missed"]
    return jsonable(row)


def _up(x: float) -> float:
    """Two significant digits, rounded up."""
    if x <= 0:
        return 0.0
    e = math.floor(math.log10(x)) - 1
    return math.ceil(x / 10**e - 1e-9) * 10**e


def derive_bounds(rows: list[dict]) -> str:
    """baselines/bounds.py's BOUNDS from the seeds' worst values (its docstring gives the rule)."""
    lines = ["BOUNDS: dict[str, Bounds] = {"]
    for name in sorted({r["scenario"] for r in rows if r.get("num_robots", 100) <= 100}):
        rs = [r for r in rows if r["scenario"] == name and not r["nan"] and r.get("num_robots", 100) <= 100]
        worst = {k: [r[k] for r in rs] for k in ("window_max_s", "window_max_delta_eps", "final_fraction_inside",
                                                "final_fraction_strictly_inside", "final_min_pair_distance_over_rs",
                                                "min_pair_distance_over_rs", "wall_contacts", "peak_force")}
        values = [_up(1.25 * max(worst["window_max_s"])), _up(1.25 * max(worst["window_max_delta_eps"])),
                  round(min(worst["final_fraction_inside"]) - 0.05, 2),
                  round(min(worst["final_fraction_strictly_inside"]) - 0.05, 2),
                  round(min(worst["final_min_pair_distance_over_rs"]) - 0.05, 2),
                  round(min(worst["min_pair_distance_over_rs"]) - 0.05, 2), int(max(worst["wall_contacts"])) + 1,
                  _up(1.25 * max(worst["peak_force"]))]
        lines.append(f'    "{name}": Bounds({", ".join(f"{v:g}" for v in values)}),  # {len(rs)} seeds')
    return "\n".join([*lines, "}"])


def summarise(rows: list[dict]) -> str:
    lines = ["| scenario | episodes | NaN | inside walls | collisions | within bounds "
             "| max‖s‖ last 2 s (median, worst) | min dist/(r·s) at end (worst) | min dist/(r·s) ever (worst) "
             "| within 2 cm (worst) "
             "| wall contacts (total) |", "|" + "---|" * 11]
    for name in sorted({r["scenario"] for r in rows}):
        rs = [r for r in rows if r["scenario"] == name and r.get("num_robots", 100) <= 100]
        if not rs:
            continue
        ok = [r for r in rs if not r["nan"]]
        bounds = [r["within_bounds"] for r in ok if "within_bounds" in r]
        window = [r["window_max_s"] for r in ok]
        lines.append(
            f"| {name} | {len(rs)} | {sum(r['nan'] for r in rs)} | {sum(r.get('inside_walls', 0) for r in ok)} | "
            f"{sum(r['collisions'] for r in ok)} | "
            f"{(str(sum(bounds)) + '/' + str(len(bounds))) if bounds else '–'} | {np.median(window):.4f}, "
            f"{max(window):.4f} | {min(r['final_min_pair_distance_over_rs'] for r in ok):.2f} | "
            f"{min(r['min_pair_distance_over_rs'] for r in ok):.2f} | "
            f"{min(r['final_fraction_inside'] for r in ok):.0%} | {sum(r['wall_contacts'] for r in ok)} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--duration", type=float, default=None, help="shorten every episode to this many s")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--no-large", action="store_true", help="skip the 1,000-robot episode")
    p.add_argument("--derive-bounds", action="store_true", help="print baselines/bounds.py's BOUNDS from this run")
    p.add_argument("--out", type=Path, default=Path("runs/sweep"))
    args = p.parse_args(argv)
    jobs = [(s, seed, args.duration, {}) for s in list_scenarios("paper") for seed in range(args.seeds)]
    if not args.no_large:
        # 1,000 robots in a circle scaled to the same density (radius 1.5·√10 m), no walls.
        jobs.append(("door_circle", 0, args.duration, {"num_robots": 1000, "scale_geometry": True}))
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(episode, jobs))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "summary.json").write_text(json.dumps(rows, indent=1))
    table = summarise(rows)
    large = [r for r in rows if r.get("num_robots", 0) == 1000]
    if large:
        r = large[0]
        table += (f"\n\n1,000 robots (door_circle with scale_geometry: region, door and path ×√10): "
                  f"completed={not r['nan']}, final max‖s‖ = {r.get('final_max_s', float('nan')):.4f}, "
                  f"within 2 cm {r.get('final_fraction_inside', 0):.0%}, collisions {r.get('collisions')}, "
                  f"wall contacts {r.get('wall_contacts')}, min dist/(r·s) at the end "
                  f"{r.get('final_min_pair_distance_over_rs', float('nan')):.2f}")
    (args.out / "table.md").write_text(table + "\n")
    print(table)
    if args.derive_bounds:
        print("\n" + derive_bounds([r for r in rows if "within_bounds" in r or r["nan"]]))
    bad = [r for r in rows if r["nan"] or r.get("inside_walls", 0) or r.get("within_bounds") is False]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
