"""The four paper scenarios, full length, default configs, analytic baseline (marked slow).

Bounds: door_circle's are the issue's; the others were measured (see the README's table,
``python -m baselines.reproduce --scenario all``) and set with margin. The tunnel
scenarios end 2 s after their rotation stops, so ‖s‖ is still settling there.
"""

import numpy as np
import pytest

from baselines.analytic import AnalyticController
from baselines.rollout import run_episode
from swarm_region_env import make

BOUNDS = {
    # scenario: (max‖s‖, max‖Δε‖, min dist/(r·s), within 2 cm, strictly inside, wall contacts)
    "door_circle": (0.05, 0.02, 0.8, 0.95, 0.7, 0),
    "door_square": (0.05, 0.02, 0.8, 0.95, 0.7, 0),
    "tunnel_ellipse": (0.2, 0.03, 0.8, 0.95, 0.7, 0),
    # One robot grazes the tunnel's corner (5.5, −1.5) at t ≈ 3.17 s for 8 ms: during the
    # rotation robots lag up to 7 cm outside the ring, whose 2.7 m tip sweeps past x1 = 5.5.
    "tunnel_ring": (0.25, 0.03, 0.8, 0.95, 0.5, 1),
}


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
