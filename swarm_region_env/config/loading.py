"""Scenarios as YAML layers: finding them (``configs/`` and added folders), ``extends:``, ``--set``
items, merging key by key, and :func:`load_config`, which validates the result and names the field of
any error."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from swarm_region_env.config.legacy import migrate, scenario_kind
from swarm_region_env.config.merging import deep_merge
from swarm_region_env.config.sections import UNIONS, union_member, union_tag
from swarm_region_env.config.swarm import SwarmConfig
from swarm_region_env.errors import ConfigError


class YamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader, reading numbers as YAML 1.2 does: ``1e-4`` is a float (YAML 1.1, PyYAML's
    default, reads it as the string '1e-4' and wants ``1.0e-4``)."""


YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?|[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)"
               r"|\.[0-9_]+(?:[eE][-+][0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))


def load_yaml(text: str) -> Any:
    """YAML text → Python values with :class:`YamlLoader` (safe; ``1e-4`` a float)."""
    return yaml.load(text, Loader=YamlLoader)  # a SafeLoader: no arbitrary objects



def configs_dir() -> Path:
    """Folder holding the scenario YAML files (inside the wheel, or the repository's ``configs/``)."""
    package = Path(__file__).resolve().parents[1]
    for candidate in (package / "configs", package.parent / "configs"):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("scenario folder 'configs/' not found beside the package")


SCENARIO_KINDS = ("paper", "level", "custom")

# Folders searched for scenario YAMLs after the shipped ones: add_scenario_dir's, then those of the
# environment variable SWARM_REGION_SCENARIOS (os.pathsep-separated, so that the command line and
# worker processes see them too); a name found in an earlier folder wins.
_EXTRA_DIRS: list[Path] = []
SCENARIOS_ENV = "SWARM_REGION_SCENARIOS"


def add_scenario_dir(path: str | Path) -> None:
    """Make the ``*.yaml`` scenarios of ``path`` known by name, as the shipped ones are (they may
    ``extends:`` a shipped one). A new level is one YAML there; its name may not shadow a shipped one.

    Raises:
        ConfigError: the folder does not exist, or one of its names is already a scenario.
    """
    folder = Path(path).resolve()
    if not folder.is_dir():
        raise ConfigError(f"scenario folder {str(path)!r} not found")
    if folder in _EXTRA_DIRS:
        return
    clash = sorted(set(_scenario_files()) & {p.stem for p in folder.glob("*.yaml")})
    if clash:
        raise ConfigError(f"scenario folder {str(path)!r}: {', '.join(clash)} already exist; rename them")
    _EXTRA_DIRS.append(folder)


def remove_scenario_dir(path: str | Path) -> None:
    """Forget a folder given to :func:`add_scenario_dir`."""
    folder = Path(path).resolve()
    if folder in _EXTRA_DIRS:
        _EXTRA_DIRS.remove(folder)


def _scenario_files() -> dict[str, Path]:
    files: dict[str, Path] = {}
    from_env = [Path(p) for p in os.environ.get(SCENARIOS_ENV, "").split(os.pathsep) if p]
    for folder in (configs_dir(), *_EXTRA_DIRS, *from_env):
        for path in sorted(folder.glob("*.yaml")):
            files.setdefault(path.stem, path)
    return files


def list_scenarios(kind: str | None = None) -> list[str]:
    """Names of the scenarios shipped in ``configs/`` and in folders given to :func:`add_scenario_dir`;
    with ``kind``, those whose YAML says ``kind: <kind>``
    (``"paper"``: the paper's four simulations; ``"level"``, or ``"learner"`` as before: the learning
    levels; ``"custom"``: any other).

    Raises:
        ConfigError: an unknown kind.
    """
    names = sorted(_scenario_files())
    if kind is None:
        return names
    kind = scenario_kind(kind)
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f"kind: unknown scenario kind {kind!r}; allowed: {', '.join(SCENARIO_KINDS)}")
    return [n for n in names if scenario_data(n).get("kind", "custom") == kind]


def scenario_names(name: str, allow_all: bool = False) -> list[str]:
    """``[name]`` if it is a shipped scenario (or every one for ``"all"`` where allowed).

    Raises:
        ConfigError: naming the scenarios there are.
    """
    names = list_scenarios()
    if allow_all and name == "all":
        return list_scenarios("paper")
    if name not in names:
        allowed = (["all"] if allow_all else []) + names
        raise ConfigError(f"scenario: unknown scenario {name!r}; allowed: {', '.join(allowed)} (a folder of "
                          f"your own YAMLs joins them through add_scenario_dir or {SCENARIOS_ENV})")
    return [name]


def parse_set(items: list[str]) -> dict[str, Any]:
    """Command-line overrides ``["num_robots=300", "robot.radius=0.04"]`` → ``{key: value}``, values
    parsed as YAML (dotted keys reach nested ones, as in :func:`load_config`).

    Raises:
        ConfigError: an item without ``=``, or a value that is not valid YAML.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. --set num_robots=300")
        try:
            out[key.strip()] = load_yaml(value)
        except yaml.YAMLError as err:
            first = str(err).splitlines()[0]
            raise ConfigError(f"--set {item!r}: the value is not valid YAML ({first})") from None
    return out


def merge_layer(base: dict[str, Any], layer: dict[str, Any]) -> dict[str, Any]:
    """:func:`deep_merge` of one config layer over the layers below it, with the rules of the config's
    unions (:data:`UNIONS`): a layer that names another member than ``base`` (``region: {shape:
    square}`` over a circle, ``interface: paper`` over a level's learner) replaces the section instead of
    merging with it; the bare name ``interface: learner`` is ``{name: learner}``; and the older spellings
    are read as their current ones (:func:`legacy.migrate`)."""
    layer = deep_merge({}, layer)  # dotted keys as the mappings they name
    if isinstance(layer.get("interface"), str):
        layer["interface"] = {"name": layer["interface"]}
    layer = migrate(layer)  # the older spellings (config/legacy.py)
    for key, (tag, default) in UNIONS.items():
        new, below = layer.get(key), base.get(key)
        if isinstance(new, dict) and tag in new and isinstance(below, dict) and new[tag] != below.get(tag, default):
            base = {k: v for k, v in base.items() if k != key}
    return deep_merge(base, layer)


def scenario_data(name: str, _seen: tuple[str, ...] = ()) -> dict[str, Any]:
    """A scenario's YAML as a dict, with ``extends: <scenario>`` resolved (its keys merged over the base's)."""
    if name in _seen:
        raise ConfigError(f"extends: scenarios {' → '.join((*_seen, name))} extend each other in a circle")
    files = _scenario_files()
    if name not in files:
        raise ConfigError(f"extends: unknown scenario {name!r}; allowed: {', '.join(sorted(files))}")
    data = _read_yaml(files[name])
    base = data.pop("extends", None)
    return merge_layer({} if base is None else scenario_data(str(base), (*_seen, name)), data)


def _read_yaml(path: Path) -> dict[str, Any]:
    try:
        data = load_yaml(path.read_text())
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a config file must hold a mapping of keys, got {type(data).__name__}")
    return data


def _format_error(err: ValidationError, data: dict[str, Any] | None = None) -> str:
    lines = []
    for e in err.errors():
        loc = ".".join(str(x) for x in e["loc"]) or "config"
        if e["type"] == "extra_forbidden":
            parent = _model_at(e["loc"][:-1], data or {})
            allowed = ", ".join(parent.model_fields) if parent else "see SwarmConfig"
            lines.append(f"{loc}: unknown key; allowed keys here: {allowed}")
        elif e["type"] == "value_error":  # our own checks: the message says it all
            msg = e["msg"].removeprefix("Value error, ")
            lines.append(msg if not e["loc"] else f"{loc}: {msg} (got {e.get('input')!r})")
        else:
            lines.append(f"{loc}: {e['msg']} (got {e.get('input')!r})")
    return "invalid swarm config:\n  " + "\n  ".join(lines)


def _model_at(loc: tuple[Any, ...], data: dict[str, Any]) -> type[BaseModel] | None:
    """The config model at a location such as ("robot",) or ("events", 0) of the config ``data``; None if
    there is none."""
    model: type[BaseModel] | None = SwarmConfig
    for part in loc:
        if isinstance(part, int):  # an item of a list field: same model
            continue
        if model is None or part not in model.model_fields:
            return None
        if model is SwarmConfig and part in UNIONS:  # the union's member is the one its tag picks
            model = union_member(part, union_tag(part, data.get(part)))
            continue
        ann = model.model_fields[part].annotation
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else _inner_model(ann)
    return model


def _inner_model(annotation: Any) -> type[BaseModel] | None:
    for arg in getattr(annotation, "__args__", ()):
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
    return None


def load_config(
    scenario: str | None = "door_circle",
    config: str | Path | dict[str, Any] | SwarmConfig | None = None,
    **overrides: Any,
) -> SwarmConfig:
    """Build and validate a config: defaults ← scenario YAML ← ``config`` ← ``overrides``.

    Args:
        scenario: a name from :func:`list_scenarios`, or None for the bare defaults.
        config: a YAML path, a dict, or a ready SwarmConfig, merged key by key.
        overrides: top-level keys, nested dicts, or dotted keys (``"robot.radius"``).

    Raises:
        ConfigError: naming the field and the allowed values.
    """
    data: dict[str, Any] = {}
    if scenario is not None:
        data = scenario_data(scenario_names(scenario)[0])
    if isinstance(config, SwarmConfig):
        data = merge_layer(data, config.model_dump(exclude_unset=True))
    elif isinstance(config, (str, Path)):
        path = Path(config)
        if not path.is_file():
            raise ConfigError(f"config: file {str(path)!r} not found")
        data = merge_layer(data, _read_yaml(path))
    elif isinstance(config, dict):
        data = merge_layer(data, config)
    elif config is not None:
        raise ConfigError(f"config: expected a YAML path, a dict or a SwarmConfig, got {type(config).__name__}")
    data = merge_layer(data, overrides)
    if "extends" in data:  # scenario_data resolved (and removed) every extends of the scenario's files
        raise ConfigError(f"extends: {data['extends']!r} is read only in scenario files found by name; pass the "
                          "base as the scenario (scenario=..., --scenario) with this config over it, or put the file "
                          "in a folder given to add_scenario_dir (or SWARM_REGION_SCENARIOS) and load it by name")
    try:
        return SwarmConfig.model_validate(data).with_scaled_geometry()
    except ValidationError as err:
        raise ConfigError(_format_error(err, data)) from None
