"""Render each scenario's start and region to PNG (pygame-ce, the environment's own renderer).

    python -m baselines.show --out runs/scenarios [--scenario door_circle] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import imageio.v3 as iio

from swarm_region_env import ConfigError, list_scenarios, make


def show(scenario: str, out: Path, seed: int = 0) -> Path:
    """Write ``out/<scenario>.png``: walls, region and robots at t = 0."""
    out.mkdir(parents=True, exist_ok=True)
    env = make(scenario, render_mode="rgb_array")
    env.reset(seed=seed)
    path = out / f"{scenario}.png"
    iio.imwrite(path, env.render())
    env.close()
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Render scenarios' start states to PNG.")
    parser.add_argument("--scenario", default="all", help="a scenario name or 'all' (default)")
    parser.add_argument("--out", type=Path, default=Path("runs/scenarios"))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    names = list_scenarios() if args.scenario == "all" else [args.scenario]
    try:
        for name in names:
            print(show(name, args.out, args.seed))
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
