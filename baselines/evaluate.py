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

from tqdm.auto import tqdm

from baselines.analytic import PAPER_PERIOD, analytic_config
from baselines.external import CallablePolicy, Outside, is_external, load_policy
from baselines.learned import LearnedPolicy
from baselines.policies import POLICIES, make_policy
from baselines.policy import Policy
from baselines.results import markdown_table, median, write_gif, write_metrics
from baselines.rollout import frame_stride, run_episode
from baselines.splits import split_of, split_seeds
from baselines.tuned import TUNED, available, read_tuned
from swarm_region_env import SwarmRegionEnv
from swarm_region_env.config import ConfigError, SwarmConfig, load_config
from swarm_region_env.errors import UsageError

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
PAPER_POLICIES = ("analytic", "analytic-tuned")  # they run on the paper's interface at its period


def level_period_row(task: SwarmConfig) -> str:
    """The row name of the controller tuned at the task's own period: ``analytic-tuned@<ms>ms``."""
    return f"analytic-tuned@{task.control_dt * 1000:g}ms"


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
            if "analytic-tuned@level" in available(task.name, task.num_robots):
                rows.append((level_period_row(task), "analytic-tuned@level", analytic_config(task, None)))
    for name in policies:
        if name in [row[0] for row in rows] or name in [row[1] for row in rows]:
            continue
        if name in TUNED and name not in available(task.name, task.num_robots):
            read_tuned(task.name, task.num_robots, TUNED[name])  # the error that says how to tune them
        if name == "analytic-tuned@level":
            rows.append((level_period_row(task), name, analytic_config(task, None)))
            continue
        rows.append((name, name, analytic_config(task, PAPER_PERIOD) if name in PAPER_POLICIES else task))
    for path in models:
        rows.append((LearnedPolicy.files(path)[2], path, task))
    return rows


def episode(job: tuple[str, Any, dict[str, Any], int, str | None]) -> dict[str, Any]:
    """One evaluation episode; ``job`` = (row name, policy spec or Policy, config dump, seed, GIF path or None)."""
    name, spec, config, seed, gif = job
    env = SwarmRegionEnv(None, config=config, render_mode="rgb_array" if gif else None)
    policy = spec if isinstance(spec, Policy) else make_policy(spec)
    roll = run_episode(env, policy, seed=seed, gif_every=frame_stride(env) if gif else 0)
    if gif:
        write_gif(roll.frames, Path(gif))
    env.close()
    row = episode_row(env.config, name, seed, roll.summary)
    if isinstance(spec, Policy) or is_external(spec):
        row["external"] = True
    return row


def episode_row(cfg: SwarmConfig, policy: str, seed: int, summary: dict[str, Any]) -> dict[str, Any]:
    """One evaluation JSON row: what ran (scenario, policy, seed, size, period, interface, action) and
    the episode's summary."""
    return {"scenario": cfg.name, "policy": policy, "seed": seed, "split": split_of(seed), "num_robots": cfg.num_robots,
            "control_dt": cfg.control_dt, "interface": cfg.interface.name, "action": cfg.action.kind, **summary}


def evaluate(models: list[str], policies: list[str], scenario: str | None, episodes: int, out: Path,
             seed: int = 1000, overrides: dict[str, Any] | None = None, gif: bool = False, workers: int = 1,
             analytic: bool = True, outside: Outside | None = None, progress: bool = False) -> list[dict[str, Any]]:
    """Run every row on seeds seed..seed+episodes−1; write ``metrics.json`` and ``table.md``; the episode rows.
    ``analytic=False`` leaves the analytic rows out (a batch that evaluated them once already). ``policies``
    may name outside policies (``MODULE:ATTR``, ``file.py:ATTR``, a torch module ``.pt``;
    :mod:`baselines.external`), and ``outside`` (:class:`~baselines.external.Outside`) adds :class:`Policy`
    objects (run in this process), names the one outside row and states their budget: their rows are
    marked ``external`` and carry ``agent_steps`` and ``expert_labels`` as their authors state them."""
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
    outside = outside or Outside()
    specs, external, name = [p for p in policies if is_external(p)], outside.policies, outside.name
    if name is not None and len(specs) + len(external) != 1:
        raise UsageError(f"--name: names one outside policy, got {len(specs) + len(external)}")
    listed = entries(task, models, [p for p in policies if not is_external(p)], analytic)
    own = [row for row, _, _ in listed]
    listed += [(load_policy(p, name).name, p, task) for p in specs] + [(p.name, p, task) for p in external]
    names = [row for row, _, _ in listed]
    for row in names[len(own):]:
        if row in POLICIES or row in own or names.count(row) > 1:
            raise UsageError(f"--name: the row name {row!r} is taken (a built-in policy or another row); name the "
                             "outside policy with --name")
    jobs = [(row, spec, cfg.model_dump(), seed + k, str(out / f"{row}.gif") if gif and k == 0 else None)
            for row, spec, cfg in listed for k in range(episodes)]
    bar = tqdm(total=len(jobs), desc=f"evaluate {task.name} N={task.num_robots}", unit="episode",
               disable=not progress, mininterval=1.0)
    if workers > 1 and not external:
        with ProcessPoolExecutor(workers) as pool:
            rows = []
            for row in pool.map(episode, jobs):
                rows.append(row)
                bar.update(1)
    else:
        rows = []
        for job in jobs:
            rows.append(episode(job))
            bar.set_postfix_str(job[0])
            bar.update(1)
    bar.close()
    for row in rows:
        if row.get("external"):
            row.update(outside.budget())
    write_metrics(out / "metrics.json", "evaluate", rows, KEYS, overrides)
    (out / "table.md").write_text(format_table(rows) + "\n")
    return rows


def format_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: one row per policy, the median over its episodes."""
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    values = [(p, {k: median(r.get(k) for r in rows if r["policy"] == p) for k in KEYS})
              for p in policies]
    return markdown_table("policy (median of episodes)", values, COLUMNS)


def evaluate_policy(policy: Policy | Any, scenario: str, num_robots: int | None = None, split: str = "test",
                    episodes: int | None = None, name: str | None = None, out: Path | None = None,
                    agent_steps: int | None = None, expert_labels: int | None = None,
                    overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Evaluate any policy on a level at ``num_robots`` over a seed split and return its row in
    ``leaderboard.json``'s schema (one run: every metric as ``{iqm, ci_low, ci_high, worst, tail}`` over the
    episodes), marked ``external``.

    Args:
        policy: a :class:`Policy`, a callable ``observations (N, D) float32 → actions (N, 2)``, or a spec for
            :func:`load_policy`.
        split: ``test`` (1000–1019) for a final row, ``validation`` (500–599) for every choice before it.
        episodes: the first this many seeds of the split (all by default).
        out: where to write the evaluation's ``metrics.json`` (a folder ``swarm-region leaderboard`` reads);
            None writes nothing.
        agent_steps, expert_labels: the budget to state with the row (environment agent-steps, labels of
            an expert), as the board's own rows do.
    """
    import tempfile

    from baselines.leaderboard import aggregate, collect

    seeds = split_seeds(split, episodes)
    if isinstance(policy, str):
        policy = load_policy(policy, name)
    elif not isinstance(policy, Policy):
        policy = CallablePolicy(policy, name or getattr(policy, "__name__", "external"))
    elif name is not None:
        policy.name = name
    overrides = {**(overrides or {}), **({} if num_robots is None else {"num_robots": num_robots})}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(out) if out is not None else Path(tmp) / "eval"
        evaluate([], [], scenario, len(seeds), folder, seed=seeds[0], overrides=overrides, analytic=False,
                 outside=Outside([policy], agent_steps=agent_steps, expert_labels=expert_labels))
        rows = collect(folder)
    entries = [e for e in aggregate(rows) if e["policy"] == policy.name]
    return entries[0]
