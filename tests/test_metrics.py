"""The metrics module on its own: per-swarm step metrics against brute force, the episode record,
the summary's convergence and averages, the Lyapunov function's parts."""

import math

import numpy as np
import pytest

from swarm_region_env import make_vector
from swarm_region_env.backend import make_backend
from swarm_region_env.metrics import STEP_KEYS, EpisodeMetrics, EpisodeRecord, lyapunov, lyapunov_rate, state_metrics


@pytest.fixture(scope="module")
def moved():
    """Three swarms after some random steps, their snapshot and the forces of the last step."""
    venv = make_vector(num_swarms=3, num_robots=20, scale_geometry=True)
    venv.reset_arrays(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(30):
        venv.step_arrays(rng.uniform(-0.3, 0.3, (venv.num_rows, 2)))
    return venv.core.snapshot, venv.core.last_forces, venv.config


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_step_metrics_per_swarm_equal_brute_force(moved, backend):
    snap, forces, cfg = moved
    lost = np.array([0.0, 2.0, 0.0])
    row = make_backend(backend).step_metrics(snap, forces, 0.002, cfg.spacing_radius, cfg.inside_tolerance, True, 3.0,
                                             np.array([1, 0, 2]), np.array([0, 0, 1]), lost)
    col = {k: i for i, k in enumerate(STEP_KEYS)}
    for k in range(3):
        rows = snap.swarm == k
        n = rows.sum()
        out, x = snap.outside[rows], snap.x[rows]
        pairs = snap.spacing_pairs[snap.swarm[snap.spacing_pairs[:, 0]] == k]
        d = np.linalg.norm(snap.y[pairs[:, 0]] - snap.y[pairs[:, 1]], axis=1)
        f = np.linalg.norm(forces[rows], axis=1)
        expected = {
            "robots": n, "lost": lost[k], "fraction_inside": np.sum(out <= cfg.inside_tolerance) / (n + lost[k]),
            "fraction_strictly_inside": np.sum(snap.f[rows].max(axis=1) <= 0) / (n + lost[k]),
            "max_outside_distance": out.max(), "min_pair_distance_over_rs": min(d.min() / cfg.spacing_radius, 1.0),
            "min_pair_distance": np.min(snap.neighbor_distance[rows, 0]),
            "centroid_lag": snap.region.xo[k, 0] - x[:, 0].mean(), "robots_before_obstacle": np.sum(x[:, 0] < 3.0),
            "max_force": f.max(), "mean_force": f.mean(), "effort": np.sum(f**2) * 0.002,
            "collisions_began": [1, 0, 2][k], "wall_hits_began": [0, 0, 1][k], "time": snap.region.t[k],
        }
        for key, value in expected.items():
            assert row[k, col[key]] == pytest.approx(value, rel=1e-12, abs=1e-15), (key, k)


def test_state_metrics_distribution(moved):
    snap, _, _ = moved
    m = state_metrics(snap, 1)
    out = snap.outside[snap.swarm == 1]
    assert m["outside_distance_p90"] == pytest.approx(np.percentile(out, 90))
    assert m["mean_outside_distance"] == pytest.approx(out[out > 0].mean() if (out > 0).any() else 0.0)
    assert m["spacing_violations"] == int(np.sum(snap.swarm[snap.spacing_pairs[:, 0]] == 1))


def _episode(fractions, dt=0.1):
    data = np.zeros((len(fractions), len(STEP_KEYS)))
    data[:, STEP_KEYS.index("time")] = dt * np.arange(1, len(fractions) + 1)
    data[:, STEP_KEYS.index("fraction_inside")] = fractions
    data[:, STEP_KEYS.index("max_force")] = np.linspace(1, 5, len(fractions))
    data[:, STEP_KEYS.index("collisions_began")] = [1, 0] * (len(fractions) // 2) + [0] * (len(fractions) % 2)
    return EpisodeMetrics(data)


def test_summary_convergence_time_average_and_totals():
    ep = _episode([0.5, 0.9, 0.96, 0.97, 1.0, 1.0])
    s = ep.summary()
    assert s["time_to_convergence"] == pytest.approx(0.3) and s["converged"] is True
    assert s["time_avg_fraction_inside"] == pytest.approx(np.mean([0.5, 0.9, 0.96, 0.97, 1.0, 1.0]))
    assert s["peak_force"] == 5.0 and s["collisions"] == 3 and s["steps"] == 6
    never = _episode([0.5, 0.99, 0.5]).summary()
    assert never["time_to_convergence"] == math.inf and never["converged"] is False  # inf, never NaN
    assert all(not (isinstance(v, float) and math.isnan(v)) for v in never.values())


def test_episode_record_keeps_each_swarms_own_episode():
    rec = EpisodeRecord(2)
    for step in range(5):
        rec.add(np.full((2, len(STEP_KEYS)), float(step)))
        if step == 2:
            rec.restart([1])  # swarm 1 is reset after its third step
    assert rec.steps(0) == 5 and rec.steps(1) == 2
    assert rec.episode(0).series("time").tolist() == [0, 1, 2, 3, 4]
    assert rec.episode(1).series("time").tolist() == [3, 4]
    rec.restart([0])
    assert rec.steps(0) == 0 and len(rec._rows) == 2  # rows no episode needs are dropped


def test_lyapunov_terms_and_rate():
    s = np.array([[1.0, 0.0], [0.0, 2.0]])
    theta_hat = np.array([[1.0, 0.5], [0.5, 0.5]])
    V = lyapunov(s, theta_hat, np.ones(2), np.full(2, 0.5), np.array([0.1, 0.0]), np.array([0.2, 0.2]), alpha=5,
                 gamma=15, k_p=100, L=np.array([0.05, 0.05]))
    kinetic, adaptation = 0.5 * (1 + 4), 0.5 * 0.25 / 0.05
    assert V == pytest.approx(kinetic + adaptation + 0.5 * 5 * 100 * 0.1 + 0.25 * 15 * 100 * 0.4)
    rate = lyapunov_rate(s, np.array([[0.1, 0.0], [0.0, 0.0]]), np.full(2, 0.5), K_s=1.0, k_p=100)
    assert rate == pytest.approx(-(1.5 * 1 + 1.5 * 4) - 100 * 0.01)


def test_bootstrap_interval_is_the_per_resample_definition():
    from scipy.stats import trim_mean

    from baselines.results import median, statistics

    v = np.random.default_rng(3).normal(size=7)
    rng = np.random.default_rng(0)
    boots = [trim_mean(rng.choice(v, v.size), 0.25) for _ in range(300)]
    st = statistics([*v, float("nan"), None], bootstrap=300)
    assert st["ci_low"] == np.percentile(boots, 2.5) and st["ci_high"] == np.percentile(boots, 97.5)
    assert st["iqm"] == trim_mean(v, 0.25) and st["median"] == median([*v, None, float("inf")])
    assert median([None, float("nan")]) is None and statistics([])["iqm"] is None


def test_leaderboard_interval_does_not_depend_on_numpys_global_generator():
    pytest.importorskip("rliable")
    from baselines.leaderboard import iqm_interval

    scores = np.array([-3.2, -2.3, -1.9, -2.5, -1.8, -2.0])
    first = iqm_interval(scores, reps=300)
    np.random.seed(5)
    before = np.random.random()
    np.random.seed(5)
    assert iqm_interval(scores, reps=300) == first
    assert np.random.random() == before  # the caller's generator is left where it was
    assert first[1] <= first[0] <= first[2]
