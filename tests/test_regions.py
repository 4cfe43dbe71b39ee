"""Region functions and schedules against finite differences and the paper's numbers."""

import numpy as np
import pytest

from swarm_region_env.config import load_config
from swarm_region_env.motion import RegionMotion, frame_matrices, rotation
from swarm_region_env.schedules import Schedule
from tests.conftest import SHAPES
from tests.oracles import schedule_at_times


@pytest.mark.parametrize("name", SHAPES)
def test_gradient_and_hessian_match_finite_differences(name):
    region = SHAPES[name]
    y = np.random.default_rng(0).uniform(-3, 3, (50, 2))
    _f, grad, hess = region.evaluate(y)
    h = 1e-6
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        fp, gp, _ = region.evaluate(y + e)
        fm, gm, _ = region.evaluate(y - e)
        np.testing.assert_allclose(grad[..., k], (fp - fm) / (2 * h), rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(hess[..., k], (gp - gm) / (2 * h), rtol=1e-6, atol=1e-5)


def test_paper_values():
    f, _, _ = SHAPES["circle"].evaluate(np.array([[1.5, 0.0], [0.0, 0.0]]))
    np.testing.assert_allclose(f[:, 0], [0.0, -1.0])
    f, _, _ = SHAPES["square"].evaluate(np.array([[1.4, 0.5]]))
    np.testing.assert_allclose(f[0], [0.0, 0.25 - 1.96])  # f1 = y1² − c², f2 = y2² − c²
    ring = SHAPES["ring"]
    assert ring.contains(np.array([[0.8, 0.0]]))[0]  # between hole and outer ellipse
    assert not ring.contains(np.array([[0.0, 0.0]]))[0]  # in the hole
    assert not ring.contains(np.array([[1.3, 0.0]]))[0]


@pytest.mark.parametrize("name", SHAPES)
def test_boundaries_lie_on_the_region_edge(name):
    region = SHAPES[name]
    for curve in region.boundaries:
        assert np.abs(np.max(region.values(curve), axis=1)).max() < 1e-9


@pytest.mark.parametrize("name", SHAPES)
def test_nearest_boundary_point_is_nearest(name):
    region = SHAPES[name]
    y = np.random.default_rng(1).uniform(-4, 4, (40, 2))
    q = region.nearest_boundary_points(y)
    d = np.linalg.norm(y - q, axis=1)
    dense = np.concatenate(region.boundaries)
    brute = np.min(np.linalg.norm(y[:, None] - dense[None], axis=2), axis=1)
    assert np.all(d <= brute + 1e-12) and np.all(brute - d < 2e-3)


def test_nearest_boundary_point_is_exact_for_circle_and_square():
    y = np.random.default_rng(2).uniform(-4, 4, (400, 2))
    d_circle = np.linalg.norm(y - SHAPES["circle"].nearest_boundary_points(y), axis=1)
    np.testing.assert_allclose(d_circle, np.abs(np.linalg.norm(y, axis=1) - 1.5), atol=1e-12)
    c = 1.4
    q = SHAPES["square"].nearest_boundary_points(y)
    assert np.allclose(np.max(np.abs(q), axis=1), c)  # on the boundary
    inside = np.all(np.abs(y) < c, axis=1)
    expected = np.where(inside, c - np.max(np.abs(y), axis=1),
                        np.linalg.norm(np.maximum(np.abs(y) - c, 0.0), axis=1))
    np.testing.assert_allclose(np.linalg.norm(y - q, axis=1), expected, atol=1e-12)
    assert inside.any() and (~inside).any()


@pytest.mark.parametrize("ramp", ["quintic", "linear"])
def test_schedule_derivatives_match_finite_differences(ramp):
    sched = Schedule.from_knots([(4, 1.0), (8, 0.5), (10, 0.5), (14, 1.0)], ramp)
    t = np.linspace(0.01, 15.99, 777)
    t = t[np.min(np.abs(t[:, None] - np.array([4, 8, 10, 14])[None]), axis=1) > 1e-3]
    h = 1e-5
    at = np.array([sched.at(x) for x in t])
    plus, minus = np.array([sched.at(x + h) for x in t]), np.array([sched.at(x - h) for x in t])
    np.testing.assert_allclose(at[:, 1], (plus[:, 0] - minus[:, 0]) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(at[:, 2], (plus[:, 1] - minus[:, 1]) / (2 * h), atol=1e-4)


@pytest.mark.parametrize("ramp", ["quintic", "linear"])
def test_schedule_at_holds_outside_the_knots_and_batches_bit_for_bit(ramp):
    sched = Schedule.from_knots([(4, 1.0), (8, 0.5), (10, 0.5), (14, 1.0)], ramp)
    assert sched.at(-1.0) == (1.0, 0.0, 0.0) and sched.at(3.999) == (1.0, 0.0, 0.0)
    assert sched.at(9.0) == (0.5, 0.0, 0.0) and sched.at(14.0) == (1.0, 0.0, 0.0) and sched.at(99) == (1.0, 0, 0)
    assert sched.at(6.0)[0] == pytest.approx(0.75)  # half way up a symmetric ramp
    t = np.concatenate([np.random.default_rng(0).uniform(-2, 18, 500), [4.0, 8.0, 10.0, 14.0]])
    batch = np.stack(schedule_at_times(sched, t), axis=1)
    np.testing.assert_array_equal(batch, np.array([sched.at(float(x)) for x in t]))
    single = Schedule.from_knots([(2.0, 0.3)], ramp)
    np.testing.assert_array_equal(np.stack(schedule_at_times(single, t), 1), np.array([single.at(float(x)) for x in t]))


def test_door_schedule_hits_breakpoints():
    motion = RegionMotion(load_config("door_circle").motion)
    for t, s in [(0, 1.0), (4, 1.0), (6, 0.75), (8, 0.5), (10, 0.5), (14, 1.0), (16, 1.0)]:
        st = motion(t)
        np.testing.assert_allclose(st.s, [s, s], atol=1e-12)
    np.testing.assert_allclose(motion(3.0).xo, [3.0, 0.0])
    for t in (4, 8, 10, 14):  # quintic ramps start and end at rest
        assert abs(motion(t).s_dot[0]) < 1e-12 and abs(motion(t).s_ddot[0]) < 1e-9


def test_tunnel_schedule_hits_breakpoints():
    motion = RegionMotion(load_config("tunnel_ellipse").motion)
    for t, th in [(0, 0.0), (2, 0.0), (3, np.pi / 4), (4, np.pi / 2), (8, np.pi / 2), (10, 0.0), (12, 0.0)]:
        assert motion(t).theta == pytest.approx(th, abs=1e-12)


def test_frame_derivatives_match_finite_differences():
    motion = RegionMotion(load_config("tunnel_ellipse", motion={"s1": {"knots": [[1, 1], [5, 0.6]]}}).motion)
    t, h = 3.1, 1e-5

    def C(tt):
        st = motion(tt)
        return frame_matrices(st.theta, st.theta_dot, st.theta_ddot, st.s, st.s_dot, st.s_ddot)

    c, cd, cdd = C(t)
    np.testing.assert_allclose(cd, (C(t + h)[0] - C(t - h)[0]) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(cdd, (C(t + h)[1] - C(t - h)[1]) / (2 * h), atol=1e-5)
    st = motion(t)
    np.testing.assert_allclose(c, rotation(st.theta) @ np.diag(1 / st.s))


@pytest.mark.parametrize("name", SHAPES)
def test_values_alone_equal_the_full_evaluation(name):
    y = np.random.default_rng(2).uniform(-3, 3, (30, 2))
    np.testing.assert_array_equal(SHAPES[name].values(y), SHAPES[name].evaluate(y)[0])


def test_inverse2_matches_numpy():
    from swarm_region_env.motion import inverse2

    m = np.random.default_rng(3).normal(size=(2, 2))
    np.testing.assert_allclose(inverse2(m), np.linalg.inv(m), rtol=1e-12)


def test_only_shapes_with_their_own_nearest_point_formula_take_the_closed_form():
    from swarm_region_env import kernels
    from swarm_region_env.regions import CLOSED_FORMS

    closed = {name for name, r in SHAPES.items() if r.closed_form is not None}
    assert closed == set(CLOSED_FORMS) == {"circle", "square"}
    for name, region in SHAPES.items():
        assert region.closed_form_kind == CLOSED_FORMS.get(name, -1)
    y = np.array([[3.0, 0.5]])
    f = SHAPES["ellipse"].values(y)
    with pytest.raises(ValueError, match="'ellipse' has no closed-form nearest point"):
        kernels.outside_distances(y, f, np.eye(2)[None], np.zeros(1, dtype=np.int64), "ellipse", 1.0)
    # the compiled branch of a code without a formula gives no distance, not a square's
    out = np.empty(1)
    kernels._outside_distances(y, f, np.eye(2)[None], np.zeros(1, dtype=np.int64), 7, 1.0, out)
    assert np.isnan(out[0])


def test_one_regions_frame_is_the_batched_kernels_and_the_references():
    """frame_matrices (one state, RegionState.frame) is the kernels' frame: equal bit for bit to the batched
    region states and to the numpy reference (tests/oracles.py's frame_batch), turning and scaling."""
    from tests.oracles import frame_batch

    motion = RegionMotion(load_config("tunnel_ellipse", motion={"s1": {"knots": [[1, 1], [5, 0.6]]}}).motion)
    t = np.linspace(0.0, 12.0, 97)
    states = motion.states(t)
    ref = frame_batch(states.theta, states.theta_dot, states.theta_ddot, states.s, states.s_dot, states.s_ddot)
    for i, ti in enumerate(t):
        st = motion(ti)
        for got, batched, want in zip(frame_matrices(st.theta, st.theta_dot, st.theta_ddot, st.s, st.s_dot,
                                                     st.s_ddot), (states.C, states.C_dot, states.C_ddot), ref,
                                      strict=False):
            np.testing.assert_array_equal(got, batched[i])
            np.testing.assert_array_equal(got, want[i])
