"""The compiled (numba) kernels against their numpy references (tests/oracles.py) and brute force: same
neighbours and ties, same values to rounding, same trajectories; and the references against brute force."""

import numpy as np
import pytest

from baselines.analytic import AnalyticController, control_terms
from swarm_region_env import ConfigError, kernels, make, neighbors
from swarm_region_env.backend import Backend, make_backend
from swarm_region_env.interfaces.paper import PaperInterface
from tests import oracles
from tests.conftest import SHAPES
from tests.oracles import NumpyBackend

NUMPY, NUMBA = NumpyBackend(), Backend()
BACKENDS = {"numpy": NUMPY, "numba": NUMBA}

RADIUS, K = 0.45, 12


def brute_neighbors(x: np.ndarray, radius: float, k: int):
    """The K nearest within radius (≤), ordered by (distance, offset x, offset y); pairs i < j."""
    n = len(x)
    index, distance = np.full((n, k), -1), np.full((n, k), np.inf)
    pairs = set()
    for i in range(n):
        cand = []
        for j in range(n):
            o = x[j] - x[i]
            d = np.sqrt(o[0] * o[0] + o[1] * o[1])
            if j != i and o[0] * o[0] + o[1] * o[1] <= radius * radius:
                cand.append((d, o[0], o[1], j))
                pairs.add((min(i, j), max(i, j)))
        for s, (d, _, _, j) in enumerate(sorted(cand)[:k]):
            index[i, s], distance[i, s] = j, d
    return pairs, index, distance


def clouds():
    rng = np.random.default_rng(7)
    lattice = np.stack(np.meshgrid(np.arange(9) * 0.15, np.arange(7) * 0.15), -1).reshape(-1, 2)
    yield "uniform_300", rng.uniform(0, 5.0, (300, 2))
    yield "dense_200", rng.uniform(0, 1.0, (200, 2))  # more than K within the radius
    yield "lattice_ties", lattice  # many equal distances: ties broken by the offset
    yield "coincident", np.array([[0.0, 0.0], [0.0, 0.0], [0.1, 0.0], [0.1, 0.0], [1.0, 1.0]])
    yield "single", np.array([[0.3, 0.4]])
    yield "far_apart", np.array([[0.0, 0.0], [0.2, 0.0], [1e6, 0.0], [1e6, 0.3]])  # too sparse for the grid


@pytest.mark.parametrize("name,x", list(clouds()), ids=[c[0] for c in clouds()])
@pytest.mark.parametrize("backend", list(BACKENDS))
def test_sense_equals_brute_force(name, x, backend):
    pairs, index, distance = BACKENDS[backend].sense(x, RADIUS, K, np.zeros(len(x), dtype=int), 1)
    b_pairs, b_index, b_distance = brute_neighbors(x, RADIUS, K)
    assert set(map(tuple, pairs.tolist())) == b_pairs and len(pairs) == len(b_pairs)
    np.testing.assert_array_equal(index, b_index)
    np.testing.assert_array_equal(distance, b_distance)


def test_grid_gives_way_to_the_tree_when_sparse():
    x = np.array([[0.0, 0.0], [1e6, 1e6]])
    assert kernels.sense(x, RADIUS, K) is None
    assert kernels.sense(np.random.default_rng(0).uniform(0, 3, (50, 2)), RADIUS, K) is not None
    assert kernels.sense(np.array([[0.0, 0.0], [np.nan, 0.1], [0.2, 0.0]]), RADIUS, K) is None


@pytest.mark.parametrize("backend", list(BACKENDS))
def test_sense_keeps_swarms_apart_and_matches_each_swarm_alone(backend):
    """Swarms sharing coordinates never see each other: the table of three swarms at once is the
    table of each swarm alone (rows shifted by the swarm's offset)."""
    rng = np.random.default_rng(11)
    parts = [rng.uniform(0, 1.5, (n, 2)) for n in (40, 1, 25)]
    x = np.concatenate(parts)
    swarm = np.repeat(np.arange(3), [len(p) for p in parts])
    pairs, index, distance = BACKENDS[backend].sense(x, RADIUS, K, swarm, 3)
    assert np.all(swarm[pairs[:, 0]] == swarm[pairs[:, 1]])
    start = 0
    for part in parts:
        rows = slice(start, start + len(part))
        _, i_alone, d_alone = BACKENDS[backend].sense(part, RADIUS, K, np.zeros(len(part), dtype=int), 1)
        np.testing.assert_array_equal(index[rows], np.where(i_alone >= 0, i_alone + start, -1))
        np.testing.assert_array_equal(distance[rows], d_alone)
        start += len(part)


def test_sense_relabelling_permutes_the_table():
    x = np.random.default_rng(3).uniform(0, 3, (150, 2))
    perm = np.random.default_rng(4).permutation(150)
    _, index, distance = kernels.sense(x, RADIUS, K)
    _, p_index, p_distance = kernels.sense(x[perm], RADIUS, K)
    inverse = np.argsort(perm)
    mapped = np.where(p_index >= 0, perm[np.maximum(p_index, 0)], -1)
    np.testing.assert_array_equal(mapped[inverse], index)
    np.testing.assert_array_equal(p_distance[inverse], distance)


def test_spacing_terms_agree():
    rng = np.random.default_rng(5)
    x = rng.uniform(0, 2.0, (120, 2))
    y = x @ np.array([[0.9, 0.3], [-0.3, 0.9]]).T
    pairs, _, _ = neighbors.sense(x, RADIUS, K)
    a_pairs, a_d2, a_pen = NUMPY.spacing(pairs, y, 0.3, 1.7)
    b_pairs, b_d2, b_pen = NUMBA.spacing(pairs, y, 0.3, 1.7)
    np.testing.assert_array_equal(a_pairs, b_pairs)
    np.testing.assert_array_equal(a_d2, b_d2)
    np.testing.assert_allclose(b_pen, a_pen, rtol=1e-13, atol=0)
    assert a_pen.max() > 0


@pytest.mark.parametrize("shape", SHAPES)
def test_region_terms_agree(shape):
    y = np.random.default_rng(6).uniform(-3, 3, (200, 2))
    f, pen = NUMPY.region_terms(SHAPES[shape], y, 2.0)
    fk, penk = NUMBA.region_terms(SHAPES[shape], y, 2.0)
    np.testing.assert_allclose(fk, f, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(penk, pen, rtol=1e-13, atol=0)
    assert (f > 0).any() and (f < 0).any()


@pytest.mark.parametrize("shape", SHAPES)
def test_constraint_derivatives_are_the_reference(shape):
    """The one f_l (kernels.constraint) with its gradient and Hessian, against the numpy reference, per shape."""
    region = SHAPES[shape]
    y = np.random.default_rng(7).uniform(-3, 3, (200, 2))
    for got, want in zip(region.evaluate(y), oracles.constraint_terms(region, y), strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(region.values(y), region.evaluate(y)[0])


@pytest.mark.parametrize("shape", ["circle", "square"])
def test_nearest_points_are_the_reference_inside_and_outside(shape):
    """The one closed-form nearest boundary point (kernels.nearest_points), bit for bit the numpy reference,
    for points inside, outside, on the axes and at the centre."""
    region = SHAPES[shape]
    y = np.concatenate([np.random.default_rng(8).uniform(-3, 3, (300, 2)), [[0.0, 0.0], [0.7, 0.0], [0.0, -0.7],
                                                                            [0.5, 0.5], [-3.0, 0.2]]])
    got = region.nearest_boundary_points(y)
    np.testing.assert_array_equal(got, oracles.nearest_boundary_points(region, y))
    inside = region.contains(y)
    assert inside.any() and (~inside).any()
    np.testing.assert_allclose(np.abs(region.values(got)).min(axis=1), 0.0, atol=1e-12)  # on the boundary


def test_wall_vectors_and_observations_agree():
    rng = np.random.default_rng(8)
    walls = [(5.0, 5.5, -3.0, -0.4), (5.0, 5.5, 0.4, 3.0)]
    x = rng.uniform(-1, 8, (200, 2))
    lo, hi = np.array([[5.0, -3.0], [5.0, 0.4]]), np.array([[5.5, -0.4], [5.5, 3.0]])
    assert [tuple(np.r_[a, b][[0, 2, 1, 3]]) for a, b in zip(lo, hi, strict=True)] == walls
    vec, dist = NUMPY.walls(x, lo, hi, 2.0)
    vec_k, dist_k = NUMBA.walls(x, lo, hi, 2.0)
    np.testing.assert_array_equal(vec_k, vec)
    np.testing.assert_array_equal(dist_k, dist)
    assert (dist < 2.0).any() and (dist == 2.0).any()
    v = rng.normal(size=(200, 2))
    _, index, _ = neighbors.sense(x, 1.0, 5)
    assert (index < 0).any() and (index >= 0).any()
    published = rng.normal(size=(2, 13))
    swarm = (np.arange(200) >= 120).astype(int)
    a = NUMPY.observations(x, v, published, swarm, index, vec, dist)
    b = NUMBA.observations(x, v, published, swarm, index, vec, dist)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[130, 4:17], published[1])


@pytest.mark.parametrize("scenario", ["door_circle", "door_square", "tunnel_ellipse", "tunnel_ring"])
def test_controller_kernel_matches_reference(scenario):
    env = make(scenario, num_robots=40, kernels="numpy")
    obs = env.reset_arrays(seed=2)
    ctl = AnalyticController()
    ctl.reset(env)
    for _ in range(150):
        obs = env.step_arrays(ctl.act(obs, env.agent_indices)).observations
    cfg = env.config
    args = (obs, ctl.theta_hat[env.agent_indices], env.region, ctl.gains, cfg.spacing_radius, cfg.k_region,
            cfg.k_spacing, cfg.sensing.k_neighbors)
    ref, fast = control_terms(*args, kernels="numpy"), control_terms(*args, kernels="numba")
    for name in ("u", "s", "delta_eps", "xr_dot", "xr_ddot"):
        a, b = getattr(ref, name), getattr(fast, name)
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-12 * max(1.0, np.abs(a).max()), err_msg=name)


def _trajectory(kernels_choice: str, steps: int = 300) -> np.ndarray:
    env = make("door_circle", num_robots=30, region={"radius": 0.8}, kernels=kernels_choice)
    obs = env.reset_arrays(seed=4)
    ctl = AnalyticController()
    ctl.reset(env)
    assert ctl.kernels == kernels_choice  # the controller's terms follow the environment's kernels
    for _ in range(steps):
        res = env.step_arrays(ctl.act(obs, env.agent_indices))
        obs = res.observations
    return np.concatenate([env.positions.ravel(), obs.ravel(), res.rewards])


def test_whole_episodes_agree_between_numpy_and_numba():
    a, b = _trajectory("numpy"), _trajectory("numba")
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-9)
    assert not np.array_equal(a[:60], _trajectory("numpy", steps=10)[:60])  # the robots moved


def test_kernels_setting_is_checked():
    with pytest.raises(ConfigError, match=r"kernels: 'fortran' is not one of \['numba', 'numpy'\]"):
        make("door_circle", kernels="fortran")
    assert make_backend().name == "numba" and make("door_circle", kernels="auto").core.backend.name == "numba"
    assert make("door_circle", kernels="numpy").core.backend.name == "numpy"  # registered by tests/oracles.py


@pytest.mark.parametrize("shape", ["circle", "square"])
def test_outside_distances_agree(shape):
    outside_distances = NUMPY.outside  # the numpy closed forms (tests/oracles.py)

    region = SHAPES[shape]
    y = np.random.default_rng(9).uniform(-3, 3, (300, 2))
    f = region.values(y)
    C_inv = np.linalg.inv(np.array([[[0.8, 0.4], [-0.4, 0.8]], [[1.5, 0.0], [0.0, 1.5]]]))
    one = np.zeros(len(y), dtype=int)
    ref = outside_distances(region, C_inv[:1], one, y, f)
    fast = NUMBA.outside(region, C_inv[:1], one, y, f)
    np.testing.assert_allclose(fast, ref, rtol=1e-13, atol=1e-15)
    assert (ref == 0).any() and (ref > 0.1).any()
    two = (np.arange(len(y)) % 2).astype(int)  # rows of two swarms, each mapped back with its own C⁻¹
    ref2, fast2 = outside_distances(region, C_inv, two, y, f), NUMBA.outside(region, C_inv, two, y, f)
    np.testing.assert_allclose(fast2, ref2, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(ref2[two == 0], ref[two == 0], rtol=1e-13)


@pytest.mark.parametrize("scenario,formation,spacings", [
    ("level3_door", "crowded", None), ("level4_tunnel", "crowded", None), ("level3_door", "out_of_formation", None),
    ("level3_door", "crowded", (0.8, 0.85, 0.9, 0.95, 1.0)), ("level4_tunnel", "out_of_formation", (0.95, 1.0))])
def test_velocity_commands_are_bit_identical_between_the_backends(scenario, formation, spacings):
    """The learner's path (observation, reward with shaping and either formation term, at one spacing or
    graded over several, flow-velocity actions tracked by the P loop at every 1 ms physics step), in a region
    that scales and in one that turns."""
    out = []
    for choice in ("numba", "numpy"):
        env = make(scenario, kernels=choice, start_time=2.5, learner={"reward": {
            "shaping": 0.5, "formation": formation, "formation_spacings": spacings}})
        obs = env.reset_arrays(seed=3)
        iface = env.core.interface
        rng = np.random.default_rng(0)
        rewards = []
        for _ in range(150):
            prev = iface.potential(env.snapshot)
            res = env.step_arrays(rng.uniform(-1, 1, (len(env.agents), 2)))
            obs = res.observations
            rewards.append(res.rewards.sum())
            if choice == "numpy" and not res.terminated.any():  # the learner's kernels against their references
                np.testing.assert_array_equal(obs, oracles.learner_observations(iface, env.snapshot))
                np.testing.assert_array_equal(res.rewards, oracles.learner_reward(iface, env.snapshot, prev,
                                                                                  env.core.last_forces))
        assert env.region_state.theta != 0.0 or scenario == "level3_door"
        out.append((env.positions, env.velocities, obs, np.array(rewards)))
    for a, b in zip(*out, strict=True):
        np.testing.assert_array_equal(a, b)


_SNAPSHOT_FIELDS = ("x", "v", "rel", "y", "f", "region_penalty", "neighbors", "neighbor_distance", "spacing_penalty",
                    "outside", "wall_vector", "wall_distance")


@pytest.mark.parametrize("scenario,swarms,overrides", [
    ("door_circle", 1, {}),  # walls, a circle (closed-form outside distance)
    ("tunnel_ellipse", 1, {"start_time": 2.5}),  # turning ellipse: the outside distance from the reference
    ("level3_door", 3, {}),  # several swarms in one space, learner interface
    ("door_square", 1, {"sensing": {"radius": 0.25}}),  # spacing wider than sensing: pairs from a wider search
], ids=["door_circle", "tunnel_ellipse", "level3_batch", "wide_spacing"])
def test_fused_pass_equals_the_reference_pass(scenario, swarms, overrides):
    """The one compiled call (regions' states and the observation pass from pymunk's records) against
    the numpy reference on the same bodies, field by field, with the spacing pairs as sets."""
    from swarm_region_env import make_vector
    from swarm_region_env.snapshot import Observer

    venv = make_vector(scenario, num_swarms=swarms, **overrides)
    venv.reset_arrays(seed=2)
    rng = np.random.default_rng(1)
    core = venv.core
    for _ in range(40):
        venv.step_arrays(rng.uniform(-1, 1, (venv.num_rows, 2)) * venv.single_action_space.high)
    fused = core.snapshot
    ref = Observer(core.config, core.region, core.motion, NUMPY).take(core.time, core.world, core.slot,
                                                                      fused.contacts_robot, fused.contacts_wall)
    for name in ("t", "xo", "C", "C_inv", "s", "s_dot", "theta_dot"):
        np.testing.assert_array_equal(getattr(fused.region, name), getattr(ref.region, name), err_msg=name)
    np.testing.assert_array_equal(fused.region.published(), ref.region.published())
    for name in _SNAPSHOT_FIELDS:
        np.testing.assert_allclose(getattr(fused, name), getattr(ref, name), rtol=1e-13, atol=1e-15, err_msg=name)
    assert {tuple(p) for p in fused.spacing_pairs} == {tuple(p) for p in ref.spacing_pairs}
    assert len(fused.spacing_pairs) > 0 and (ref.neighbors >= 0).sum() > 0
    # the paper observation the same call builds: one read-only array for every reader of the snapshot
    with_obs = Observer(core.config, core.region, core.motion, NUMBA, paper_observation=True).take(
        core.time, core.world, core.slot, fused.contacts_robot, fused.contacts_wall)
    expected = NUMPY.observations(ref.rel, ref.v, ref.region.published(), ref.swarm, ref.neighbors, ref.wall_vector,
                                  ref.wall_distance)
    paper = PaperInterface(core.config, NUMBA)
    first, second = paper.observe(with_obs), paper.observe(with_obs)
    np.testing.assert_array_equal(first, expected)
    np.testing.assert_array_equal(second, expected)
    assert first is second and not first.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        first[0, 0] = 1.0


def test_fused_pass_hands_a_sparse_swarm_to_the_tree():
    """Robots so far apart that the grid would not pay: the pass says so and the tree senses."""
    env = make("door_circle", num_robots=4, kernels="numba")
    far = np.array([[0.0, 0.0], [0.2, 0.0], [1e5, 0.0], [1e5, 0.3]])
    env.reset_arrays(seed=0, options={"positions": far})
    snap = env.snapshot
    assert snap.neighbors[0, 0] == 1 and snap.neighbors[2, 0] == 3 and (snap.neighbors[:, 1] == -1).all()
    np.testing.assert_allclose(snap.neighbor_distance[:, 0], [0.2, 0.2, 0.3, 0.3])
    # the pass builds no observation from a neighbour table it did not finish
    core = env.core
    assert core.observer.take(core.time, core.world, core.slot, snap.contacts_robot, snap.contacts_wall
                              ).observation is None
    obs = env.core.interface.observe(snap)
    np.testing.assert_array_equal(obs, NUMPY.observations(snap.rel, snap.v, snap.region.published(), snap.swarm,
                                                           snap.neighbors, snap.wall_vector, snap.wall_distance))


def test_force_and_account_kernels_are_the_reference():
    """Bit for bit: action checks and saturation, the paper's reward, the step's bookkeeping."""
    from swarm_region_env.config import RewardConfig

    rng = np.random.default_rng(3)
    a = rng.normal(0, 150, (500, 2))
    for factor in (1.0, 200.0):  # physical (the box is u_max) and normalized (the box is 1) actions
        box = 200.0 / factor
        u_ref, bad_ref = oracles.force_command(a / factor, box, factor, 200.0)
        u, bad = kernels.force_command(a / factor, box, factor, 200.0)
        np.testing.assert_array_equal(u, u_ref)
        assert bad == bad_ref == -1 and (np.hypot(*u.T) > 199.0).any()
        assert (np.abs(u) <= 200.0).all() and (np.abs(a) > 200.0).any()  # some were clipped to the box
    a[7, 1] = np.nan
    assert kernels.force_command(a, 200.0, 1.0, 200.0)[1] == oracles.force_command(a, 200.0, 1.0, 200.0)[1] == 7
    region, spacing = rng.uniform(0, 5, 500), rng.uniform(0, 5, 500)
    cr, cw = rng.integers(0, 3, 500), rng.integers(0, 2, 500)
    weights = RewardConfig(w_effort=1e-4, w_collision=2.0)
    np.testing.assert_array_equal(NUMBA.paper_reward(region, spacing, u, cr, cw, weights, 0.002),
                                  NUMPY.paper_reward(region, spacing, u, cr, cw, weights, 0.002))
    swarm, slot = np.repeat(np.arange(5), 100), np.tile(np.arange(100), 5)
    order = rng.permutation(500)
    out = []
    for backend in (NUMPY, NUMBA):
        returns, paper_returns = np.ones((5, 100)), np.zeros((5, 100))
        cols = backend.account(region[order], spacing[order], swarm[order], slot[order], returns, paper_returns,
                               np.array([True, False, True, False, False]), cr, cw, spacing, 2.5)
        out.append((returns, paper_returns, *cols))
    for x, y in zip(*out, strict=True):
        np.testing.assert_array_equal(x, y)
    assert out[0][2].sum() == 200 and out[0][0][swarm[order[0]], slot[order[0]]] == 1.0 + region[order[0]]


def test_clock_tick_kernel_is_the_reference():
    """The swarms' clocks: steps advanced where live, t0 + steps·dt and the time-up flags, bit for bit."""
    rng = np.random.default_rng(5)
    steps = rng.integers(0, 600, 64)
    done = rng.random(64) < 0.3
    t0 = rng.uniform(0, 7, 64)
    out = {}
    for name, backend in BACKENDS.items():
        before = steps.copy()
        out[name] = backend.tick(before, done, t0, 0.02, 500)
        np.testing.assert_array_equal(before, steps)  # a new value, the old one untouched
    for a, b in zip(out["numpy"], out["numba"], strict=True):
        np.testing.assert_array_equal(a, b)
    s, time, ending, any_ending = out["numba"]
    np.testing.assert_array_equal(time, t0 + s * 0.02)
    assert (s - steps == ~done).all() and ending.any() and any_ending and not ending[done].any()


def test_clocks_are_replaced_not_edited():
    from swarm_region_env.clock import Clocks

    clock = Clocks.stopped(3, 0.02, 2)
    assert clock.done.all() and clock.tick(NumpyBackend).clock.steps.tolist() == [0, 0, 0]
    live = clock.started(1, 4.0)
    assert clock.done.all() and live.done.tolist() == [True, False, True]  # the old value is unchanged
    tick = live.tick(NumpyBackend)
    assert live.steps.tolist() == [0, 0, 0] and tick.clock.steps.tolist() == [0, 1, 0]
    assert tick.time[1] == 4.02 and not tick.any_time_up
    last = tick.clock.tick(NumpyBackend)
    assert last.time_up.tolist() == [False, True, False] and last.any_time_up
    assert last.clock.ended(last.time_up).done.all() and not last.clock.done[1]


def test_fused_pass_constants_are_one_named_structure_typed_without_their_values():
    """take_pass reads the scenario's constants by name from one PassConstants. Two scenarios that differ only
    in values share its numba type (so one compiled take_pass serves both); a missing or unknown field is
    refused with the fields' names."""
    import numba

    def constants(**overrides):
        core = make("door_circle", num_robots=12, **overrides).core
        return numba.typeof(Backend.pass_constants(core.config, core.region, core.motion, paper_observation=True))

    first = constants()
    assert first == constants(**{"region.radius": 2.0, "sensing.radius": 0.7, "k_spacing": 3.0})
    assert list(first.field_dict)[:3] == ["start", "velocity", "theta"]
    with pytest.raises(TypeError, match=r"missing fields \['velocity', .*unknown fields \['speed'\]"):
        kernels.PassConstants(start=np.zeros(2), speed=np.zeros(2))


def test_contact_counts_kernel_is_the_reference():
    """kernels.count_contacts, a physics step at a time, against the numpy reference over random arbiter
    records: robot–robot and robot–wall arbiters, the static body, arbiters without contacts, several swarms."""
    rng = np.random.default_rng(5)
    for trial in range(30):
        n, K, steps = int(rng.integers(1, 40)), int(rng.integers(1, 4)), int(rng.integers(1, 5))
        swarm = np.sort(rng.integers(0, K, n))
        ids = rng.permutation(np.arange(100, 100 + n))  # the body id of each row; 7 is the static body's
        order = np.argsort(ids, kind="stable")
        sorted_ids = ids[order]

        def rows_of(body_ids, sorted_ids=sorted_ids, order=order, n=n):
            pos = np.clip(np.searchsorted(sorted_ids, body_ids), 0, n - 1)
            return np.where(sorted_ids[pos] == body_ids, order[pos], -1)

        records = []
        for _ in range(steps):
            A = int(rng.integers(0, 3 * n + 1))
            bodies = np.append(ids, 7)
            rec = np.column_stack([rng.choice(bodies, A), rng.choice(ids, A), rng.integers(0, 2, A),
                                   rng.integers(0, 3, A)]).astype(np.int64)
            records.append(rec[rec[:, 0] != rec[:, 1]])
        robot, wall = np.zeros(n, np.int64), np.zeros(n, np.int64)
        new_pairs, new_walls = np.zeros(K, np.int64), np.zeros(K, np.int64)
        scratch = np.empty((2, n), np.int64)
        for rec in records:
            kernels.count_contacts(rec.reshape(-1), sorted_ids, order, swarm, (robot, wall, new_pairs, new_walls),
                                   scratch)
        expected = oracles.contact_counts(records, rows_of, swarm, n, K)
        for got, want in zip((robot, wall, new_pairs, new_walls), expected, strict=True):
            np.testing.assert_array_equal(got, want, err_msg=f"trial {trial}")


def test_step_floor_makes_the_steps_compiled_calls():
    """benchmarks/step_floor.py's floor (the array step's compiled calls back to back, docs/performance.md)
    computes what the engine's step computes: the same observation and reward after each of a few steps."""
    from baselines.bench import SCALED
    from benchmarks.step_floor import floor_step

    engine, bare = (make("door_circle", num_robots=12, **SCALED) for _ in range(2))
    engine.reset_arrays(seed=3)
    bare.reset_arrays(seed=3)
    actions = np.random.default_rng(0).uniform(-1, 1, (12, 2))
    floor = floor_step(bare, actions)
    for _ in range(5):
        res = engine.step_arrays(actions)
        obs, reward = floor()
        np.testing.assert_array_equal(obs, res.observations)
        np.testing.assert_array_equal(reward, res.rewards)


def test_rows_of_finds_each_body_id_and_marks_the_others():
    """kernels.rows_of, the world's id → row lookup (its contact counting's too), against a dict."""
    rng = np.random.default_rng(5)
    for n in (0, 1, 7, 300):
        ids = rng.choice(10_000, size=n, replace=False).astype(np.int64)
        order = np.argsort(ids, kind="stable")
        queries = np.concatenate([ids, rng.integers(10_000, 20_000, 5), [-1, 0]]).astype(np.int64)
        rng.shuffle(queries)
        row = {int(i): r for r, i in enumerate(ids)}
        expected = [row.get(int(q), -1) for q in queries]
        np.testing.assert_array_equal(kernels.rows_of(queries, ids[order], order), expected)
