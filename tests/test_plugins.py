"""Plug-in contracts: an interface added from a test, through its registration line only."""

import itertools
import pickle
from typing import Literal

import gymnasium
import numpy as np
import pytest
from pydantic import Field

from swarm_region_env import make, swarm_region_v0
from swarm_region_env.config import InterfaceSettings, load_config
from swarm_region_env.interfaces import INTERFACES, Interface, LearnerInterface, PaperInterface, register_interface


class PositionOnly:
    """The smallest interface: each robot sees its position relative to the region's centre (m) and is
    paid minus its distance outside (m)."""

    name = "position_only"
    size = 2
    can_lose = False
    lost_penalty = 0.0
    fused_observation = False
    reward_is_paper = False

    def __init__(self, cfg, backend) -> None:
        self.layout = {"rel_position": (slice(0, 2), (2,))}
        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (2,), np.float32)

    def observe(self, snap):
        return snap.rel.copy()

    def potential(self, snap):
        return np.zeros(snap.num_rows)

    def reward(self, snap, prev_potential, forces):
        return -snap.outside

    def lost(self, snap):
        return np.zeros(snap.num_rows, dtype=bool)


@pytest.fixture
def position_only():
    register_interface("position_only", PositionOnly)
    yield
    del INTERFACES["position_only"]


def test_the_shipped_interfaces_implement_the_protocol():
    for cls in (PaperInterface, LearnerInterface):
        env = make("door_circle", interface=cls.name)
        assert isinstance(cls(env.config, env.core.backend), Interface)
    with pytest.raises(TypeError, match="missing observe"):
        register_interface("broken", type("Broken", (), {"reward": lambda s: 0, "lost": lambda s: 0,
                                                          "potential": lambda s: 0}))
    assert "broken" not in INTERFACES


def test_a_new_interface_is_one_class_and_its_registration(position_only):
    env = swarm_region_v0.parallel_env(scenario="door_circle", interface="position_only", num_robots=5, duration=0.1)
    assert env.unwrapped.config.interface.model_dump() == {"name": "position_only"}  # no settings: just its name
    assert pickle.loads(pickle.dumps(env.unwrapped.config)) == env.unwrapped.config
    obs, _ = env.reset(seed=3)
    assert env.observation_space("robot_0").shape == (2,)
    paper = swarm_region_v0.parallel_env(scenario="door_circle", num_robots=5, duration=0.1)
    paper_obs, _ = paper.reset(seed=3)
    for a in env.agents:  # the same start, seen through the new interface: the paper's rel_position field
        sl = paper.observation_layout["rel_position"][0]
        np.testing.assert_allclose(obs[a], paper_obs[a][sl], rtol=0, atol=1e-6)
    _, rew, _, _, infos = env.step({a: np.zeros(2, np.float32) for a in env.agents})
    for a in env.agents:
        assert rew[a] == pytest.approx(-infos[a]["outside_distance"])
        assert np.isfinite(infos[a]["paper_reward"])  # the paper's cost is still computed beside it


class ScaledPosition(PositionOnly):
    """PositionOnly with settings of its own: the position is multiplied by ``scale``."""

    name = "scaled_position"

    class Settings(InterfaceSettings):
        name: Literal["scaled_position"] = "scaled_position"
        scale: float = Field(1.0, gt=0, description="factor on the observed position")

    def __init__(self, cfg, backend) -> None:
        super().__init__(cfg, backend)
        self.scale = cfg.interface.scale

    def observe(self, snap):
        return self.scale * snap.rel


@pytest.fixture
def scaled_position():
    register_interface("scaled_position", ScaledPosition)
    yield
    del INTERFACES["scaled_position"]


def test_a_new_interface_brings_its_settings_into_the_config_union(scaled_position):
    from swarm_region_env.errors import ConfigError

    env = make("door_circle", interface={"name": "scaled_position", "scale": 2.0}, num_robots=5, duration=0.1)
    assert type(env.config.interface) is ScaledPosition.Settings and env.config.interface.scale == 2.0
    one = make("door_circle", interface="scaled_position", num_robots=5, duration=0.1)
    assert one.config.interface.scale == 1.0
    np.testing.assert_array_equal(env.reset_arrays(seed=1), 2.0 * one.reset_arrays(seed=1))
    # the config round-trips through its dump, the member kept
    assert load_config(None, config=env.config.model_dump()) == env.config
    assert pickle.loads(pickle.dumps(env.config)) == env.config  # as worker processes receive it
    with pytest.raises(ConfigError, match=r"interface.scale: Input should be greater than 0"):
        make("door_circle", interface={"name": "scaled_position", "scale": -1.0})
    with pytest.raises(ConfigError, match=r"interface.clip: unknown key; allowed keys here: name, scale"):
        make("door_circle", interface={"name": "scaled_position", "clip": 4.0})
    with pytest.raises(TypeError, match="Settings must subclass InterfaceSettings"):
        register_interface("other_name", ScaledPosition)
    assert "other_name" not in INTERFACES


class LearnerVariant(LearnerInterface):
    """The learner's interface with its reward doubled: a subclass that defines no settings of its own."""

    name = "learner_variant"

    def reward(self, snap, prev_potential, forces):
        return super().reward(snap, prev_potential, forces).scaled(2.0)


def test_a_subclass_of_the_learner_interface_takes_the_learners_settings_under_its_own_name():
    register_interface("learner_variant", LearnerVariant)
    try:
        variant = make("level3_door", interface={"name": "learner_variant", "clip": 3.0})
        learner = make("level3_door", interface={"clip": 3.0})
        assert variant.config.interface.name == "learner_variant" and variant.config.interface.clip == 3.0
        assert variant.config.interface.model_dump(exclude={"name"}) == learner.config.interface.model_dump(
            exclude={"name"})
        assert pickle.loads(pickle.dumps(variant.config)) == variant.config
        np.testing.assert_array_equal(variant.reset_arrays(seed=2), learner.reset_arrays(seed=2))
        zeros = np.zeros((len(learner.agents), 2))
        np.testing.assert_array_equal(variant.step_arrays(zeros).rewards, 2.0 * learner.step_arrays(zeros).rewards)
        with pytest.raises(TypeError, match="Settings must subclass InterfaceSettings"):
            register_interface("another_name", LearnerVariant)  # its settings are named learner_variant now
    finally:
        INTERFACES.pop("learner_variant", None)
    assert LearnerInterface.Settings.model_fields["name"].default == "learner"  # the parent's are untouched


def test_an_unregistered_interface_is_refused_with_the_allowed_names():
    from swarm_region_env.errors import ConfigError

    with pytest.raises(ConfigError, match="interface: unknown interface 'position_only'; allowed: learner, paper"):
        make("door_circle", interface="position_only")


def rectangle(half_width: float, half_height: float):
    """A shape that is not shipped: two slabs of different half sides, its boundary a polyline."""
    from swarm_region_env.regions import Constraint, Region

    t = np.linspace(0.0, 1.0, 512, endpoint=False)[:, None]
    corners = np.array([[half_width, -half_height], [half_width, half_height], [-half_width, half_height],
                        [-half_width, -half_height], [half_width, -half_height]])
    edge = np.concatenate([c0 + t * (c1 - c0) for c0, c1 in itertools.pairwise(corners)])
    inf = float("inf")
    return Region("rectangle", (Constraint(half_width, inf), Constraint(inf, half_height)), (edge,))


@pytest.fixture
def rectangle_shape():
    from swarm_region_env import regions

    regions.register_shape("rectangle", rectangle, lengths=("half_width", "half_height"))
    yield
    del regions.SHAPES["rectangle"]


RECTANGLE = {"shape": "rectangle", "half_width": 2.0, "half_height": 1.0}


def test_a_new_region_shape_is_one_constructor_and_its_registration(rectangle_shape):
    from baselines.analytic import AnalyticController
    from baselines.rollout import run_episode

    env = make("door_circle", region=RECTANGLE, num_robots=30, obstacle={"kind": "none"}, duration=0.5)
    region = env.config.region.build()
    assert region.contains(np.array([[1.9, 0.9], [0.0, 0.0]])).all()
    assert not region.contains(np.array([[2.1, 0.0], [0.0, 1.1]])).any()
    y = np.array([[3.0, 0.5], [0.5, -2.0], [1.8, 0.2]])  # nearest points: the exact ones, from the polyline
    np.testing.assert_allclose(region.nearest_boundary_points(y), [[2.0, 0.5], [0.5, -1.0], [2.0, 0.2]], atol=1e-9)
    summary = run_episode(env, AnalyticController(), seed=0).summary  # the paper's controller, unchanged
    assert summary["final_fraction_inside"] == 1.0 and summary["collisions"] == 0
    scaled = make("door_circle", region=RECTANGLE, num_robots=400, scale_geometry=True, obstacle={"kind": "none"})
    region = scaled.config.region  # lengths scale with √(N/100)
    assert (region.half_width, region.half_height) == (pytest.approx(4.0), pytest.approx(2.0))
    # the older spelling of a registered shape's parameters gives the same config
    older = make("door_circle", region={"shape": "rectangle", "params": {"half_width": 2.0, "half_height": 1.0}},
                 num_robots=30, obstacle={"kind": "none"}, duration=0.5)
    assert older.config == env.config


def test_a_shape_missing_or_mistyping_its_parameters_is_refused(rectangle_shape):
    from swarm_region_env.errors import ConfigError

    with pytest.raises(ConfigError, match=r"region\.half_height: Field required"):
        make("door_circle", region={"shape": "rectangle", "half_width": 2.0})
    with pytest.raises(ConfigError, match=r"region\.height: unknown key; allowed keys here: shape, half_width, "
                                          "half_height"):
        make("door_circle", region={**RECTANGLE, "height": 1.0})
    with pytest.raises(ConfigError, match=r"region\.half_width: Input should be greater than 0"):
        make("door_circle", region={**RECTANGLE, "half_width": -1.0})  # a length
    with pytest.raises(ConfigError, match=r"region\.radius: unknown key; allowed keys here: shape, half_width"):
        make("door_circle", region={"shape": "rectangle", "radius": 1.0, "half_width": 2.0, "half_height": 1.0})
    # a layer naming another shape replaces the region below it: door_square's half_side does not follow
    assert make("door_square", region=RECTANGLE, num_robots=30).config.region.model_dump() == RECTANGLE


LEVEL5 = """# a level that is not shipped: level 3 with the paper's square region
extends: level3_door
name: level5_square
kind: level
description: level 3 with a square region
region: {shape: square, half_side: 1.4}
"""

TRAIN5 = """scenario: level5_square
algo: ppo
total_timesteps: 1280
num_swarms: 2
train_env: {duration: 0.4}
policy_net: [16, 16]
hyperparams: {n_steps: 32, batch_size: 320, n_epochs: 1}
"""


def test_a_new_level_is_one_yaml_and_its_training_yaml(tmp_path, monkeypatch):
    pytest.importorskip("stable_baselines3")
    from baselines.evaluate import evaluate
    from baselines.train import TrainConfig, train
    from swarm_region_env import list_scenarios
    from swarm_region_env.config import SCENARIOS_ENV

    levels = tmp_path / "levels"
    levels.mkdir()
    (levels / "level5_square.yaml").write_text(LEVEL5)
    (tmp_path / "level5_square_ppo.yaml").write_text(TRAIN5)
    monkeypatch.setenv(SCENARIOS_ENV, str(levels))  # seen by worker processes and the command line too
    assert "level5_square" in list_scenarios("level")
    env = make("level5_square")
    assert env.config.region.shape == "square" and env.config.interface.name == "learner"
    assert env.config.region.half_side == pytest.approx(1.4 * np.sqrt(10 / 100))  # scaled as its base level
    model = train(TrainConfig.from_sources(tmp_path / "level5_square_ppo.yaml", seed=0), tmp_path / "run",
                  progress=False)
    rows = evaluate([str(model)], ["zero"], None, 1, tmp_path / "eval", overrides={"duration": 0.2},
                    analytic=False)
    assert {r["scenario"] for r in rows} == {"level5_square"} and len(rows) == 2


def test_a_scenario_folder_may_not_shadow_a_shipped_scenario(tmp_path):
    from swarm_region_env import add_scenario_dir
    from swarm_region_env.errors import ConfigError

    (tmp_path / "door_circle.yaml").write_text("name: door_circle\n")
    with pytest.raises(ConfigError, match="door_circle already exist"):
        add_scenario_dir(tmp_path)
    with pytest.raises(ConfigError, match="not found"):
        add_scenario_dir(tmp_path / "nowhere")


def test_a_scenario_folder_added_and_removed(tmp_path):
    """add_scenario_dir makes a folder's YAMLs scenarios by name; remove_scenario_dir forgets them again."""
    from swarm_region_env import add_scenario_dir, list_scenarios
    from swarm_region_env.config import remove_scenario_dir
    from swarm_region_env.errors import ConfigError

    (tmp_path / "my_square.yaml").write_text("extends: door_square\nname: my_square\nnum_robots: 20\n")
    add_scenario_dir(tmp_path)
    try:
        assert "my_square" in list_scenarios() and make("my_square").config.region.shape == "square"
        add_scenario_dir(tmp_path)  # a second time: nothing changes
    finally:
        remove_scenario_dir(tmp_path)
    assert "my_square" not in list_scenarios()
    with pytest.raises(ConfigError, match="unknown scenario 'my_square'"):
        make("my_square")
