import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import pytest

from swarm_region_env import regions, swarm_region_v0
from tests import oracles  # noqa: F401 (registers the numpy references as kernels: numpy)

# A small swarm keeps the API tests fast; the physics is the same at any N.
SMALL = {"num_robots": 12, "region": {"radius": 0.6}}

# Every region shape, at the paper's sizes.
SHAPES = {
    "circle": regions.circle(1.5),
    "ellipse": regions.ellipse(1.0, 2.25),
    "square": regions.square(1.4),
    "ring": regions.ring(1.2, 2.7, 0.5, 2.0),
    "superellipse": regions.superellipse(1.0, 2.0, 4),
}


@pytest.fixture
def small_env():
    env = swarm_region_v0.parallel_env(**SMALL)
    yield env
    env.close()
