"""The paper's controller: its theorem (V̇, eq. 20), no identities, locality, adaptation."""

import numpy as np
import pytest

from baselines.analytic import AnalyticController, control_terms
from swarm_region_env import make
from swarm_region_env.metrics import lyapunov, lyapunov_rate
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


def _lyapunov_series(dt, t0=0.2, t1=2.5):
    """V and eq. 20's dV/dt over [t0, t1] in free space, region shrinking 1 → 0.6 on a quintic ramp."""
    ramp = {"knots": [[0.5, 1.0], [2.5, 0.6]]}
    env = make(num_robots=40, obstacle={"kind": "none"}, substeps=1, physics_dt=dt, motion={"s1": ramp, "s2": ramp})
    obs = env.reset_arrays(seed=1)
    ctrl = AnalyticController()
    ctrl.reset(env)
    g = ctrl.gains
    V, rate = [], []
    while env.time < t1 - 1e-9:
        a = ctrl.act(obs, env.agent_indices)
        if env.time >= t0 - 1e-9:
            region, spacing = env.current_penalties()
            terms = ctrl.last
            V.append(lyapunov(terms.s, ctrl.last_theta_hat, env.world.masses, env.world.damping, region, spacing,
                              g.alpha, g.gamma, g.k_p, np.asarray(g.L)))
            rate.append(lyapunov_rate(terms.s, terms.delta_eps, env.world.damping, g.K_s, g.k_p))
            assert np.linalg.norm(terms.u, axis=1).max() < env.config.u_max
        res = env.step_arrays(a)
        assert res.infos["contacts"].sum() == 0
        obs = res.observations
    return np.array(V), np.array(rate)


def test_lyapunov_rate_matches_eq20_and_v_decreases_in_free_space():
    errors = []
    for dt in (1e-3, 5e-4):
        V, rate = _lyapunov_series(dt)
        # V never increases, step by step
        assert np.all(np.diff(V) <= 0)
        predicted = np.sum(0.5 * (rate[1:] + rate[:-1])) * dt
        errors.append(abs((V[-1] - V[0]) / predicted - 1.0))
    # Measured ΔV matches ∫ eq. 20 to a few percent, and the gap is the first-order
    # integration error of the physics step: it halves with the step.
    assert errors[1] < 0.03
    assert 1.6 < errors[0] / errors[1] < 2.6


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
