"""What every command writes: one ``metrics.json`` schema, markdown tables, GIFs (a leaf module).

``metrics.json`` (``SCHEMA``), the same for ``run``, ``reproduce`` and ``evaluate``::

    {
      "schema": "swarm-region-metrics/1",
      "command": "run" | "reproduce" | "evaluate",
      "scenarios": ["door_circle", ...],
      "overrides": {...},                      # config keys set on the command line
      "episodes": [                            # one row per episode
        {"scenario": ..., "policy": ..., "seed": ..., <episode metrics, swarm_region_env.metrics names>}
      ],
      "aggregate": [                           # one row per (scenario, policy)
        {"scenario": ..., "policy": ..., "episodes": n,
         "<metric>": {"mean", "median", "min", "max", "iqm", "ci_low", "ci_high"}}
      ],
      "per_step": {"time": [...], "<series>": [...]},  # of the first episode (run and reproduce)
      "provenance": {"commit": ..., "command_line": [...], "splits": [...], "python": ..., "packages": {...},
                     "written": ...}                      # what made the file (:func:`provenance`)
    }

Unreached values (a convergence time that never came) are ``null`` in JSON; no NaN is written.
``iqm`` is the interquartile mean and ``ci_low``/``ci_high`` its 95 % percentile-bootstrap interval
over the episodes (rliable's estimator for one task).
"""

from __future__ import annotations

import datetime
import json
import math
import platform
import subprocess
import sys
from collections.abc import Iterable
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

SCHEMA = "swarm-region-metrics/1"
# a training run's curve.csv: one row per finished swarm episode, the agent-steps so far, then these
CURVE_KEYS = ("formation_score", "time_avg_fraction_in_formation", "time_avg_fraction_inside", "return_per_robot",
              "paper_return_per_robot", "collisions_per_robot",
              "lost_per_robot", "min_pair_distance_over_rs")
PACKAGES = ("swarm-region-env", "numpy", "numba", "scipy", "pymunk", "gymnasium", "pettingzoo", "torch",
            "stable-baselines3", "torchrl", "benchmarl", "optuna")


def commit() -> str | None:
    """The git commit the package runs from (with ``-dirty`` when the tree has changes), or None outside git."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("-dirty" if dirty else "") if head else None


def provenance(rows: Iterable[dict[str, Any]] = ()) -> dict[str, Any]:
    """What made a result: the commit, the command line, the seed splits of ``rows``, Python and the versions of
    the packages that decide the numbers (those installed), and when."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return {"commit": commit(), "command_line": list(sys.argv), "splits": sorted({r.get("split") for r in rows
                                                                                   if r.get("split")}),
            "python": platform.python_version(), "packages": versions,
            "written": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}


def jsonable(value: Any) -> Any:
    """numpy scalars and arrays as JSON numbers and lists; nan and inf as null; recursive."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    return value


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean of the middle 50 % (scipy's trimmed mean at 25 %)."""
    from scipy.stats import trim_mean  # here: scipy.stats probes for torch when imported
    return float(trim_mean(values, 0.25))


def finite(values: Iterable[float | None]) -> np.ndarray:
    """The finite values, float64 (None, NaN and inf left out: an unreached value is not a number)."""
    return np.asarray([x for x in values if x is not None and np.isfinite(x)], dtype=float)


def median(values: Iterable[float]) -> float | None:
    """The median of the finite values (None if none)."""
    v = finite(values)
    return float(np.median(v)) if v.size else None


def statistics(values: Iterable[float], bootstrap: int = 2000, seed: int = 0) -> dict[str, float | None]:
    """mean, median, min, max, IQM and its 95 % bootstrap interval of the finite values (None if none)."""
    from scipy.stats import trim_mean

    v = finite(values)
    if v.size == 0:
        return dict.fromkeys(("mean", "median", "min", "max", "iqm", "ci_low", "ci_high"))
    rng = np.random.default_rng(seed)
    # all resamples in one (bootstrap, n) draw and one trimmed mean along rows: the same values as one
    # draw and one call per resample (the generator's stream is the same), 0.4 s → 0.03 s per metric
    boots = trim_mean(rng.choice(v, (bootstrap, v.size)), 0.25, axis=1) if v.size > 1 else [float(v[0])]
    return {"mean": float(v.mean()), "median": float(np.median(v)), "min": float(v.min()), "max": float(v.max()),
            "iqm": iqm(v), "ci_low": float(np.percentile(boots, 2.5)), "ci_high": float(np.percentile(boots, 97.5))}


def aggregate(rows: list[dict[str, Any]], keys: Iterable[str]) -> list[dict[str, Any]]:
    """One row per (scenario, policy), in first-seen order, with :func:`statistics` of each key."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for row in rows:
        groups.setdefault((row.get("scenario", ""), row.get("policy", "")), []).append(row)
    out = []
    for (scenario, policy), members in groups.items():
        entry: dict[str, Any] = {"scenario": scenario, "policy": policy, "episodes": len(members)}
        for key in keys:
            vals = [r.get(key) for r in members]
            vals = [float(x) for x in vals if isinstance(x, (int, float, np.number)) and not isinstance(x, bool)]
            entry[key] = statistics(vals)
        out.append(entry)
    return out


def write_metrics(path: Path, command: str, rows: list[dict[str, Any]], keys: Iterable[str],
                  overrides: dict[str, Any] | None = None, per_step: dict[str, Any] | None = None) -> dict[str, Any]:
    """Write ``metrics.json`` in the schema above; returns what was written."""
    data = {
        "schema": SCHEMA,
        "command": command,
        "scenarios": sorted({r.get("scenario", "") for r in rows}),
        "overrides": overrides or {},
        "episodes": rows,
        "aggregate": aggregate(rows, list(keys)),
    }
    if per_step is not None:
        data["per_step"] = per_step
    data["provenance"] = provenance(rows)
    data = jsonable(data)
    path.write_text(json.dumps(data, indent=1))
    return data


def fmt(value: Any, spec: str) -> str:
    """``spec``.format(value), with – for a missing or non-finite value."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return spec.format(value)


def markdown_table(first: str, rows: list[tuple[str, dict[str, Any]]],
                   columns: list[tuple[str, str, str]]) -> str:
    """Markdown: a ``first`` column of row names, then (key, header, format) columns; nan/None as –."""
    lines = [f"| {first} | " + " | ".join(c[1] for c in columns) + " |", "|" + "---|" * (len(columns) + 1)]
    for name, values in rows:
        cells = [fmt(values.get(key), spec) for key, _, spec in columns]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_gif(frames: list[np.ndarray], path: Path, fps: float = 10.0) -> None:
    """Frames (H, W, 3) uint8 to a looping GIF."""
    import imageio.v3 as iio

    if frames:
        iio.imwrite(path, np.stack(frames), duration=1000 / fps, loop=0)
