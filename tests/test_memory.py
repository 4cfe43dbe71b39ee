"""Process memory over long runs with resets, robots leaving and joining, and a batch's per-swarm
auto-resets: RSS (it sees pymunk's C allocations, which tracemalloc does not), each case in a
process of its own (tests/memory_probe.py)."""

import gc
import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pymunk
import pymunk.batch as pb
import pytest

from swarm_region_env import make, pymunk_native
from swarm_region_env.pymunk_native import Buffer

STATM = Path("/proc/self/statm")
PROBE = Path(__file__).with_name("memory_probe.py")
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux") or not STATM.exists(),
                                reason="reads the process's resident set from /proc")


def probe(case: str, warm: int, measured: int) -> tuple[int, int]:
    """RSS growth (bytes) of a fresh process over ``measured`` episodes or auto-resets after ``warm``: in
    all, and less its largest step between readings (``memory_probe.steady_growth``)."""
    root = Path(__file__).resolve().parents[1]
    res = subprocess.run([sys.executable, str(PROBE), case, str(warm), str(measured)], capture_output=True,
                         text=True, cwd=root, check=True)
    out = json.loads(res.stdout.splitlines()[-1])
    return out["after"] - out["before"], out["steady"]


def test_episodes_with_joins_and_leaves_at_n100_do_not_grow_rss():
    growth, steady = probe("single", 300, 2000)
    # before the buffers were freed and made once per world: 25 kB per episode, about 50 MB here
    assert steady < 2_000_000, f"RSS grew by {growth / 1e6:.2f} MB over 2,000 episodes ({steady / 1e6:.2f} MB steadily)"


@pytest.mark.parametrize("case", ["batch-place", "batch-rebuild"])
def test_batch_auto_resets_do_not_grow_rss(case):
    growth, steady = probe(case, 1000, 3000)
    # before, rebuilding a swarm made five new buffers sized for the whole batch: 83 MB here
    assert steady < 2_000_000, f"RSS grew by {growth / 1e6:.2f} MB over 3,000 auto-resets ({steady / 1e6:.2f} steadily)"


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


class _NoFree:
    """pymunk's ``lib`` without its free functions (a pymunk whose layout :class:`Buffer` does not know)."""

    def __getattr__(self, name):
        if name.endswith("ArrayFree"):
            raise AttributeError(name)
        return getattr(pymunk_native.lib, name)


@pytest.mark.parametrize("change", ["no free function", "no cffi module", "another array type"])
def test_a_pymunk_layout_it_does_not_know_warns_and_uses_pymunks_own_buffers(monkeypatch, change):
    if change == "no free function":
        monkeypatch.setattr(pymunk_native, "lib", _NoFree())
    elif change == "no cffi module":
        monkeypatch.setattr(pymunk_native, "ffi", None)
    else:
        monkeypatch.setattr(pymunk_native, "_ARRAYS", (("_float_arr", "pmIntArray", "pmIntArrayFree"),))
    monkeypatch.setattr(pymunk_native, "_warned", [])
    with pytest.warns(RuntimeWarning, match="buffer layout is not the one"):
        buf = Buffer()
    assert not buf._owns and pymunk_native.layout_problem(buf) is not None
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Buffer()  # once per difference, not per buffer
        env = make("door_circle", num_robots=10, duration=0.1)  # a world's five buffers
        env.reset_arrays(seed=0)
        x0 = env.core.world.read()[0]
        env.step_arrays(np.ones((10, 2)))
        assert np.all(np.isfinite(env.core.world.read()[0])) and not np.array_equal(env.core.world.read()[0], x0)
    data = np.arange(8.0)
    buf.set_float_buf(data)
    assert np.array_equal(np.frombuffer(buf.float_buf(), dtype=np.float64), data)


def test_the_installed_pymunk_has_the_layout_buffers_free():
    # what CI installs: if pymunk changes it, this fails rather than the memory tests passing on a warning
    assert pymunk_native.layout_problem(pb.Buffer()) is None and Buffer()._owns
