"""The region held at half scale: does the controller settle, over many seeds?

    python scripts/held_region.py --seeds 20 --out runs/held     # 4 cases × 20 seeds, two processes

door_circle and door_square with the region held at s = 0.5 for 10 s and no walls, the robots
starting at rest (the default) or moving with the region (``start.velocity: flow``), seeds
0..seeds−1; the analytic controller at the default 2 ms. Prints, per case, the median and the
worst over the seeds of the final max‖s‖, the peak force, the collisions and the final fraction
within 2 cm (the README's held-region claim), and writes rows.json and table.md.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.analytic import AnalyticController
from baselines.results import jsonable
from baselines.rollout import run_episode
from swarm_region_env import make

HELD_HALF = {"motion": {"s1": {"knots": [[0.0, 0.5]]}, "s2": {"knots": [[0.0, 0.5]]}}, "obstacle": {"kind": "none"},
             "duration": 10.0}
CASES = [(s, v) for s in ("door_circle", "door_square") for v in ("rest", "flow")]
KEYS = [("final_max_s", "final max‖s‖", "{:.4f}", max), ("peak_force", "peak ‖u‖ (N)", "{:.0f}", max),
        ("collisions", "collisions", "{:.0f}", max), ("final_fraction_inside", "within 2 cm at end", "{:.0%}", min)]


def episode(job: tuple[str, str, int]) -> dict:
    scenario, velocity, seed = job
    env = make(scenario, **HELD_HALF, start={"velocity": velocity})
    roll = run_episode(env, AnalyticController(), seed=seed)
    return jsonable({"scenario": scenario, "start_velocity": velocity, "seed": seed, **roll.summary})


def table(rows: list[dict], seeds: int) -> str:
    head = "| scenario | start | seeds | " + " | ".join(f"{h} (median, worst)" for _, h, _, _ in KEYS) + " |"
    lines = [head, "|" + "---|" * (len(KEYS) + 3)]
    for scenario, velocity in CASES:
        group = [r for r in rows if r["scenario"] == scenario and r["start_velocity"] == velocity]
        cells = []
        for key, _, fmt, worst in KEYS:
            values = [r[key] for r in group]
            cells.append(f"{fmt.format(float(np.median(values)))}, {fmt.format(worst(values))}")
        lines.append(f"| {scenario} | {velocity} | {len(group)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("runs/held"))
    args = p.parse_args()
    jobs = [(s, v, seed) for s, v in CASES for seed in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(episode, jobs))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "rows.json").write_text(json.dumps(rows, indent=1))
    text = table(rows, args.seeds)
    (args.out / "table.md").write_text(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
