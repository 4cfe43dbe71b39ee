"""The four paper scenarios, full length, default configs, analytic baseline (marked slow).

The bounds and where they come from: baselines/bounds.py.
"""

import numpy as np
import pytest

from baselines.analytic import AnalyticController
from baselines.bounds import BOUNDS
from baselines.rollout import run_episode
from swarm_region_env import make


@pytest.mark.slow
@pytest.mark.parametrize("scenario", list(BOUNDS))
def test_full_episode_meets_the_theorem_bounds(scenario):
    env = make(scenario)
    roll = run_episode(env, AnalyticController(), seed=0)
    s_max, de_max, min_rs, within, strictly, walls = BOUNDS[scenario]
    m = roll.summary
    assert np.isfinite(env.positions).all()
    assert env.episode_metrics.series("robots_inside_walls").max() == 0
    assert m["final_max_s"] < s_max
    assert m["final_max_delta_eps"] < de_max
    assert m["final_min_pair_distance_over_rs"] >= min_rs
    assert m["final_fraction_inside"] >= within
    assert m["final_fraction_strictly_inside"] >= strictly
    assert m["wall_contacts"] <= walls
    assert m["collisions"] == 0
    assert np.isfinite(m["last_clear_time"])  # every robot got through the obstacle
    assert roll.series["V"][-1] < roll.series["V"][0]
