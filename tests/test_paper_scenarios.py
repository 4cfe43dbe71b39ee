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
    m = roll.summary
    assert np.isfinite(env.positions).all()
    assert env.episode_metrics.series("robots_inside_walls").max() == 0
    assert BOUNDS[scenario].check(m) == []
    assert np.isfinite(m["last_clear_time"])  # every robot got through the obstacle
    assert roll.series["V"][-1] < roll.series["V"][0]
