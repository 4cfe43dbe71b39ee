"""The leaderboard: evaluations of many training runs, aggregated as interquartile means with 95 %
stratified-bootstrap confidence intervals over runs (Agarwal et al. 2021, the ``rliable`` package),
with the tail beside them.

    swarm-region leaderboard --runs runs/leaderboard --out docs/leaderboard

Reads every ``metrics.json`` written by ``swarm-region evaluate`` under ``--runs``, the
``train_config.yaml`` beside each model and every ``curve.csv`` written by ``swarm-region train``.
A run's score on a metric is the mean over its evaluation episodes; a row (scenario, policy,
train_num_robots, eval_num_robots) aggregates its runs (training seeds): the IQM and its interval.
Reference policies (analytic, analytic-velocity, zero, random) are evaluated once per task on the
same seeds and aggregate over their episodes instead. Beside the IQM, every metric has ``worst``
(the worst episode of the row) and ``tail`` (over the row's episodes, the 10th percentile of a score,
the 90th of a count such as collisions). The primary score is ``formation_score`` (the in-formation
fraction averaged over the spacings 0.80–1.00 r·s), with ``time_avg_fraction_in_formation`` (0.9 r·s), each
threshold's value and each phase's score beside it. Rows are kept apart by their seeds' ``split``
(validation or test; :mod:`baselines.splits`) and say the search that chose them (``tuning``) and the
expert labels they learnt from (``expert_labels``).
:mod:`baselines.board` writes them: ``leaderboard.md``, ``leaderboard.json`` (a list of those rows) and
the figures. With ``ceiling.json`` (``python -m baselines.ceiling``) in ``--runs`` or ``--out``, each
task's kinematic ceiling is printed beside its rows.
"""

from __future__ import annotations

import csv
import functools
import json
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from baselines.results import statistics
from baselines.splits import split_of
from swarm_region_env.metrics import PHASES, SCORE_KEYS, SCORE_SPACINGS

# (key, column head, format, higher is better)
METRICS = [
    ("formation_score", "formation score", "{:.3f}", True),
    ("time_avg_fraction_in_formation", "in formation at 0.9 (time-avg)", "{:.3f}", True),
    ("time_avg_fraction_inside", "within 2 cm (time-avg)", "{:.3f}", True),
    ("min_pair_distance_over_rs", "min dist/(r·s)", "{:.2f}", True),
    ("collisions_per_robot", "collisions/robot", "{:.2f}", False),
    ("lost_per_robot", "lost/robot", "{:.2f}", False),
    ("paper_return_per_robot", "paper return/robot", "{:.3g}", True),
]
# The score without its 1.00 r·s threshold (the mean over 0.80–0.95 r·s), a candidate for the next revision: at
# exactly r the controllers, whose spacing law balances the region's pull just inside r, score near 0 and the
# policies that leave robots spread rank first (docs/benchmark.md, "The score's thresholds, on validation").
SCORE_80_95 = "formation_score_80_95"
# in leaderboard.json beside METRICS: the score at each spacing threshold and in each phase, and SCORE_80_95
PARTS = [*(f"time_avg_{k}" for k in SCORE_KEYS), *(f"formation_score_{p}" for p in PHASES), SCORE_80_95]
PRIMARY = "formation_score"
REFERENCES = ("analytic", "analytic-tuned", "analytic-velocity", "analytic-velocity-tuned", "zero", "random")
CURVE_METRIC = "formation_score"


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


def is_reference(policy: str) -> bool:
    """Whether a row's policy is a reference (a controller, zero, random; ``@`` marks a variant such as
    ``analytic@20ms``): aggregated over episodes, not runs."""
    return policy.split("@")[0] in REFERENCES


def _init_config(train_config: dict[str, Any], runs: Path | None = None) -> dict[str, Any]:
    """The training config of the model a run started from (``init_from``), or {}: beside that model, or
    under ``runs`` at the same <run>/seed<S>/ (results copied away from where they were trained)."""
    from swarm_region_env.config import load_yaml

    source = train_config.get("init_from")
    if not source:
        return {}
    candidates = [Path(source).parent / "train_config.yaml"]
    if runs is not None:
        candidates.append(runs.joinpath(*Path(source).parts[-3:-1]) / "train_config.yaml")
    for path in candidates:
        if path.is_file():
            return load_yaml(path.read_text())
    return {}


def agent_steps(train_config: dict[str, Any], runs: Path | None = None) -> int | None:
    """A run's agent-step budget: its own, plus that of the model it started from (``init_from``)."""
    own = train_config.get("total_timesteps")
    if own is None:
        return None
    before = _init_config(train_config, runs)
    return int(own) + ((agent_steps(before, runs) or 0) if before else 0)


def expert_labels(train_config: dict[str, Any], runs: Path | None = None) -> int | None:
    """The controller's labels a run learnt from: every agent-step of an imitation stage (its own, or that of
    the model it started from) is one; None for a run that never saw one."""
    before = _init_config(train_config, runs)
    own = int(train_config.get("total_timesteps") or 0) if train_config.get("algo") == "imitation" else 0
    earlier = (expert_labels(before, runs) or 0) if before else 0
    return (own + earlier) or None


def learner_tuning(train_config: dict[str, Any], runs: Path | None = None) -> dict[str, Any] | None:
    """The search that chose a run's config (``tuning`` in its training config: trials, agent-steps per trial,
    and ``probed``, the keys changed after it by one-seed probes on validation seeds, where there are any),
    or that of the run it started from; None for a config chosen without one on validation seeds."""
    own = train_config.get("tuning")
    if own:
        found = {"trials": own.get("trials"), "agent_steps_per_trial": own.get("agent_steps_per_trial")}
        return {**found, "probed": list(own["probed"])} if own.get("probed") else found
    before = _init_config(train_config, runs)
    return learner_tuning(before, runs) if before else None


def reference_tuning(episode: dict[str, Any]) -> dict[str, Any] | None:
    """A tuned reference's search (its file in configs/tuned/: trials, validation episodes per trial); None for
    the others."""
    from baselines.tuned import entry_of

    if entry_of(episode["policy"]) is None:
        return None
    return _tuned_search(episode["policy"], episode["scenario"], int(episode["num_robots"]))


@functools.lru_cache(maxsize=64)
def _tuned_search(policy: str, scenario: str, num_robots: int) -> dict[str, Any]:
    from baselines.tuned import entry_of, read_tuned

    entry = read_tuned(scenario, num_robots, entry_of(policy))
    return {"trials": entry["tuning"]["trials"], "agent_steps_per_trial": None,
            "episodes_per_trial": entry["tuning"]["episodes"]}


def policy_family(train_config: dict[str, Any], folder: str, runs: Path | None = None) -> str:
    """A trained run's row name: its family (composed from configs/train/families/), or else its algorithm,
    ``-set`` for the Deep Sets extractor, ``-speed`` for a policy that observes its speed
    (``learner.observe_speed``), ``residual`` for residual PPO, ``<first>+ppo`` for PPO started from another
    run's model (``init_from``); the folder's name when there is no training config (BenchMARL's runs: mappo,
    ippo)."""
    if not train_config:
        return folder
    if train_config.get("family"):  # composed from configs/train/families/: the family file names it
        return str(train_config["family"])
    algo = train_config.get("algo", "ppo")
    before = _init_config(train_config, runs)
    if before:
        return f"{policy_family(before, folder, runs)}+{algo}"
    if train_config.get("residual"):
        return "residual"
    name = algo + {"neighbor_set": "-set", "neighbor_graph": "-gnn"}.get(train_config.get("extractor", "flat"), "")
    if ((train_config.get("env") or {}).get("learner") or {}).get("observe_speed"):
        name += "-speed"  # the policy sees how far its action carries (learner.observe_speed)
    return name


def _train_size(train_config: dict[str, Any], sizes: dict[str, int]) -> int | str | None:
    """The swarm size a run was trained at: ``env.num_robots`` or the scenario's own, ``"mixed"``."""
    if not train_config:
        return None
    if train_config.get("mixed_sizes"):
        return "mixed"
    n = (train_config.get("env") or {}).get("num_robots")
    if n is None:
        scenario = train_config.get("scenario", "door_circle")
        if scenario not in sizes:
            from swarm_region_env.config import load_config

            sizes[scenario] = load_config(scenario).num_robots
        n = sizes[scenario]
    return int(n)


def score_80_95(episode: dict[str, Any]) -> float | None:
    """An episode's in-formation fraction averaged over the thresholds 0.80–0.95 r·s (:data:`SCORE_80_95`),
    from its per-threshold time averages (None for an episode without them)."""
    keys = [f"time_avg_{k}" for k, c in zip(SCORE_KEYS, SCORE_SPACINGS, strict=True) if c < 1.0]
    values = [episode.get(k) for k in keys]
    return None if any(v is None for v in values) else float(np.mean(values))


def collect(runs: Path) -> list[dict[str, Any]]:
    """Every evaluation episode under ``runs``, each tagged with its run (folder), its row's policy name,
    the swarm size it was trained at and its agent-step budget (None for the reference policies)."""
    from swarm_region_env.config import load_yaml

    rows, sizes = [], {}
    for path in sorted(runs.rglob("metrics.json")):
        data = json.loads(path.read_text())
        if data.get("command") != "evaluate":
            continue
        run = path.parent.parent if path.parent.name.startswith("eval") else path.parent
        cfg_path = run / "train_config.yaml"
        train_config = load_yaml(cfg_path.read_text()) if cfg_path.is_file() else {}
        learned = None
        for ep in data["episodes"]:
            ep = dict(ep)
            ep["split"] = ep.get("split") or split_of(int(ep["seed"]))
            ep[SCORE_80_95] = score_80_95(ep)
            if ep.get("external"):  # an outside method's evaluation: one run per metrics.json, its budget as stated
                ep.update(run=str(path.parent.relative_to(runs)), algo=ep["policy"])
                for key in ("train_num_robots", "agent_steps", "expert_labels", "tuning"):
                    ep.setdefault(key, None)
                rows.append(ep)
                continue
            if is_reference(ep["policy"]):
                ep.update(run="reference", algo=ep["policy"], train_num_robots=None, agent_steps=None,
                          expert_labels=None, tuning=reference_tuning(ep))
            else:
                if learned is None:  # once per file: each reads the configs of the run and those it started from
                    learned = {"run": str(run.relative_to(runs)),
                               "algo": policy_family(train_config, run.parent.name, runs),
                               "train_num_robots": _train_size(train_config, sizes),
                               "agent_steps": agent_steps(train_config, runs),
                               "expert_labels": expert_labels(train_config, runs),
                               "tuning": learner_tuning(train_config, runs)}
                ep.update(learned)
            rows.append(ep)
    return rows


def tail(values: np.ndarray, higher_is_better: bool) -> tuple[float, float]:
    """(worst, tail) of episode values: the worst episode, and the 10th percentile of a score (90th of a count)."""
    values = np.asarray(values, dtype=float)
    if higher_is_better:
        return float(values.min()), float(np.percentile(values, 10))
    return float(values.max()), float(np.percentile(values, 90))


def aggregate(rows: list[dict[str, Any]], progress: bool = False) -> list[dict[str, Any]]:
    """One row per (scenario, policy, train_num_robots, eval_num_robots, agent-step budget): per metric the
    IQM and 95 % CI over
    runs (or, for the reference policies, over their episodes, deduplicated by seed), the worst episode and
    the tail; with the runs, the episodes, the agent-step budget (None for references), the seed split, the
    search that chose the config (``tuning``) and the expert labels learnt from."""
    groups: dict[tuple, dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    for r in rows:
        key = (r["scenario"], r["algo"], r.get("train_num_robots"), r["num_robots"], r.get("agent_steps"),
               r.get("split"))
        if is_reference(r["algo"]) and not r.get("external"):
            groups[key][f"seed{r['seed']}"] = [r]  # the same episode evaluated beside several runs: once
        else:
            groups[key][r["run"]].append(r)
    out = []
    from tqdm.auto import tqdm

    for (scenario, algo, train_n, n, budget, split), runs in tqdm(groups.items(), desc="leaderboard: rows",
                                                                   unit="row", disable=not progress, mininterval=1.0):
        episodes = [e for eps in runs.values() for e in eps]
        entry: dict[str, Any] = {"scenario": scenario, "policy": algo, "train_num_robots": train_n,
                                 "eval_num_robots": n, "agent_steps": budget, "runs": len(runs),
                                 "episodes": len(episodes), "split": split,
                                 "tuning": episodes[0].get("tuning"), "expert_labels": episodes[0].get("expert_labels"),
                                 "external": bool(episodes[0].get("external"))}
        for key, higher in [(k, h) for k, _, _, h in METRICS] + [(k, True) for k in PARTS]:
            scores = [np.mean([e[key] for e in eps if e.get(key) is not None]) for eps in runs.values()
                      if any(e.get(key) is not None for e in eps)]
            scores = [s for s in scores if np.isfinite(s)]
            if not scores:
                est, lo, hi = np.nan, np.nan, np.nan
            elif key in PARTS:  # the same IQM and percentile interval, vectorised (rliable's takes ~1 s a call)
                st = statistics(scores)
                est, lo, hi = st["iqm"], st["ci_low"], st["ci_high"]
            else:
                est, lo, hi = iqm_interval(np.array(scores))
            values = [e[key] for e in episodes if e.get(key) is not None and np.isfinite(e[key])]
            worst, low_tail = tail(values, higher) if values else (np.nan, np.nan)
            entry[key] = {"iqm": est, "ci_low": lo, "ci_high": hi, "worst": worst, "tail": low_tail}
        out.append(entry)
    order = {a: i for i, a in enumerate(REFERENCES)}

    def sort_key(e):
        t = e["train_num_robots"]
        return (e["split"] != "test", e["scenario"], e["eval_num_robots"], order.get(e["policy"].split("@")[0], 9),
                -1 if t is None else (10**9 if t == "mixed" else t), e["policy"], e["agent_steps"] or 0)

    out.sort(key=sort_key)
    return out


def read_ceilings(*folders: Path) -> dict[tuple[str, int], float]:
    """(scenario, N) → the kinematic ceiling's mean over episodes, from the first ``ceiling.json`` found."""
    for folder in folders:
        path = folder / "ceiling.json"
        if path.is_file():
            return {(r["scenario"], int(r["num_robots"])): float(r["mean"]) for r in json.loads(path.read_text())}
    return {}


def curves(runs: Path) -> dict[tuple[str, str], list[tuple[np.ndarray, np.ndarray]]]:
    """(scenario, policy at its training size) → per run (timesteps, metric) of its training curve (curve.csv)."""
    from swarm_region_env.config import load_yaml

    found: dict[tuple[str, str], list] = defaultdict(list)
    sizes: dict[str, int] = {}
    for path in sorted(runs.rglob("curve.csv")):
        with open(path) as fh:
            rows = list(csv.DictReader(fh))
        if not rows:
            continue
        cfg_path = path.parent / "train_config.yaml"
        cfg = load_yaml(cfg_path.read_text()) if cfg_path.is_file() else {}
        if CURVE_METRIC not in rows[0]:  # a curve of an earlier version, without the formation score
            continue
        before = _init_config(cfg, runs)  # a second stage's curve starts where its first stage's budget ends
        offset = (agent_steps(before, runs) or 0) if before else 0
        t = np.array([float(r["timesteps"]) for r in rows]) + offset
        v = np.array([float(r[CURVE_METRIC]) for r in rows])
        if not np.isfinite(v).any():  # a log without the metric (BenchMARL's has returns only)
            continue
        scenario = cfg.get("scenario") or path.parent.parent.parent.name
        budget = agent_steps(cfg, runs)
        label = (f"{policy_family(cfg, path.parent.parent.name, runs)} N={_train_size(cfg, sizes)}"
                 + (f", {budget / 1e6:g} M" if budget else ""))
        found[(scenario, label)].append((t, v))
    return found


def transfer_matrix(entries: list[dict[str, Any]], scenario: str, policies: tuple[str, ...] | None = None
                    ) -> tuple[list[tuple[str, Any]], list[int], np.ndarray]:
    """The IQM formation score of the ``policies`` rows of a scenario as a matrix: rows (policy, trained at N)
    (N = 10, 100, mixed where present), columns the evaluation sizes; NaN where not evaluated. By default
    the families with a mixed-size row in the scenario, each at its largest budget per training size. Test-seed
    rows only."""
    entries = [e for e in entries if e.get("split", "test") == "test"]
    if policies is None:
        policies = tuple(sorted({e["policy"] for e in entries
                                 if e["scenario"] == scenario and e["train_num_robots"] == "mixed"}))
    chosen: dict[tuple[str, Any, int], dict[str, Any]] = {}
    for e in entries:
        if e["scenario"] != scenario or e["policy"] not in policies or e["train_num_robots"] is None:
            continue
        key = (e["policy"], e["train_num_robots"], e["eval_num_robots"])
        if key not in chosen or (e["agent_steps"] or 0) > (chosen[key]["agent_steps"] or 0):
            chosen[key] = e
    rows = sorted({(p, t) for p, t, _ in chosen},
                  key=lambda r: (policies.index(r[0]), 10**9 if r[1] == "mixed" else r[1]))
    sizes = sorted({e["eval_num_robots"] for e in entries if e["scenario"] == scenario})
    values = np.full((len(rows), len(sizes)), np.nan)
    for (policy, train_n, n), e in chosen.items():
        values[rows.index((policy, train_n)), sizes.index(n)] = e[PRIMARY]["iqm"]
    return rows, sizes, values
