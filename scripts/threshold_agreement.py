"""Do the score's spacing thresholds rank the policies alike? Spearman's ρ between them, on one split's rows.

    python scripts/threshold_agreement.py docs/leaderboard/review/leaderboard.json --split validation

Per level at N = ``--num-robots``, over the rows of ``--split`` (one per policy; the collision-bounded picks
and the tuned velocity field, which repeat a row, left out): ρ between the 1.00 r·s term and the mean of the
0.80–0.95 ones, the smallest ρ between two of those four, and ρ between the score and that mean. What a
choice of the score's thresholds is read from (docs/benchmark.md), on validation seeds.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from swarm_region_env.metrics import SCORE_KEYS

KEYS = [f"time_avg_{k}" for k in SCORE_KEYS]  # 0.80, 0.85, 0.90, 0.95, 1.00 r·s
REPEATS = ("-pick-c1", "analytic-velocity-tuned")  # rows that repeat another's policy or its numbers


def agreement(rows: list[dict], split: str, n: int) -> dict[str, dict[str, float]]:
    out = {}
    for level in sorted({r["scenario"] for r in rows}):
        chosen = [r for r in rows if r["split"] == split and r["scenario"] == level and r["eval_num_robots"] == n
                  and not any(r["policy"].endswith(x) or r["policy"] == x for x in REPEATS)]
        if len(chosen) < 3:
            continue
        values = np.array([[r[k]["iqm"] for k in KEYS] for r in chosen])
        rest = values[:, :4].mean(axis=1)
        pairs = [spearmanr(values[:, i], values[:, j]).statistic for i in range(4) for j in range(i + 1, 4)]
        score = np.array([r["formation_score"]["iqm"] for r in chosen])
        out[level] = {"policies": len(chosen), "rho_100_vs_80_95": float(spearmanr(values[:, 4], rest).statistic),
                      "min_rho_within_80_95": float(min(pairs)),
                      "rho_score_vs_80_95": float(spearmanr(score, rest).statistic)}
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("board", type=Path, help="a leaderboard.json")
    p.add_argument("--split", choices=("validation", "test"), default="validation")
    p.add_argument("--num-robots", type=int, default=100)
    args = p.parse_args(argv)
    for level, a in agreement(json.loads(args.board.read_text()), args.split, args.num_robots).items():
        print(f"{level}: {a['policies']} policies; rho(1.00, mean 0.80-0.95) = {a['rho_100_vs_80_95']:+.2f}; "
              f"smallest rho between two of 0.80-0.95 = {a['min_rho_within_80_95']:+.2f}; "
              f"rho(score, mean 0.80-0.95) = {a['rho_score_vs_80_95']:+.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
