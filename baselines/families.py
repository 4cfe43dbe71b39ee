"""Training configs composed from one file per family: a family × a level × a swarm size, merged at load.

``configs/train/families/<family>.yaml`` holds every training key the family shares, then what differs by
size and by level::

    algo: ppo
    policy_net: [64, 64]
    train_env: {duration: 4.0}          # a training window; it starts anywhere in the episode it fits in
    hyperparams: {n_steps: 32, ...}
    sizes:                              # by swarm size N (or "mixed"), merged over the above
      100: {total_timesteps: 5000000, num_swarms: 4}
    levels:                             # by level, merged last
      level4_tunnel: {...}
    first: imitation_half               # a second stage: it starts from that family's run of the same
                                        # level, size and seed (init_from)

:func:`compose` merges them (the scenario is the level, ``env.num_robots`` the size; for ``mixed``, the size it
is evaluated at, 100) and :func:`run_name` names the run ``<level>_n<size>_<family>``. A new family is one
file; a new level or size is a key in each family that needs one. The earlier one-file-per-experiment
configs beside ``families/`` are the record of the runs they made and stay as they were.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from swarm_region_env.config import ConfigError, deep_merge, load_config, load_yaml
from swarm_region_env.config.loading import configs_dir

MIXED = "mixed"
MIXED_EVAL_SIZE = 100  # a mixed-size run's own task (the size it is evaluated at unless told)


def families_dir() -> Path:
    """Where the family files live: ``configs/train/families`` of the repository (or the wheel's copy)."""
    return configs_dir() / "train" / "families"


def list_families() -> list[str]:
    """The families there are (file stems)."""
    return sorted(p.stem for p in families_dir().glob("*.yaml"))


def _size_key(size: int | str) -> int | str:
    if str(size) == MIXED:
        return MIXED
    try:
        return int(size)
    except (TypeError, ValueError):
        raise ConfigError(f"size: expected a number of robots or {MIXED!r}, got {size!r}") from None


def family_file(family: str) -> dict[str, Any]:
    """The family's file as a mapping.

    Raises:
        ConfigError: an unknown family, naming the ones there are.
    """
    path = families_dir() / f"{family}.yaml"
    if not path.is_file():
        raise ConfigError(f"family: {family!r} is not one of {', '.join(list_families())} (configs/train/families/)")
    return load_yaml(path.read_text()) or {}


def run_name(family: str, level: str, size: int | str) -> str:
    """A composed run's folder name: ``<level>_n<size>_<family>`` (``…_nmixed_…`` over mixed sizes)."""
    return f"{level}_n{_size_key(size)}_{family}"


def compose(family: str, level: str, size: int | str, seed: int = 0) -> tuple[dict[str, Any], str | None]:
    """The training config of ``family`` on ``level`` at ``size`` robots (or ``"mixed"``), as a mapping for
    :class:`baselines.train.TrainConfig`, and the family its run starts from (``first``), or None.

    Raises:
        ConfigError: an unknown family, or a size or level the family does not define.
    """
    data = family_file(family)
    first = data.pop("first", None)
    key = _size_key(size)
    sizes = {(_size_key(k)): v for k, v in (data.pop("sizes", None) or {}).items()}
    levels = data.pop("levels", None) or {}
    if key not in sizes:
        raise ConfigError(f"size: family {family!r} defines sizes {sorted(map(str, sizes))}, not {key!r} "
                          f"(add it under sizes: in configs/train/families/{family}.yaml)")
    merged = deep_merge(deep_merge(data, sizes[key] or {}), levels.get(level) or {})
    n = MIXED_EVAL_SIZE if key == MIXED else key
    merged["scenario"] = level
    merged["env"] = {**(merged.get("env") or {}), "num_robots": n}
    merged["seed"] = seed
    merged["family"] = family
    window = (merged.get("train_env") or {}).get("duration")
    if window is not None and "start_time" not in merged["train_env"]:  # windows anywhere they fit in the episode
        length = load_config(level).duration
        window = min(float(window), length)
        merged["train_env"] = {**merged["train_env"], "duration": window, "start_time": [0.0, length - window]}
    return merged, first
