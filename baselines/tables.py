"""The leaderboard's rows as markdown: the full table, the headline (one row per scenario), the score's parts
with each row's rank by each, and the transfer matrix. The rows are :func:`baselines.leaderboard.aggregate`'s.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from baselines.leaderboard import METRICS, PARTS, PRIMARY, REFERENCES, is_reference, transfer_matrix
from baselines.results import fmt
from swarm_region_env.metrics import SCORE_KEYS


def headline_rows(entries: list[dict[str, Any]], n: int, split: str = "test"
                  ) -> dict[tuple[str, str], dict[str, Any]]:
    """(scenario, policy) → the row on the ``split``'s seeds (test by default) evaluated at N = ``n`` of a
    reference or of a family trained at ``n``, each family at its largest budget."""
    best: dict[tuple[str, str], dict[str, Any]] = {}
    for e in entries:
        if e["eval_num_robots"] != n or e["train_num_robots"] not in (None, n) or e["split"] != split:
            continue
        key = (e["scenario"], e["policy"])
        if key not in best or (e["agent_steps"] or 0) > (best[key]["agent_steps"] or 0):
            best[key] = e
    return best


def _cell(v: dict[str, float], spec: str) -> str:
    if v["ci_low"] == v["ci_high"]:
        return fmt(v["iqm"], spec)
    return f"{fmt(v['iqm'], spec)} [{fmt(v['ci_low'], spec)}, {fmt(v['ci_high'], spec)}]"


def _steps(n: Any) -> str:
    if n is None:
        return "–"
    if isinstance(n, list):
        return ", ".join(_steps(x) for x in n)
    return f"{n / 1e6:g} M"


def table(entries: list[dict[str, Any]], num_robots: int | None = None, policies: tuple[str, ...] | None = None,
          ceilings: dict[tuple[str, int], float] | None = None) -> str:
    """Markdown of the entries (those evaluated with ``num_robots`` robots and ``policies`` only, if given):
    IQM [95 % CI] per metric, the worst episode and 10th percentile of the formation score, the 90th
    percentile of collisions per robot, and (with ``ceilings``) the task's kinematic ceiling."""
    heads = [h for _, h, _, _ in METRICS]
    heads.insert(1, "formation: worst, p10")
    heads.insert(5, "collisions p90")
    extra = ["ceiling (within 2 cm)"] if ceilings else []
    head = ("| split | scenario | N | policy | trained at N | agent-steps | runs × episodes | "
            + " | ".join(heads + extra) + " |")
    lines = [head, "|" + "---|" * (len(heads) + len(extra) + 7)]
    for e in entries:
        if num_robots is not None and e["eval_num_robots"] != num_robots:
            continue
        if policies and e["policy"] not in policies:
            continue
        cells = [_cell(e[key], spec) for key, _, spec, _ in METRICS]
        primary, collisions = e[PRIMARY], e["collisions_per_robot"]
        cells.insert(1, f"{fmt(primary['worst'], '{:.3f}')}, {fmt(primary['tail'], '{:.3f}')}")
        cells.insert(5, fmt(collisions["tail"], "{:.2f}"))
        if ceilings:
            c = ceilings.get((e["scenario"], e["eval_num_robots"]))
            cells.append("–" if c is None else fmt(c, "{:.3f}"))
        runs = f"{e['runs']} × {e['episodes'] // max(e['runs'], 1)}" if not is_reference(e["policy"]) else \
            f"{e['episodes']} episodes"
        trained = "–" if e["train_num_robots"] is None else e["train_num_robots"]
        lines.append(f"| {e['split']} | {e['scenario']} | {e['eval_num_robots']} | {e['policy']} | {trained} | "
                     f"{_steps(e['agent_steps'])} | {runs} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def headline(entries: list[dict[str, Any]], n: int, ceilings: dict[tuple[str, int], float] | None = None) -> str:
    """Markdown: one row per scenario evaluated at N = ``n`` on the test seeds, one column per policy (the
    references, then
    the families trained at ``n``, each at its largest budget): the formation score's IQM, with collisions
    per robot (IQM) in brackets; the kinematic ceiling last."""
    best = headline_rows(entries, n)
    scenarios = sorted({s for s, _ in best})
    order = {a: i for i, a in enumerate(REFERENCES)}
    policies = sorted({p for _, p in best}, key=lambda p: (order.get(p.split("@")[0], 9), p))
    head = f"| scenario, N = {n} | " + " | ".join(policies) + (" | ceiling |" if ceilings else " |")
    lines = [head, "|" + "---|" * (len(policies) + 1 + bool(ceilings))]
    for s in scenarios:
        cells = []
        for p in policies:
            e = best.get((s, p))
            cells.append("–" if e is None else f"{fmt(e[PRIMARY]['iqm'], '{:.3f}')} "
                         f"({fmt(e['collisions_per_robot']['iqm'], '{:.2f}')})")
        if ceilings:
            cells.append(fmt(ceilings.get((s, n)), "{:.3f}"))
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def ranking_table(entries: list[dict[str, Any]], n: int) -> str:
    """Markdown: one row per policy of the headline (test seeds, N = ``n``), one column per scenario with its
    formation score's IQM [95 % CI] and collisions per robot (IQM) in brackets, and what chose it: the search
    (trials; "+ probes" where keys were changed after it on one-seed validation probes, ``tuning.probed``) and
    the budget (agent-steps, expert labels). The references first, then the learned rows by their
    mean IQM over the scenarios they have."""
    best = headline_rows(entries, n)
    scenarios = sorted({s for s, _ in best})
    order = {a: i for i, a in enumerate(REFERENCES)}
    policies = sorted({p for _, p in best}, key=lambda p: (
        order.get(p.split("@")[0], len(order)),
        -np.mean([best[(s, p)][PRIMARY]["iqm"] for s in scenarios if (s, p) in best])))
    lines = [f"| policy, N = {n} | " + " | ".join(scenarios) + " | search | agent-steps | expert labels |",
             "|" + "---|" * (len(scenarios) + 4)]
    for p in policies:
        rows = [best.get((s, p)) for s in scenarios]
        cells = ["–" if e is None else
                 f"{_cell(e[PRIMARY], '{:.3f}')} ({fmt(e['collisions_per_robot']['iqm'], '{:.2f}')})" for e in rows]
        some = next(e for e in rows if e is not None)
        searches = [e.get("tuning") or {} for e in rows if e is not None]
        trials = sorted({t.get("trials") for t in searches} - {None})
        search = f"{', '.join(map(str, trials))} trials" if trials else "–"
        if trials and any(t.get("probed") for t in searches):
            search += " + probes"
        lines.append(f"| {p} | " + " | ".join(cells) + f" | {search} | {_steps(some['agent_steps'])} | "
                     f"{_steps(some.get('expert_labels'))} |")
    return "\n".join(lines)


def parts_table(entries: list[dict[str, Any]], n: int, split: str = "test") -> str:
    """Markdown: for each scenario at N = ``n`` on the ``split``'s seeds (test by default), each policy's (the
    headline's rows) IQM at every spacing threshold and in every phase beside the score, and its rank by each
    (1 the best): whether the ranking changes across thresholds and phases."""
    best = headline_rows(entries, n, split)
    keys = [PRIMARY, *PARTS]
    heads = ["score", *(f"{k.rsplit('_', 1)[1]}%" for k in PARTS[:len(SCORE_KEYS)]),
             *(k.removeprefix("formation_score_") for k in PARTS[len(SCORE_KEYS):-1]), "score 80–95%"]
    lines = []
    for scenario in sorted({s for s, _ in best}):
        members = [e for (s, _), e in best.items() if s == scenario]
        ranks = {}
        for key in keys:
            values = sorted((e[key]["iqm"] for e in members if np.isfinite(e[key]["iqm"])), reverse=True)
            ranks[key] = {e["policy"]: values.index(e[key]["iqm"]) + 1 for e in members if np.isfinite(e[key]["iqm"])}
        lines += [f"| {scenario}, N = {n} | " + " | ".join(heads) + " |", "|" + "---|" * (len(heads) + 1)]
        for e in sorted(members, key=lambda e: -e[PRIMARY]["iqm"] if np.isfinite(e[PRIMARY]["iqm"]) else 9):
            cells = [("–" if not np.isfinite(e[k]["iqm"]) else f"{e[k]['iqm']:.3f} ({ranks[k][e['policy']]})")
                     for k in keys]
            lines.append(f"| {e['policy']} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines).rstrip()


def transfer_table(entries: list[dict[str, Any]], scenario: str) -> str:
    """Markdown of :func:`transfer_matrix` with the controller's rows (its score at each N, the paper's gains and
    the tuned ones where tuned) and the velocity field's below, on the test seeds."""
    rows, sizes, values = transfer_matrix(entries, scenario)
    lines = [f"| {scenario}: trained on ↓, evaluated at N → | " + " | ".join(str(n) for n in sizes) + " |",
             "|" + "---|" * (len(sizes) + 1)]
    for (policy, train_n), vals in zip(rows, values, strict=True):
        lines.append(f"| {policy}, N = {train_n} | " + " | ".join(fmt(v, "{:.3f}") for v in vals) + " |")
    for reference, label in (("analytic", "analytic (2 ms)"), ("analytic-tuned", "analytic-tuned (2 ms)"),
                             ("analytic-velocity", "analytic-velocity")):
        ref = {e["eval_num_robots"]: e[PRIMARY]["iqm"] for e in entries if e["scenario"] == scenario and
               e["policy"] == reference and e.get("split", "test") == "test"}
        if ref:
            lines.append(f"| {label} | " + " | ".join(fmt(ref.get(n), "{:.3f}") for n in sizes) + " |")
    return "\n".join(lines)
