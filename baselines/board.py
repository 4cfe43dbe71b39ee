"""The leaderboard written out: tables, ``leaderboard.json`` and its figures (learning curves, the transfer
heat-map, performance profiles) from the rows of :mod:`baselines.leaderboard`.

    swarm-region leaderboard --runs runs/leaderboard --out docs/leaderboard
"""

from __future__ import annotations

import itertools
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from baselines.leaderboard import (
    CURVE_METRIC,
    PRIMARY,
    aggregate,
    collect,
    curves,
    iqm_interval,
    is_reference,
    read_ceilings,
    transfer_matrix,
)
from baselines.results import jsonable
from baselines.tables import headline, parts_table, ranking_table, table, transfer_table
from swarm_region_env.errors import UsageError


def plot_curves(found: dict, path: Path, bins: int = 25) -> None:
    """Learning curves: per (scenario, algo), the IQM over runs of the binned training metric, 95 % band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenarios = sorted({s for s, _ in found})
    fig, axes = plt.subplots(1, max(1, len(scenarios)), figsize=(4.2 * max(1, len(scenarios)), 3.4), squeeze=False)
    for ax, scenario in zip(axes[0], scenarios, strict=True):
        for (s, algo), per_run in sorted(found.items()):
            if s != scenario:
                continue
            t_max = max(t.max() for t, _ in per_run)
            edges = np.linspace(0, t_max, bins + 1)
            centres, est, lo, hi = [], [], [], []
            for a, b in itertools.pairwise(edges):
                scores = [v[(t > a) & (t <= b)].mean() for t, v in per_run if np.any((t > a) & (t <= b))]
                if scores:
                    e, low, high = iqm_interval(np.array(scores), reps=500)
                    centres.append(0.5 * (a + b))
                    est.append(e)
                    lo.append(low)
                    hi.append(high)
            # marked points where a run logs few training episodes (a residual run of 1 M steps logs one batch)
            ax.plot(centres, est, marker="o" if len(centres) < 5 else None, markersize=4,
                    label=f"{algo} ({len(per_run)} seed{'s' if len(per_run) != 1 else ''})")
            ax.fill_between(centres, lo, hi, alpha=0.25)
        ax.set_title(scenario, fontsize=9)
        ax.set_xlabel("agent-steps", fontsize=8)
        ax.set_ylabel(f"{CURVE_METRIC} (training episodes)", fontsize=8)
        ax.set_ylim(0, 1.02)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_transfer(entries: list[dict[str, Any]], scenarios: list[str], path: Path) -> None:
    """Heat-maps of :func:`transfer_matrix`, one per scenario, each cell the IQM formation score."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # one heat-map above the other, each as tall as its rows, so that long row labels never overlap
    matrices = [transfer_matrix(entries, scenario) for scenario in scenarios]
    heights = [max(1, len(rows)) for rows, _, _ in matrices]
    fig, axes = plt.subplots(len(scenarios), 1, figsize=(6.4, 0.32 * sum(heights) + 1.1 * len(scenarios)),
                             squeeze=False, gridspec_kw={"height_ratios": heights, "hspace": 0.5})
    for ax, scenario, (rows, sizes, values) in zip(axes[:, 0], scenarios, matrices, strict=True):
        im = ax.imshow(values, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(sizes)), [str(n) for n in sizes], fontsize=8)
        ax.set_yticks(range(len(rows)), [f"{p}, N={n}" for p, n in rows], fontsize=8)
        for i in range(len(rows)):
            for j in range(len(sizes)):
                if np.isfinite(values[i, j]):
                    ax.text(j, i, f"{values[i, j]:.2f}", ha="center", va="center", fontsize=7,
                            color="white" if values[i, j] < 0.6 else "black")
        ax.set_xlabel("evaluated at N", fontsize=8)
        ax.set_title(f"{scenario}: in formation (IQM)", fontsize=9)
    fig.colorbar(im, ax=axes[:, 0].tolist(), shrink=0.6)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_profiles(rows: list[dict[str, Any]], scenarios: list[str], n: int, path: Path) -> list[str]:
    """rliable's performance profiles of the formation score over the ``scenarios`` at N = ``n``: for each
    policy trained at n, at its largest budget (and the analytic controller), the fraction of runs
    (episodes, for references) scoring above τ, with 95 % bootstrap bands. Returns the policies drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rliable import library as rly
    from rliable import plot_utils

    per: dict[str, dict[str, dict[str, list[float]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    budget: dict[str, int] = defaultdict(int)  # each family at its largest budget (the rows' equal one)
    for r in rows:
        if r["num_robots"] == n and r.get("train_num_robots") == n and r.get("agent_steps"):
            budget[r["algo"]] = max(budget[r["algo"]], int(r["agent_steps"]))
    for r in rows:
        if r["num_robots"] != n or r["scenario"] not in scenarios or r.get(PRIMARY) is None:
            continue
        if not is_reference(r["algo"]) and (r.get("train_num_robots") != n or
                                             (r.get("agent_steps") or 0) != budget[r["algo"]]):
            continue
        if is_reference(r["algo"]) and r["algo"] != "analytic":
            continue
        unit = f"seed{r['seed']}" if is_reference(r["algo"]) else r["run"]
        per[r["algo"]][r["scenario"]][unit].append(r[PRIMARY])
    scores = {}
    for policy, tasks in per.items():
        if set(tasks) != set(scenarios):
            continue  # a profile needs every task
        runs = min(len(u) for u in tasks.values())
        scores[policy] = np.array([[np.mean(v) for v in list(tasks[s].values())[:runs]] for s in scenarios]).T
    if not scores:
        return []
    taus = np.linspace(0.0, 1.0, 101)
    saved = np.random.get_state()
    np.random.seed(0)
    try:
        profiles, cis = rly.create_performance_profile(scores, taus, reps=500)
    finally:
        np.random.set_state(saved)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    plot_utils.plot_performance_profiles(profiles, taus, performance_profile_cis=cis, ax=ax,
                                         xlabel="time-avg in formation (τ)",
                                         ylabel="fraction of runs scoring > τ")
    ax.set_title(f"performance profiles at N = {n}: {', '.join(scenarios)}", fontsize=9)
    # rliable draws one line per policy, in the dict's order (and a band each, which the legend skips)
    for line, name in zip(ax.get_lines(), profiles, strict=False):
        line.set_label(f"{name} ({scores[name].shape[0]} runs)" if not is_reference(name) else
                       f"{name} ({scores[name].shape[0]} episodes)")
    ax.legend(handles=ax.get_lines()[:len(profiles)], fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return sorted(scores)


def build(runs: Path, out: Path, progress: bool = False) -> str:
    """Collect, aggregate, write the tables (all rows, and one per evaluation size), JSON and curves;
    return the table of all rows."""
    say = print if progress else (lambda *_a, **_k: None)
    say(f"leaderboard: reading the evaluations under {runs}", flush=True)
    rows = collect(runs)
    if not rows:
        raise UsageError(f"--runs: no evaluation metrics.json under {runs} (run swarm-region evaluate first)")
    say(f"leaderboard: {len(rows)} episodes", flush=True)
    entries = aggregate(rows, progress)
    out.mkdir(parents=True, exist_ok=True)
    ceilings = read_ceilings(runs, out)
    text = table(entries, ceilings=ceilings)
    (out / "leaderboard.md").write_text(text + "\n")
    for n in sorted({e["eval_num_robots"] for e in entries}):
        (out / f"leaderboard_n{n}.md").write_text(table(entries, n, ceilings=ceilings) + "\n")
        (out / f"headline_n{n}.md").write_text(headline(entries, n, ceilings) + "\n")
        (out / f"parts_n{n}.md").write_text(parts_table(entries, n) + "\n")
        if any(e["split"] == "validation" and e["eval_num_robots"] == n for e in entries):  # what choices read
            (out / f"parts_n{n}_validation.md").write_text(parts_table(entries, n, "validation") + "\n")
        (out / f"ranking_n{n}.md").write_text(ranking_table(entries, n) + "\n")
    (out / "leaderboard.json").write_text(json.dumps(jsonable(entries), indent=1))
    mixed = sorted({e["scenario"] for e in entries if e["train_num_robots"] == "mixed"})
    if mixed:
        (out / "transfer.md").write_text("\n\n".join(transfer_table(entries, s) for s in mixed) + "\n")
        plot_transfer(entries, mixed, out / "transfer.png")
    at_100 = sorted({e["scenario"] for e in entries if e["eval_num_robots"] == 100 and e["train_num_robots"] == 100})
    if at_100:
        plot_profiles(rows, at_100, 100, out / "profiles_n100.png")
    say("leaderboard: transfer, profiles and learning curves", flush=True)
    found = curves(runs)
    if found:
        plot_curves(found, out / "curves.png")
    return text
