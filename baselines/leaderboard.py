"""The leaderboard: evaluations of many training runs, aggregated as interquartile means with 95 %
stratified-bootstrap confidence intervals over runs (Agarwal et al. 2021, the ``rliable`` package).

    swarm-region leaderboard --runs runs/leaderboard --out docs/leaderboard

Reads every ``metrics.json`` written by ``swarm-region evaluate`` under ``--runs`` and every
``curve.csv`` written by ``swarm-region train``. A run's score on a metric is the mean over its
evaluation episodes; a row (scenario, robots, policy) aggregates its runs (training seeds): the
IQM and its interval. Reference policies (analytic, zero, random) are evaluated once per task on
the same seeds and aggregate over their episodes instead. Writes ``leaderboard.md``,
``leaderboard.json`` and ``curves.png`` (learning curves: IQM over seeds with the 95 % band).
"""

from __future__ import annotations

import csv
import itertools
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from baselines.results import fmt, jsonable
from swarm_region_env.errors import UsageError

METRICS = [
    ("time_avg_fraction_inside", "time-avg within 2 cm", "{:.3f}"),
    ("min_pair_distance_over_rs", "min dist/(r·s)", "{:.2f}"),
    ("collisions_per_robot", "collisions/robot", "{:.2f}"),
    ("lost_per_robot", "lost/robot", "{:.2f}"),
    ("paper_return_per_robot", "paper return/robot", "{:.3g}"),
]
REFERENCES = ("analytic", "zero", "random")
CURVE_METRIC = "time_avg_fraction_inside"


def iqm_interval(scores: np.ndarray, reps: int = 2000, seed: int = 0) -> tuple[float, float, float]:
    """(IQM, low, high) of scores (runs,) with rliable's stratified bootstrap (one task)."""
    from rliable import library as rly
    from rliable import metrics

    scores = np.asarray(scores, dtype=float).reshape(-1, 1)
    if len(scores) == 1:
        v = float(scores[0, 0])
        return v, v, v
    # rliable 1.2's StratifiedBootstrap draws its resamples from numpy's global generator whatever
    # random_state says, so the interval depended on what ran before: seed it here, then restore it
    saved = np.random.get_state()
    np.random.seed(seed)
    try:
        est, ci = rly.get_interval_estimates({"x": scores}, lambda s: np.array([metrics.aggregate_iqm(s)]),
                                             reps=reps, random_state=np.random.RandomState(seed))
    finally:
        np.random.set_state(saved)
    return float(est["x"][0]), float(ci["x"][0, 0]), float(ci["x"][1, 0])


def _is_reference(policy: str) -> bool:
    return policy.split("@")[0] in REFERENCES


def collect(runs: Path) -> list[dict[str, Any]]:
    """Every evaluation episode under ``runs``, each tagged with its run (folder) and algorithm."""
    rows = []
    for path in sorted(runs.rglob("metrics.json")):
        data = json.loads(path.read_text())
        if data.get("command") != "evaluate":
            continue
        run = path.parent.parent if path.parent.name.startswith("eval") else path.parent
        for ep in data["episodes"]:
            ep = dict(ep)
            ep["run"] = str(run.relative_to(runs)) if not _is_reference(ep["policy"]) else "reference"
            ep["algo"] = ep["policy"] if _is_reference(ep["policy"]) else run.parent.name
            rows.append(ep)
    return rows


def aggregate(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One entry per (scenario, num_robots, algo): per metric the IQM and 95 % CI over runs (or, for the
    reference policies, over their episodes, deduplicated by seed)."""
    groups: dict[tuple, dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    for r in rows:
        key = (r["scenario"], r["num_robots"], r["algo"])
        if _is_reference(r["algo"]):
            groups[key][f"seed{r['seed']}"] = [r]  # the same episode evaluated beside several runs: once
        else:
            groups[key][r["run"]].append(r)
    out = []
    for (scenario, n, algo), runs in groups.items():
        entry: dict[str, Any] = {"scenario": scenario, "num_robots": n, "algo": algo, "runs": len(runs),
                                 "episodes": sum(len(v) for v in runs.values())}
        for key, _, _ in METRICS:
            scores = [np.mean([e[key] for e in eps if e.get(key) is not None]) for eps in runs.values()]
            scores = [s for s in scores if np.isfinite(s)]
            est, lo, hi = iqm_interval(np.array(scores)) if scores else (np.nan, np.nan, np.nan)
            entry[key] = {"iqm": est, "ci_low": lo, "ci_high": hi}
        out.append(entry)
    order = {a: i for i, a in enumerate(REFERENCES)}
    out.sort(key=lambda e: (e["scenario"], e["num_robots"], order.get(e["algo"].split("@")[0], 9), e["algo"]))
    return out


def table(entries: list[dict[str, Any]], num_robots: int | None = None, policies: tuple[str, ...] | None = None
          ) -> str:
    """Markdown of the entries (those with ``num_robots`` robots and ``policies`` only, if given):
    IQM [95 % CI] per metric."""
    head = "| scenario | N | policy | runs × episodes | " + " | ".join(h for _, h, _ in METRICS) + " |"
    lines = [head, "|" + "---|" * (len(METRICS) + 4)]
    for e in entries:
        if (num_robots is not None and e["num_robots"] != num_robots) or (policies and e["algo"] not in policies):
            continue
        cells = []
        for key, _, spec in METRICS:
            v = e[key]
            cells.append(fmt(v["iqm"], spec) if v["ci_low"] == v["ci_high"] else
                         f"{fmt(v['iqm'], spec)} [{fmt(v['ci_low'], spec)}, {fmt(v['ci_high'], spec)}]")
        runs = f"{e['runs']} × {e['episodes'] // max(e['runs'], 1)}" if not _is_reference(e["algo"]) else \
            f"{e['episodes']} episodes"
        lines.append(f"| {e['scenario']} | {e['num_robots']} | {e['algo']} | {runs} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def curves(runs: Path) -> dict[tuple[str, str], list[tuple[np.ndarray, np.ndarray]]]:
    """(scenario, algo) → per run (timesteps, metric) of its training curve (curve.csv)."""
    from swarm_region_env.config import load_yaml

    found: dict[tuple[str, str], list] = defaultdict(list)
    for path in sorted(runs.rglob("curve.csv")):
        with open(path) as fh:
            rows = list(csv.DictReader(fh))
        if not rows:
            continue
        cfg_path = path.parent / "train_config.yaml"
        cfg = load_yaml(cfg_path.read_text()) if cfg_path.is_file() else {}
        t = np.array([float(r["timesteps"]) for r in rows])
        v = np.array([float(r[CURVE_METRIC]) for r in rows])
        if not np.isfinite(v).any():  # a log without the metric (BenchMARL's has returns only)
            continue
        scenario = cfg.get("scenario") or path.parent.parent.parent.name
        found[(scenario, path.parent.parent.name)].append((t, v))
    return found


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
                    label=f"{algo} ({len(per_run)} seeds)")
            ax.fill_between(centres, lo, hi, alpha=0.25)
        ax.set_title(scenario, fontsize=9)
        ax.set_xlabel("agent-steps", fontsize=8)
        ax.set_ylabel("time-avg within 2 cm (training episodes)", fontsize=8)
        ax.set_ylim(0, 1.02)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build(runs: Path, out: Path) -> str:
    """Collect, aggregate, write the table, JSON and curves; return the table."""
    rows = collect(runs)
    if not rows:
        raise UsageError(f"--runs: no evaluation metrics.json under {runs} (run swarm-region evaluate first)")
    entries = aggregate(rows)
    out.mkdir(parents=True, exist_ok=True)
    text = table(entries)
    (out / "leaderboard.md").write_text(text + "\n")
    sizes = sorted({e["num_robots"] for e in entries})
    if sizes:
        (out / f"leaderboard_n{sizes[0]}.md").write_text(table(entries, sizes[0]) + "\n")
        if len(sizes) > 1:  # zero-shot transfer: the models trained at the smallest size, against the controller
            transfer = "\n\n".join(table(entries, n, ("analytic", "zero", "ppo")) for n in sizes[1:])
            (out / "transfer.md").write_text(transfer + "\n")
    (out / "leaderboard.json").write_text(json.dumps(jsonable(entries), indent=1))
    found = curves(runs)
    if found:
        plot_curves(found, out / "curves.png")
    return text
