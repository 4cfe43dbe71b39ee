"""The older spellings the config still reads, all in one place: what saved runs and earlier users wrote.

Each is read as its current spelling before anything else sees it:

- ``learner: {...}`` beside or instead of ``interface:`` (the learner interface's settings before they were
  ``interface: {name: learner, ...}``; the saved runs in docs/leaderboard/experiments use it): merged into
  ``interface`` where the layer selects the learner or no interface, dropped where it selects another (the
  settings never applied there);
- ``kernels: auto`` (the default before numba was required): ``numba``;
- the scenario kind ``learner`` (``list_scenarios("learner")``): ``level``.
"""

from __future__ import annotations

from typing import Any

from swarm_region_env.config.merging import deep_merge

KERNEL_ALIASES = {"auto": "numba"}
KIND_ALIASES = {"learner": "level"}


def migrate(layer: dict[str, Any]) -> dict[str, Any]:
    """A config layer (a mapping, dotted keys already nested) in the current spelling; changes ``layer``."""
    iface = layer.get("interface", {})
    if isinstance(layer.get("learner"), dict) and isinstance(iface, dict):
        legacy = layer.pop("learner")
        if iface.get("name", "learner") == "learner":
            layer["interface"] = deep_merge(legacy, iface)
    if isinstance(layer.get("kernels"), str):
        layer["kernels"] = KERNEL_ALIASES.get(layer["kernels"], layer["kernels"])
    return layer


def scenario_kind(kind: str) -> str:
    """A scenario kind in the current spelling."""
    return KIND_ALIASES.get(kind, kind)
