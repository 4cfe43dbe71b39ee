"""Malformed configs and actions give clear errors and never corrupt the environment."""

import numpy as np
import pytest

from swarm_region_env import ConfigError, list_scenarios, load_config, make, swarm_region_v0
from tests.conftest import SMALL


def test_scenarios_listed():
    paper = ["door_circle", "door_square", "tunnel_ellipse", "tunnel_ring"]
    levels = ["level0_static", "level1_translating", "level2_scaling", "level3_door", "level4_tunnel"]
    assert list_scenarios("paper") == paper and list_scenarios("level") == levels == list_scenarios("learner")
    assert list_scenarios() == sorted(paper + levels) and list_scenarios("custom") == []
    assert [load_config(n).kind for n in paper + levels] == ["paper"] * 4 + ["level"] * 5
    # a config that does not say what it is joins neither group, whatever its interface
    assert load_config(None).kind == "custom" and load_config(None, interface="learner").kind == "custom"
    with pytest.raises(ConfigError, match="unknown scenario kind 'papers'; allowed: paper, level, custom"):
        list_scenarios("papers")


def test_interface_settings_are_a_union_tagged_by_name_over_the_layers(tmp_path):
    """The selected interface's settings only: the bare name is its defaults; a layer without a name
    merges into the interface below; a layer naming another interface replaces the settings; the older
    ``learner:`` spelling gives the same config; a dump loads back equal."""
    from swarm_region_env.config import LearnerConfig, PaperSettings

    level = load_config("level3_door")
    assert type(level.interface) is LearnerConfig and level.interface == LearnerConfig()
    assert type(load_config("door_circle").interface) is PaperSettings
    clipped = load_config("level3_door", **{"interface.clip": 4.0})
    assert clipped.interface.clip == 4.0 and clipped.interface.velocity_scale == 1.0
    assert load_config("level3_door", learner={"clip": 4.0}) == clipped  # the older spelling
    assert load_config("level3_door", config={"interface": {"clip": 4.0}}, interface="learner") == clipped
    # a later layer naming the learner again keeps the settings below it; naming the paper drops them
    assert load_config("level3_door", config={"interface": {"clip": 4.0}}, interface={"name": "learner"}) == clipped
    paper = load_config("level3_door", config={"interface": {"clip": 4.0}}, interface="paper")
    assert paper.interface == PaperSettings() and "clip" not in paper.model_dump()["interface"]
    # the learner's lengths scale with the geometry; the paper's interface has none to scale
    big = load_config("level3_door", num_robots=40)
    assert big.interface.lost_distance == pytest.approx(2.0) and big.interface.reward.region_scale == pytest.approx(0.2)
    for cfg in (level, clipped, paper, big):
        assert load_config(None, config=cfg.model_dump()) == cfg
    yaml_file = tmp_path / "clip.yaml"
    yaml_file.write_text("interface: {name: learner, clip: 3.0, reward: {shaping: 0.5}}\n")
    from_yaml = load_config("door_circle", config=yaml_file)
    assert (from_yaml.interface.clip, from_yaml.interface.reward.shaping) == (3.0, 0.5)
    with pytest.raises(ConfigError, match=r"interface.clip: unknown key; allowed keys here: name$"):
        load_config("door_circle", interface={"clip": 4.0})  # the paper's default interface has no settings
    with pytest.raises(ConfigError, match=r"interface.bogus: unknown key; allowed keys here: name, velocity_scale"):
        load_config("level3_door", **{"interface.bogus": 1})


@pytest.mark.parametrize(
    "kwargs,fragment",
    [
        ({"scenario": "door_triangle"}, "allowed: door_circle, door_square, level0_static"),
        ({"num_robot": 5}, "num_robot: unknown key; allowed keys here: name, description, kind, num_robots"),
        ({"num_robots": "many"}, "num_robots: Input should be a valid integer"),
        ({"num_robots": 0}, "num_robots: Input should be greater than or equal to 1"),
        ({"robot": {"radius": -0.1}}, "robot.radius: Input should be greater than 0"),
        ({"robot.radius": -0.1}, "robot.radius: Input should be greater than 0"),
        ({"robot": {"size": 1}}, "robot.size: unknown key; allowed keys here: radius, mass, damping"),
        ({"region": {"shape": "hexagon"}}, "unknown shape 'hexagon'; allowed: circle, ellipse, square, ring"),
        ({"region": {"shape": "ring", "c": 2.0}}, "the hole (c=2.0, d=2.0) must lie inside"),
        ({"region": {"shape": "circle", "half_side": 2.0}}, "region.half_side: unknown key; allowed keys here: shape, "
         "radius"),
        ({"obstacle": {"kind": "moat"}}, "obstacle.kind: Input should be 'none', 'door' or 'tunnel'"),
        ({"action": {"scale": "raw"}}, "action.scale: Input should be 'normalized' or 'physical'"),
        ({"action": {"kind": "torque"}}, "action.kind: Input should be 'force', 'velocity' or 'flow_velocity'"),
        ({"interface": "robot"}, "interface: unknown interface 'robot'; allowed: learner, paper"),
        ({"start_time": [3.0, 1.0]}, "start_time: must be ≥ 0, or a range [lo, hi]"),
        ({"motion": {"s1": {"knots": [[2, 1], [1, 0.5]]}}}, "knot times must increase strictly"),
        ({"motion": {"s1": {"knots": [[0, 0.0]]}}}, "s1: scaling values must be > 0"),
        ({"motion": {"theta": {"knots": [[0, 0]], "ramp": "cubic"}}}, "ramp: Input should be 'quintic' or 'linear'"),
        ({"events": [{"time": 1, "kind": "leave"}]}, "a 'leave' event needs 'robot'"),
        ({"physics_dt": 0.5}, "physics_dt: Input should be less than or equal to 0.05"),
    ],
)
def test_malformed_config_names_field_and_allowed_values(kwargs, fragment):
    scenario = kwargs.pop("scenario", "door_circle")
    with pytest.raises(ConfigError) as err:
        load_config(scenario, **kwargs)
    assert fragment in str(err.value)


def test_config_from_yaml_path_and_dict(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("num_robots: 7\nrobot:\n  radius: 0.04\n")
    cfg = load_config("tunnel_ring", path)
    assert cfg.num_robots == 7 and cfg.robot.radius == 0.04 and cfg.region.shape == "ring"
    cfg = load_config("tunnel_ring", {"robot": {"mass": [0.8, 1.2]}}, substeps=3)
    assert cfg.robot.mass == (0.8, 1.2) and cfg.robot.radius == 0.05 and cfg.substeps == 3
    path.write_text("- not a mapping\n")
    with pytest.raises(ConfigError, match="must hold a mapping"):
        load_config("door_circle", path)
    with pytest.raises(ConfigError, match="not found"):
        load_config("door_circle", tmp_path / "missing.yaml")


def test_overrides_at_construction():
    env = swarm_region_v0.parallel_env(scenario="tunnel_ring", num_robots=30, substeps=3)
    assert env.config.num_robots == 30 and env.config.substeps == 3 and len(env.possible_agents) == 30


def test_more_robots_than_the_capacity_is_a_config_error_naming_the_ways_out():
    with pytest.raises(ConfigError) as err:
        make(num_robots=300)
    text = str(err.value)
    assert "num_robots: 300 robots exceed the capacity of the circle region: it holds 115 robots" in text
    assert "num_robots ≤ 115" in text and "a bigger region" in text and "scale_geometry: true" in text
    with pytest.raises(ConfigError, match="2 joining"):  # joining robots count too
        make(num_robots=115, events=[{"time": 1.0, "kind": "join", "position": [0.0, 0.0]}] * 2)
    assert make(num_robots=115).config.capacity == 115
    # bodies bind before the spacing does: at s = 0.5 a 0.1 m radius needs 0.4 m in the region frame
    assert load_config("door_circle", robot={"radius": 0.1}, num_robots=10).capacity < 115


def test_scale_geometry_keeps_the_papers_density_for_any_number_of_robots():
    ref = load_config("door_circle")
    cfg = load_config("door_circle", num_robots=1000, scale_geometry=True)
    c = np.sqrt(10.0)
    assert cfg.geometry_scale == pytest.approx(c) and not cfg.scale_geometry
    assert cfg.region.radius == pytest.approx(c * ref.region.radius)
    assert (cfg.obstacle.x_min, cfg.obstacle.x_max, cfg.obstacle.opening, cfg.obstacle.extent) == pytest.approx(
        tuple(c * v for v in (ref.obstacle.x_min, ref.obstacle.x_max, ref.obstacle.opening, ref.obstacle.extent)))
    assert cfg.motion.velocity == pytest.approx((c, 0.0))
    # times, the spacing and the robots stay; the capacity grows with the area
    assert cfg.duration == ref.duration and cfg.spacing_radius == ref.spacing_radius
    assert cfg.robot == ref.robot and cfg.capacity >= 1000
    # a dumped scaled config loads to itself (the scaling is applied once)
    again = load_config(None, config=cfg.model_dump())
    assert again == cfg
    small = load_config("tunnel_ring", num_robots=10, scale_geometry=True)
    assert small.region.a == pytest.approx(1.2 * np.sqrt(0.1)) and small.capacity >= 10


def test_masses_drawn_from_a_range_by_the_seed():
    env = make(**SMALL, robot={"mass": [0.5, 2.0], "damping": [0.1, 0.9]})
    env.reset(seed=3)
    m1 = env.world.masses.copy()
    env.reset(seed=3)
    np.testing.assert_array_equal(env.world.masses, m1)
    assert m1.min() >= 0.5 and m1.max() <= 2.0 and np.ptp(m1) > 0


def _snapshot(env):
    return env.positions, env.velocities, env.time, list(env.agents)


@pytest.mark.parametrize(
    "bad,fragment",
    [
        (lambda a: {**a, "robot_0": np.array([np.nan, 0.0])}, "non-finite"),
        (lambda a: {**a, "robot_1": np.array([np.inf, 0.0])}, "non-finite"),
        (lambda a: {**a, "robot_0": np.zeros(3)}, "shape"),
        (lambda a: {**a, "robot_99": np.zeros(2)}, "unknown agents ['robot_99']"),
        (lambda a: {k: v for k, v in a.items() if k != "robot_2"}, "missing actions"),
        (lambda a: {**a, "robot_0": "left"}, "numeric"),
    ],
)
def test_bad_actions_raise_and_leave_state_untouched(bad, fragment):
    env = make(**SMALL)
    env.reset(seed=0)
    env.step({a: np.zeros(2) for a in env.agents})
    before = _snapshot(env)
    with pytest.raises((ValueError, KeyError)) as err:
        env.step(bad({a: np.zeros(2) for a in env.agents}))
    assert fragment in str(err.value)
    after = _snapshot(env)
    np.testing.assert_array_equal(before[0], after[0])
    np.testing.assert_array_equal(before[1], after[1])
    assert before[2:] == after[2:]


def test_array_path_rejects_wrong_shape_and_dtype():
    env = make(**SMALL)
    env.reset_arrays(seed=0)
    with pytest.raises(ValueError, match=r"expected shape \(12, 2\)"):
        env.step_arrays(np.zeros((11, 2)))
    with pytest.raises(ValueError, match="numeric"):
        env.step_arrays(np.zeros((12, 2), dtype=object))


def test_force_saturates_at_u_max_in_both_action_scales_and_maps_back():
    env = make(**SMALL)
    env.reset_arrays(seed=0)
    u = env.action_to_force(np.full((12, 2), 5.0))
    np.testing.assert_allclose(np.linalg.norm(u, axis=1), env.config.action.u_max)
    a = np.random.default_rng(0).uniform(-0.7, 0.7, (12, 2))
    np.testing.assert_allclose(env.force_to_action(env.action_to_force(a)), a, rtol=1e-15)
    env = make(**SMALL, action={"scale": "physical"})
    env.reset_arrays(seed=0)
    assert env.action_space("robot_0").high[0] == env.config.action.u_max
    u = env.action_to_force(np.full((12, 2), 3.0))
    np.testing.assert_allclose(u, 3.0)
    np.testing.assert_allclose(env.force_to_action(u), 3.0)
    vel = make(**SMALL, action={"kind": "velocity", "v_max": 2.0})
    assert vel.action_space("robot_0").high[0] == 1.0
    vel.reset_arrays(seed=0)
    with pytest.raises(ValueError, match="commands a velocity"):
        vel.action_to_force(np.zeros((12, 2)))


def test_actions_for_agents_that_left_are_ignored_and_unknown_names_refused():
    """TorchRL, BenchMARL and AgileRL send an action for every agent, departed or not."""
    env = make(**SMALL, events=[{"time": 0.002, "kind": "leave", "robot": 3}])
    env.reset(seed=0)
    all_actions = {a: np.zeros(2) for a in env.possible_agents}
    _, _, term, _, _ = env.step(all_actions)
    assert term["robot_3"] and "robot_3" not in env.agents
    obs, *_ = env.step(all_actions)  # robot_3's action is ignored
    assert set(obs) == set(env.agents) and "robot_3" not in obs
    with pytest.raises(KeyError, match="unknown agents"):
        env.step({**all_actions, "robot_12": np.zeros(2)})
    with pytest.raises(KeyError, match="is not one of possible_agents"):
        env.observation_space("robot_1000")


def test_step_after_the_end_asks_for_reset():
    env = make(**SMALL, max_cycles=2)
    env.reset(seed=0)
    env.step({a: np.zeros(2) for a in env.agents})
    env.step({a: np.zeros(2) for a in env.agents})
    assert env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step({})


def test_unknown_key_inside_a_list_item_lists_that_items_keys():
    expected = r"events\.0\.when: unknown key; allowed keys here: time, kind, robot, position"
    with pytest.raises(ConfigError, match=expected):
        load_config("door_circle", events=[{"time": 1.0, "kind": "leave", "robot": 0, "when": 2}])


def test_use_before_reset_is_one_clear_error():
    env = make(**SMALL)
    for name, call in [("env.time", lambda: env.time), ("positions", lambda: env.positions),
                       ("velocities", lambda: env.velocities), ("metrics()", env.metrics), ("frame()", env.frame),
                       ("state()", env.state), ("summary()", env.summary)]:
        with pytest.raises(RuntimeError, match=r"before reset\(\): call reset\(\) or reset_arrays\(\) first") as err:
            call()
        assert str(err.value).startswith(name)
    with pytest.raises(RuntimeError, match="reset"):
        env.step_arrays(np.zeros((12, 2)))


@pytest.mark.parametrize("events,message", [
    ([{"time": 1.0, "kind": "leave", "robot": 12}], r"events\[0\].robot = 12 does not exist"),
    ([{"time": 1.0, "kind": "leave", "robot": 3}, {"time": 2.0, "kind": "leave", "robot": 3}],
     r"events\[1\].robot = 3 already leaves in events\[0\]"),
    ([{"time": 1.0, "kind": "join", "position": [8.5, 3.0]}], r"events\[0\].position = \[8.5, 3.0\] is within a robot "
     r"radius \(0.05 m\) of the door's wall x1 ∈ \[8, 9\], x2 ∈ \[1, 5\]"),
    ([{"time": 1.0, "kind": "join", "position": [7.96, 2.0]}], r"events\[0\].position = \[7.96, 2.0\] is within"),
])
def test_events_that_cannot_happen_are_refused_naming_the_event(events, message):
    with pytest.raises(ConfigError, match=message):
        load_config("door_circle", num_robots=12, events=events)


def test_a_join_clear_of_the_walls_is_accepted_also_once_the_geometry_is_scaled():
    for position in ([7.94, 2.0], [8.5, 0.9], [2.0, 0.0]):
        load_config("door_circle", num_robots=12, events=[{"time": 1.0, "kind": "join", "position": position}])
    # scaled by √(400/100) = 2, the wall spans x1 ∈ [16, 18]: (8.5, 3) is clear of it, (17, 6) is not
    scaled = {"num_robots": 400, "scale_geometry": True}
    load_config("door_circle", **scaled, events=[{"time": 1.0, "kind": "join", "position": [4.25, 1.5]}])
    with pytest.raises(ConfigError, match=r"events\[0\].position = \[17.0, 6.0\] is within"):
        load_config("door_circle", **scaled, events=[{"time": 1.0, "kind": "join", "position": [8.5, 3.0]}])


def test_extends_outside_a_scenario_file_is_refused_with_what_to_do_instead(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("extends: level3_door\nnum_robots: 20\n")
    for source in ({"config": path}, {"config": {"extends": "level3_door"}}, {"extends": "level3_door"}):
        with pytest.raises(ConfigError, match=r"extends: 'level3_door' is read only in scenario files found by name; "
                                              r"pass the base as the scenario"):
            load_config("door_circle", **source)
    path.write_text("num_robots: 20\n")  # what the message says to do
    assert load_config("level3_door", config=path) == load_config("level3_door", num_robots=20)


def test_episodes_hand_out_each_due_event_once_and_count_the_joins():
    from swarm_region_env.config import EventConfig
    from swarm_region_env.episodes import Episodes

    events = [EventConfig(time=0.2, kind="join", position=(0.0, 0.0)), EventConfig(time=0.1, kind="leave", robot=1),
              EventConfig(time=0.1, kind="join", position=(1.0, 0.0))]
    ep = Episodes.empty(2, 12)
    ep.returns[1] = 3.0
    ep.start(1, events, [(1.0, 0.5), (2.0, 0.6)])
    assert ep.next_event.tolist() == [np.inf, 0.1] and not ep.returns.any() and ep.final == [None, None]
    assert ep.due(1, "join", 0.05) == [] and [e.position for e in ep.due(1, "join", 0.1)] == [(1.0, 0.0)]
    assert ep.due(1, "join", 0.1) == [] and ep.next_event[1] == 0.1  # the leave is still pending
    assert [e.robot for e in ep.due(1, "leave", 0.1 - 5e-10)] == [1] and ep.next_event[1] == 0.2
    assert ep.next_join(1) == (0, 1.0, 0.5) and ep.next_join(1) == (1, 2.0, 0.6) and ep.took_part(1, 10) == 12
    ep.start(1, events, [(1.0, 0.5), (2.0, 0.6)])
    assert ep.took_part(1, 10) == 10 and len(ep.pending[1]) == 3 and ep.pending[0] == []
