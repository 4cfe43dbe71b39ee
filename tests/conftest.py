import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import pytest

from swarm_region_env import swarm_region_v0

# A small swarm keeps the API tests fast; the physics is the same at any N.
SMALL = {"num_robots": 12, "region": {"radius": 0.6}}


@pytest.fixture
def small_env():
    env = swarm_region_v0.parallel_env(**SMALL)
    yield env
    env.close()
