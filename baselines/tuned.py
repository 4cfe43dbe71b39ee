"""Tuned references: the paper's controller and its velocity field with gains chosen on validation seeds.

The gains live in ``configs/tuned/<level>_n<N>.yaml`` (written by ``python -m baselines.tuning reference``),
one file per level and swarm size, read when an episode of that level and size starts:

    level: level3_door
    num_robots: 100
    analytic:            {controller: {K_s: ..., k_p: ..., gamma: ..., alpha: ..., L: [..., ...]}, tuning: {...}}
    analytic@level:      {controller: {...}, tuning: {...}}   # the same, tuned at the level's own period
    analytic-velocity:   {gain: ..., tuning: {...}}

``tuning`` records the search (trials, validation seeds, the best and the default's validation score).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from baselines.analytic import AnalyticController, ReferenceVelocityPolicy
from swarm_region_env.config import ControllerConfig, SwarmConfig
from swarm_region_env.config.loading import configs_dir
from swarm_region_env.errors import UsageError

LEVEL_PERIOD = "analytic@level"  # the entry of the controller's gains tuned at the level's own control period
# a tuned row's policy → its entry in the tuned file
TUNED = {"analytic-tuned": "analytic", "analytic-velocity-tuned": "analytic-velocity",
         "analytic-tuned@level": LEVEL_PERIOD}


def entry_of(policy: str) -> str | None:
    """The tuned file's entry a row reads: ``analytic-tuned``'s, ``analytic-velocity-tuned``'s, and
    ``analytic-tuned@<period>`` (the row of ``analytic-tuned@level``, named by its period) the
    ``analytic@level`` one; None for an untuned row."""
    if policy.startswith("analytic-tuned@"):
        return LEVEL_PERIOD
    return TUNED.get(policy)


def tuned_path(level: str, num_robots: int, folder: Path | None = None) -> Path:
    """Where the tuned gains of ``level`` at ``num_robots`` robots live."""
    return (folder or configs_dir() / "tuned") / f"{level}_n{num_robots}.yaml"


def read_tuned(level: str, num_robots: int, reference: str, folder: Path | None = None) -> dict[str, Any]:
    """The tuned entry (``analytic`` or ``analytic-velocity``) of ``level`` at ``num_robots``.

    Raises:
        UsageError: no file, or no entry for that reference, naming the command that writes it.
    """
    path = tuned_path(level, num_robots, folder)
    data = yaml.safe_load(path.read_text()) if path.is_file() else {}
    if reference not in (data or {}):
        how = "--kind analytic --period level" if reference == LEVEL_PERIOD else f"--kind {reference}"
        raise UsageError(f"no tuned {reference} gains for {level} at N = {num_robots} ({path}); tune them on the "
                         f"validation seeds with: python -m baselines.tuning reference {how} "
                         f"--level {level} --num-robots {num_robots}")
    return data[reference]


def available(level: str, num_robots: int) -> list[str]:
    """The tuned rows (``analytic-tuned``, ``analytic-velocity-tuned``) that have gains for this level and N."""
    path = tuned_path(level, num_robots)
    data = (yaml.safe_load(path.read_text()) or {}) if path.is_file() else {}
    return [name for name, reference in TUNED.items() if reference in data]


def write_tuned(level: str, num_robots: int, reference: str, entry: dict[str, Any], folder: Path | None = None
                ) -> Path:
    """Set the ``reference`` entry of the level's tuned file (the other entry is kept)."""
    path = tuned_path(level, num_robots, folder)
    data = (yaml.safe_load(path.read_text()) or {}) if path.is_file() else {}
    data.update(level=level, num_robots=num_robots)
    data[reference] = entry
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("# written by python -m baselines.tuning (baselines/tuned.py reads it)\n"
                    + yaml.safe_dump(data, sort_keys=False))
    return path


class TunedController(AnalyticController):
    """The paper's controller with the gains tuned for the episode's level and size (at the paper's 2 ms)."""

    name = "analytic-tuned"
    entry = "analytic"

    def configure(self, cfg: SwarmConfig, num_agents: int) -> None:
        entry = read_tuned(cfg.name, cfg.num_robots, self.entry)
        self._gains_override = ControllerConfig(**{**cfg.controller.model_dump(), **entry["controller"]})
        super().configure(cfg, num_agents)


class LevelPeriodTunedController(TunedController):
    """The same with the gains tuned at the level's own control period (the learners', 20 ms at N ≤ 100; force
    actions on the paper interface): what the controller does at the period the learners act at."""

    name = "analytic-tuned@level"
    entry = LEVEL_PERIOD


class TunedVelocityPolicy(ReferenceVelocityPolicy):
    """The controller's velocity field with the gain κ tuned for the episode's level and size."""

    name = "analytic-velocity-tuned"

    def reset(self, env, seed: int | None = None) -> None:
        self.gain = float(read_tuned(env.config.name, env.config.num_robots, "analytic-velocity")["gain"])
        super().reset(env, seed)
