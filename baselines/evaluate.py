"""Evaluate saved models and the reference policies on one task and the same held-out seeds.

    swarm-region evaluate --model runs/l1/ppo/seed0/model.zip --episodes 20 --seed 1000 --out runs/l1/ppo/seed0/eval
    swarm-region evaluate --scenario door_circle --policy zero --episodes 5 --out runs/eval

The task (scenario and the overrides that define it) comes from the models' saved configs, or from
``--scenario``. Rows, one per (policy, episode), all on seeds seed..seed+episodes−1: ``analytic`` (the
paper's controller on the paper's interface at its 2 ms period), ``analytic@<period>`` (the same at
the task's control period, when that differs), the ``--policy`` names (analytic-velocity, zero,
random) and each model. Every row has the primary score ``time_avg_fraction_in_formation`` and
``time_avg_fraction_inside`` beside it.
Writes ``metrics.json`` (:mod:`baselines.results`' schema; a ``policy`` name per row) and ``table.md``.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from baselines.learned import LearnedPolicy
from baselines.policies import make_policy
from baselines.results import markdown_table, median, write_gif, write_metrics
from baselines.rollout import frame_stride, run_episode
from baselines.splits import split_of
from baselines.tuned import TUNED, available, read_tuned
from swarm_region_env import SwarmRegionEnv
from swarm_region_env.config import ConfigError, SwarmConfig, load_config

COLUMNS = [
    ("formation_score", "formation score", "{:.3f}"),
    ("time_avg_fraction_in_formation", "time-avg in formation (0.9)", "{:.3f}"),
    ("time_avg_fraction_inside", "time-avg within 2 cm", "{:.3f}"),
    ("final_fraction_inside", "within 2 cm at end", "{:.0%}"),
    ("min_pair_distance_over_rs", "min dist/(r·s)", "{:.2f}"),
    ("collisions_per_robot", "collisions/robot", "{:.2f}"),
    ("lost_per_robot", "lost/robot", "{:.2f}"),
    ("wall_contacts", "wall contacts", "{:.1f}"),
    ("paper_return_per_robot", "paper return/robot", "{:.4g}"),
    ("return_per_robot", "own return/robot", "{:.4g}"),
]
KEYS = [k for k, _, _ in COLUMNS]
PAPER_PERIOD = {"physics_dt": 0.002, "substeps": 1}
PAPER_POLICIES = ("analytic", "analytic-tuned")  # they run on the paper's interface at its period


def analytic_config(task: SwarmConfig, period: dict[str, Any] | None) -> SwarmConfig:
    """The task for the analytic controller: the paper's interface and force actions, at ``period``
    (physics_dt, substeps) or the task's own."""
    data = task.model_dump()
    data.update(interface="paper", action={**data["action"], "kind": "force"}, **(period or {}))
    return load_config(None, config=data)


def entries(task: SwarmConfig, models: list[str], policies: list[str], analytic: bool = True
            ) -> list[tuple[str, str, SwarmConfig]]:
    """(row name, policy spec, config) for every row of the evaluation, the analytic ones first."""
    rows = []
    if analytic:
        paper = analytic_config(task, PAPER_PERIOD)
        rows.append(("analytic", "analytic", paper))
        if "analytic-tuned" in available(task.name, task.num_robots):
            rows.append(("analytic-tuned", "analytic-tuned", paper))
        if task.control_dt != paper.control_dt or task.physics_dt != paper.physics_dt:
            rows.append((f"analytic@{task.control_dt * 1000:g}ms", "analytic", analytic_config(task, None)))
    for name in policies:
        if name in [row[0] for row in rows]:
            continue
        if name in TUNED and name not in available(task.name, task.num_robots):
            read_tuned(task.name, task.num_robots, TUNED[name])  # the error that says how to tune them
        rows.append((name, name, analytic_config(task, PAPER_PERIOD) if name in PAPER_POLICIES else task))
    for path in models:
        rows.append((LearnedPolicy.files(path)[2], path, task))
    return rows


def episode(job: tuple[str, str, dict[str, Any], int, str | None]) -> dict[str, Any]:
    """One evaluation episode; ``job`` = (row name, policy spec, config dump, seed, GIF path or None)."""
    name, spec, config, seed, gif = job
    env = SwarmRegionEnv(None, config=config, render_mode="rgb_array" if gif else None)
    policy = make_policy(spec)
    roll = run_episode(env, policy, seed=seed, gif_every=frame_stride(env) if gif else 0)
    if gif:
        write_gif(roll.frames, Path(gif))
    env.close()
    return episode_row(env.config, name, seed, roll.summary)


def episode_row(cfg: SwarmConfig, policy: str, seed: int, summary: dict[str, Any]) -> dict[str, Any]:
    """One evaluation JSON row: what ran (scenario, policy, seed, size, period, interface, action) and
    the episode's summary."""
    return {"scenario": cfg.name, "policy": policy, "seed": seed, "split": split_of(seed), "num_robots": cfg.num_robots,
            "control_dt": cfg.control_dt, "interface": cfg.interface.name, "action": cfg.action.kind, **summary}


def evaluate(models: list[str], policies: list[str], scenario: str | None, episodes: int, out: Path,
             seed: int = 1000, overrides: dict[str, Any] | None = None, gif: bool = False, workers: int = 1,
             analytic: bool = True) -> list[dict[str, Any]]:
    """Run every row on seeds seed..seed+episodes−1; write ``metrics.json`` and ``table.md``; the episode rows.
    ``analytic=False`` leaves the analytic rows out (a batch that evaluated them once already)."""
    if episodes < 1:
        raise ConfigError(f"--episodes: expected at least 1 episode, got {episodes}")
    overrides = overrides or {}
    if models:
        tasks = [LearnedPolicy.load(m).train_config for m in models]
        names = {t.get("scenario") for t in tasks}
        if scenario is None and len(names) > 1:
            raise ConfigError(f"--model: the models were trained on different scenarios {sorted(names)}; "
                              "evaluate them separately or give --scenario")
        task = load_config(scenario or tasks[0].get("scenario"), **{**tasks[0].get("env", {}), **overrides})
    else:
        task = load_config(scenario or "door_circle", **overrides)
    out.mkdir(parents=True, exist_ok=True)
    jobs = [(name, spec, cfg.model_dump(), seed + k, str(out / f"{name}.gif") if gif and k == 0 else None)
            for name, spec, cfg in entries(task, models, policies, analytic) for k in range(episodes)]
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            rows = list(pool.map(episode, jobs))
    else:
        rows = [episode(job) for job in jobs]
    write_metrics(out / "metrics.json", "evaluate", rows, KEYS, overrides)
    (out / "table.md").write_text(format_table(rows) + "\n")
    return rows


def format_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: one row per policy, the median over its episodes."""
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    values = [(p, {k: median(r.get(k) for r in rows if r["policy"] == p) for k in KEYS})
              for p in policies]
    return markdown_table("policy (median of episodes)", values, COLUMNS)
