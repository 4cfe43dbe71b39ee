"""Which control period keeps the paper's behaviour: the analytic baseline on the four scenarios
over many seeds at control periods of 1, 2, 5 and 10 ms, each two ways: the force held over
1 ms physics steps (``substeps``), and one physics step per control period.

    python scripts/control_periods.py --seeds 20 --out runs/control_periods     # about 25 min on 2 cores

Per variant and scenario: collisions, wall contacts, the worst final fraction within 2 cm, the
worst min distance / (r·s) over the episodes, the worst of the windowed max‖s‖ and max‖Δε‖ (the
maximum over each episode's last 2 s), the peak force; and per variant the gap between the
measured ΔV and ∫ eq. 20 in free space (the setup of tests/test_controller.py). Writes rows.json
and table.md.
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
from baselines.theorem import lyapunov_series
from swarm_region_env import list_scenarios, make

# (label, physics_dt, substeps)
VARIANTS = [
    ("1 ms", 1e-3, 1),
    ("2 ms, held over 1 ms steps", 1e-3, 2),
    ("2 ms", 2e-3, 1),
    ("5 ms, held over 1 ms steps", 1e-3, 5),
    ("5 ms", 5e-3, 1),
    ("10 ms, held over 1 ms steps", 1e-3, 10),
    ("10 ms", 1e-2, 1),
]


def episode(job: tuple[str, int, float, int]) -> dict:
    scenario, seed, dt, substeps = job
    env = make(scenario, physics_dt=dt, substeps=substeps)
    row = {"scenario": scenario, "seed": seed, "physics_dt": dt, "substeps": substeps}
    try:
        roll = run_episode(env, AnalyticController(), seed=seed)
        row.update(roll.summary, nan=False,
                   inside_walls=int(env.episode_metrics.series("robots_inside_walls").max()))
    except FloatingPointError as err:
        row.update(nan=True, error=str(err))
    return jsonable(row)


def lyapunov_gap(dt: float, substeps: int) -> dict:
    """ΔV against ∫ eq. 20 in free space (see :mod:`baselines.theorem`)."""
    series = lyapunov_series(dt, substeps)
    return {"gap": series.gap, "monotone": series.monotone}


def summarise(rows: list[dict], gaps: dict[str, dict]) -> str:
    head = ("| control period | ΔV vs ∫ eq. 20 | scenario | episodes | NaN | collisions | wall contacts "
            "| within 2 cm (worst) | min dist/(r·s) (worst) | window max‖s‖ (median, worst) "
            "| window max‖Δε‖ (median, worst) | peak ‖u‖ N (worst) |")
    lines = [head, "|" + "---|" * 12]
    for label, dt, sub in VARIANTS:
        gap = gaps[label]
        for name in sorted({r["scenario"] for r in rows}):
            rs = [r for r in rows if r["scenario"] == name and r["physics_dt"] == dt and r["substeps"] == sub]
            if not rs:
                continue
            ok = [r for r in rs if not r["nan"]]
            cells = [label, f"{gap['gap']:+.2%}{'' if gap['monotone'] else ' (V rises)'}", name, str(len(rs)),
                     str(len(rs) - len(ok))]
            if ok:
                ws, we = [r["window_max_s"] for r in ok], [r["window_max_delta_eps"] for r in ok]
                cells += [f"{sum(r['collisions'] for r in ok)} ({sum(r['collisions'] > 0 for r in ok)} ep.)",
                          str(sum(r["wall_contacts"] for r in ok)),
                          f"{min(r['final_fraction_inside'] for r in ok):.0%}",
                          f"{min(r['min_pair_distance_over_rs'] for r in ok):.2f}",
                          f"{np.median(ws):.4f}, {max(ws):.4f}", f"{np.median(we):.4f}, {max(we):.4f}",
                          f"{max(r['peak_force'] for r in ok):.0f}"]
            else:
                cells += ["–"] * 7
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--scenarios", nargs="+", default=None)
    p.add_argument("--out", type=Path, default=Path("runs/control_periods"))
    args = p.parse_args(argv)
    scenarios = args.scenarios or list_scenarios("paper")
    jobs = [(s, seed, dt, sub) for _, dt, sub in VARIANTS for s in scenarios for seed in range(args.seeds)]
    with ProcessPoolExecutor(args.workers) as pool:
        gaps = dict(zip([v[0] for v in VARIANTS], pool.map(lyapunov_gap, [v[1] for v in VARIANTS],
                                                            [v[2] for v in VARIANTS]), strict=True))
        rows = list(pool.map(episode, jobs, chunksize=4))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "rows.json").write_text(json.dumps({"gaps": gaps, "rows": rows}, indent=1))
    table = summarise(rows, gaps)
    (args.out / "table.md").write_text(table + "\n")
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
