"""Scenario configuration: one documented default, validated with pydantic (sections in
:mod:`.sections`, the whole in :mod:`.swarm`, the YAML layers in :mod:`.loading`).

A config is built in layers, later ones overriding earlier ones key by key:
the defaults below (they are the paper's door_circle scenario), the scenario's
YAML file in ``configs/``, an optional user YAML path or dict, then keyword
overrides (``num_robots=300``, ``substeps=2``, ``robot={"radius": 0.04}`` or the
dotted form ``"robot.radius"``). Values marked *(chosen)* are not in the paper.
Units: m, s, kg, N, rad.
"""

from swarm_region_env.config.loading import (
    SCENARIO_KINDS,
    SCENARIOS_ENV,
    YamlLoader,
    add_scenario_dir,
    configs_dir,
    deep_merge,
    list_scenarios,
    load_config,
    load_yaml,
    parse_set,
    remove_scenario_dir,
    scenario_data,
    scenario_names,
)
from swarm_region_env.config.sections import (
    ActionConfig,
    ControllerConfig,
    EventConfig,
    InterfaceSettings,
    LearnerConfig,
    LearnerRewardConfig,
    MotionConfig,
    ObstacleConfig,
    PaperSettings,
    PhysicsConfig,
    RegionConfig,
    RewardConfig,
    RobotConfig,
    ScheduleConfig,
    SensingConfig,
    StartConfig,
)
from swarm_region_env.config.swarm import SwarmConfig
from swarm_region_env.errors import ConfigError
from swarm_region_env.schedules import RAMPS

__all__ = [
    "RAMPS",
    "SCENARIOS_ENV",
    "SCENARIO_KINDS",
    "ActionConfig",
    "ConfigError",
    "ControllerConfig",
    "EventConfig",
    "InterfaceSettings",
    "LearnerConfig",
    "LearnerRewardConfig",
    "MotionConfig",
    "ObstacleConfig",
    "PaperSettings",
    "PhysicsConfig",
    "RegionConfig",
    "RewardConfig",
    "RobotConfig",
    "ScheduleConfig",
    "SensingConfig",
    "StartConfig",
    "SwarmConfig",
    "YamlLoader",
    "add_scenario_dir",
    "configs_dir",
    "deep_merge",
    "list_scenarios",
    "load_config",
    "load_yaml",
    "parse_set",
    "remove_scenario_dir",
    "scenario_data",
    "scenario_names",
]
