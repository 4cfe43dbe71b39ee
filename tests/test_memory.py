"""Process memory over long runs with resets, robots leaving and joining, and a batch's per-swarm
auto-resets: RSS (it sees pymunk's C allocations, which tracemalloc does not), each case in a
process of its own (tests/memory_probe.py)."""

import gc
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pymunk
import pymunk.batch as pb
import pytest

from swarm_region_env.pymunk_native import Buffer

STATM = Path("/proc/self/statm")
PROBE = Path(__file__).with_name("memory_probe.py")
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux") or not STATM.exists(),
                                reason="reads the process's resident set from /proc")


def probe(case: str, warm: int, measured: int) -> int:
    """RSS growth (bytes) of a fresh process over ``measured`` episodes or auto-resets after ``warm``."""
    root = Path(__file__).resolve().parents[1]
    res = subprocess.run([sys.executable, str(PROBE), case, str(warm), str(measured)], capture_output=True,
                         text=True, cwd=root, check=True)
    out = json.loads(res.stdout.splitlines()[-1])
    return out["after"] - out["before"]


def test_episodes_with_joins_and_leaves_at_n100_do_not_grow_rss():
    growth = probe("single", 300, 2000)
    # before the buffers were freed and made once per world: 25 kB per episode, about 50 MB here
    assert growth < 2_000_000, f"RSS grew by {growth / 1e6:.2f} MB over 2,000 episodes"


@pytest.mark.parametrize("case", ["batch-place", "batch-rebuild"])
def test_batch_auto_resets_do_not_grow_rss(case):
    growth = probe(case, 1000, 3000)
    # before, rebuilding a swarm made five new buffers sized for the whole batch: 83 MB here
    assert growth < 2_000_000, f"RSS grew by {growth / 1e6:.2f} MB over 3,000 auto-resets"


def rss() -> int:
    gc.collect()
    return int(STATM.read_text().split()[1]) * 4096


def test_buffers_free_their_arrays_and_never_a_callers_memory():
    space = pymunk.Space()
    for _ in range(200):
        space.add(pymunk.Body(1.0, float("inf")))
    fields = pb.BodyFields.POSITION | pb.BodyFields.VELOCITY

    def cycle(count: int) -> None:
        for _ in range(count):
            buf = Buffer()
            pb.get_space_bodies(space, fields, buf)  # pymunk grows its own array (realloc)
            assert len(buf.float_buf()) == 200 * 4 * 8
            data = np.zeros(800)
            buf.set_float_buf(data)  # now it reads numpy's memory, which numpy frees, not the buffer
            pb.set_space_bodies(space, fields, buf)

    cycle(1000)
    before = rss()
    cycle(5000)  # pymunk's own Buffer: 5,000 × 6.4 kB and two headers, never freed: over 32 MB
    # in this (test worker's) process, whose RSS moves by a few MB with what other tests loaded
    assert rss() - before < 8_000_000
