"""The paper's controller: its theorem (V̇, eq. 20), no identities, locality, adaptation."""

import numpy as np
import pytest

from baselines.analytic import AnalyticController, control_terms
from baselines.theorem import lyapunov_series
from swarm_region_env import make
from swarm_region_env.motion import to_region_frame

FREE = {"obstacle": {"kind": "none"}, "substeps": 1}


def _step(env, ctrl, obs):
    a = ctrl.act(obs, env.agent_indices)
    res = env.step_arrays(a)
    return res.observations[~res.terminated], res


def test_observation_alone_gives_the_controller_the_true_state():
    """Δξ, Δρ from the observation equal those from the simulator's exact state."""
    env = make(num_robots=60, **FREE)
    obs = env.reset_arrays(seed=0)
    ctrl = AnalyticController()
    ctrl.reset(env)
    terms = ctrl.terms(obs, env.agent_indices)
    st = env.region_state
    y = to_region_frame(st, env.positions)
    f, grad, _ = env.region.evaluate(y)
    d_xi = np.einsum("nm,nmi->ni", np.maximum(f, 0), grad)
    r = env.config.spacing_radius
    diff = y[:, None] - y[None]
    g = np.maximum(r**2 - np.einsum("ijk,ijk->ij", diff, diff), 0)
    np.fill_diagonal(g, 0)
    d_rho = np.einsum("ij,ijk->ik", g, -2 * diff)
    g_ = ctrl.gains
    np.testing.assert_allclose(terms.delta_eps, g_.alpha * d_xi + g_.gamma * d_rho, atol=1e-12)


def test_lyapunov_rate_matches_eq20_and_v_decreases_in_free_space():
    """Measured ΔV equals ∫ eq. 20 to the integration error of semi-implicit Euler: within 0.5 % at a
    1 ms step (0.3 % measured), halving with the step, and within 1 % at the default control period.
    pymunk's own explicit order gave 4.2 % at 1 ms and 6.6 % at the old default."""
    fine, coarse = lyapunov_series(5e-4), lyapunov_series(1e-3)
    for series in (fine, coarse):
        assert series.monotone and series.contacts == 0 and series.peak_force < 200.0
    assert abs(coarse.gap) < 0.005
    assert 1.6 < coarse.gap / fine.gap < 2.4  # first order
    cfg = make().config
    default = lyapunov_series(cfg.physics_dt, cfg.substeps)
    assert default.monotone and abs(default.gap) < 0.01


def _trajectory(positions, order, steps=300):
    env = make(num_robots=len(positions), **FREE)
    obs = env.reset_arrays(seed=0, options={"positions": positions[order]})
    ctrl = AnalyticController()
    ctrl.reset(env)
    xs = []
    for _ in range(steps):
        obs, _ = _step(env, ctrl, obs)
        xs.append(env.positions)
    return np.stack(xs), ctrl.theta_hat


def test_relabelling_permutes_trajectories_and_nothing_else():
    env = make(num_robots=40, **FREE)
    env.reset_arrays(seed=4)
    x0 = env.positions
    perm = np.random.default_rng(0).permutation(40)
    a, theta_a = _trajectory(x0, np.arange(40))
    b, theta_b = _trajectory(x0, perm)
    np.testing.assert_allclose(b, a[:, perm], atol=1e-9, rtol=0)
    np.testing.assert_allclose(theta_b, theta_a[perm], atol=1e-9, rtol=0)


def _run_until(env, t_end, seed=2):
    obs = env.reset_arrays(seed=seed)
    ctrl = AnalyticController()
    ctrl.reset(env)
    res = None
    while env.time < t_end - 1e-9:
        obs, res = _step(env, ctrl, obs)
    return ctrl, obs, res


def test_removing_a_robot_changes_only_its_spacing_neighbours_controls():
    leave_at, n = 0.5, 100
    kw = dict(num_robots=n, **FREE)
    base = make(**kw)
    ctrl_base, obs_base, _ = _run_until(base, leave_at)
    y = to_region_frame(base.region_state, base.positions)
    within = np.linalg.norm(y[:, None] - y[None], axis=2) < base.config.spacing_radius
    victim = int(np.argmax(within.sum(axis=1)))  # the robot with most spacing neighbours

    gone = make(**kw, events=[{"time": leave_at, "kind": "leave", "robot": victim}])
    ctrl_gone, obs_gone, res = _run_until(gone, leave_at)
    assert res.terminated[victim] and f"robot_{victim}" not in gone.agents
    others = np.arange(n) != victim
    np.testing.assert_array_equal(base.positions[others], gone.positions)
    u_base = ctrl_base.terms(obs_base, base.agent_indices).u
    u_gone = ctrl_gone.terms(obs_gone, gone.agent_indices).u
    near = within[victim][others]
    changed = np.any(u_base[others] != u_gone, axis=1)
    assert near.sum() >= 2
    np.testing.assert_array_equal(changed, near)


def test_joining_robot_is_controlled_from_its_first_step():
    env = make(num_robots=30, **FREE, events=[{"time": 0.2, "kind": "join", "position": [0.0, 0.0]}])
    obs = env.reset_arrays(seed=0)
    ctrl = AnalyticController()
    ctrl.reset(env)
    while env.time < 0.2 - 1e-9:
        obs, res = _step(env, ctrl, obs)
    assert res.agents[-1] == "robot_30" and obs.shape[0] == 31
    obs, _ = _step(env, ctrl, obs)
    assert np.any(env.last_forces[-1] != 0)


def test_adaptation_from_true_parameters_stays_close():
    env = make(num_robots=40, obstacle={"kind": "none"}, duration=6.0)
    obs = env.reset_arrays(seed=0)
    from swarm_region_env.config import ControllerConfig

    ctrl = AnalyticController(ControllerConfig(theta_hat0=(1.0, 0.5)))
    ctrl.reset(env)
    while env.agents:
        obs, _ = _step(env, ctrl, obs)
    np.testing.assert_allclose(ctrl.theta_hat[:, 0], 1.0, atol=0.05)
    np.testing.assert_allclose(ctrl.theta_hat[:, 1], 0.5, atol=0.05)


@pytest.mark.slow
def test_tracking_converges_with_the_papers_initial_estimate_without_parameter_convergence():
    env = make(num_robots=40, obstacle={"kind": "none"}, duration=12.0, motion={"s1": {"knots": [[0, 1]]},
               "s2": {"knots": [[0, 1]]}})
    obs = env.reset_arrays(seed=0)
    ctrl = AnalyticController()
    ctrl.reset(env)
    s_start = None
    while env.agents:
        obs, _ = _step(env, ctrl, obs)
        if s_start is None:
            s_start = np.abs(ctrl.last.s).max()
    s_end = np.linalg.norm(ctrl.last.s, axis=1).max()
    assert s_end < 0.02 and s_end < 0.1 * s_start
    # θ̂ moved from (0.5, 0) but need not reach (1, 0.5)
    assert np.abs(ctrl.theta_hat - [1.0, 0.5]).max() > 0.05


def test_control_terms_empty_swarm():
    env = make(num_robots=3)
    env.reset_arrays(seed=0)
    c = AnalyticController()
    c.reset(env)
    t = control_terms(np.zeros((0, env.observation_space("robot_0").shape[0])), np.zeros((0, 2)), env.region,
                      c.gains, 0.3, 1.0, 1.0, env.k_neighbors)
    assert t.u.shape == (0, 2)


HELD_HALF = {"motion": {"s1": {"knots": [[0.0, 0.5]]}, "s2": {"knots": [[0.0, 0.5]]}}, "obstacle": {"kind": "none"},
             "duration": 10.0}


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["door_circle", "door_square"])
def test_region_held_at_half_scale_settles_without_collision(scenario):
    """The region held at s = 0.5 for 10 s: pymunk's explicit order left the square at max‖s‖ = 0.097
    with 7 collisions and the force saturated at 200 N; semi-implicit Euler settles it. Robots that
    start moving with the region never touch; from rest (the default), packed 3.5 cm apart while the
    region already moves at 1 m/s, a few touch during the first 0.25 s of acceleration only."""
    from baselines.rollout import run_episode

    for velocity in ("flow", "rest"):
        env = make(scenario, **HELD_HALF, start={"velocity": velocity})
        roll = run_episode(env, AnalyticController(), seed=0)
        m = roll.summary
        assert m["final_max_s"] < 0.01 and m["final_fraction_inside"] == 1.0
        assert m["peak_force"] < env.config.action.u_max
        if velocity == "flow":
            assert m["collisions"] == 0
        else:
            began = env.episode_metrics.series("collisions_began")
            late = np.asarray(env.episode_metrics.times) > 0.25
            assert m["collisions"] <= 5 and not began[late].any()


def test_flow_start_moves_with_the_region():
    from swarm_region_env.motion import flow_velocity

    env = make(num_robots=20, scale_geometry=True, start={"velocity": "flow"}, motion={
        "theta": {"knots": [[0.0, 0.3]]}, "s1": {"knots": [[-1.0, 0.8], [1.0, 1.2]]}})
    env.reset_arrays(seed=0)
    st = env.region_state
    assert st.s_dot[0] > 0
    np.testing.assert_allclose(env.velocities, flow_velocity(st, env.positions), rtol=1e-12)
    # a point moving with the flow keeps its region-frame position, to first order in dt
    dt = 1e-6
    y0 = to_region_frame(st, env.positions)
    y1 = to_region_frame(env.motion(dt), env.positions + dt * env.velocities)
    np.testing.assert_allclose(y1, y0, atol=1e-10)
