"""Run as a script by tests/test_memory.py, in a process of its own: the growth of this process's
resident set (RSS, which sees pymunk's C allocations; tracemalloc does not) over a long run after a
warm-up, printed as JSON. A process of its own, because a test worker's RSS also moves with what
other tests loaded into it (torch's threads and allocator move it by a megabyte or more).

    python tests/memory_probe.py single 300 2000       # warm-up episodes, measured episodes
    python tests/memory_probe.py batch-place 1000 3000  # warm-up auto-resets, measured auto-resets
    python tests/memory_probe.py batch-rebuild 1000 3000
"""

from __future__ import annotations

import ctypes
import gc
import itertools
import json
import sys

import numpy as np

from swarm_region_env import make, make_vector

# a robot leaves at the 1st step and one joins at the 2nd of each 3-step door_circle episode
EVENTS = [{"time": 0.002, "kind": "leave", "robot": 3}, {"time": 0.004, "kind": "join", "position": [0.0, 0.0]}]
# the same in a 2-step level-0 episode
BATCH_EVENTS = [{"time": 0.02, "kind": "leave", "robot": 1}, {"time": 0.02, "kind": "join", "position": [0.0, 0.0]}]


def _trim() -> None:
    """Hand the C heap's free pages back to the system (glibc's malloc_trim), so that RSS counts what
    is allocated, not how the allocator's arenas happen to be fragmented (which moved it by ±2 MB
    between runs of the same code)."""
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):  # not glibc: RSS as it is
        pass


def rss() -> int:
    """Resident set size of this process, bytes, after a collection and a trim of the C heap."""
    gc.collect()
    _trim()
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


# RSS is read after each fifth of the measured run; "after" is the smaller of the last two readings, so
# that a transient spike of the allocator does not read as growth, while a leak (every reading higher
# than the one before) still does
CHUNKS = 5


def settled(samples: list[int]) -> int:
    return min(samples[-2:])


def steady_growth(before: int, samples: list[int]) -> int:
    """The growth over the run less its largest step between two readings: a leak grows at every reading,
    while on Python 3.13 the resident set steps up once by about 2 MB at some point of a run and then
    stays flat (over 16,000 episodes; not on 3.11), which alone would read as growth."""
    readings = [before, *samples]
    largest = max(b - a for a, b in itertools.pairwise(readings))
    return settled(samples) - before - max(largest, 0)


def single(warm: int, measured: int) -> tuple[int, list[int]]:
    """door_circle at N = 100, one robot leaving and one joining per episode."""
    env = make("door_circle", duration=0.006, events=EVENTS)

    def episodes(count: int, first_seed: int) -> None:
        for i in range(count):
            env.reset_arrays(seed=first_seed + i)
            while env.agents:
                env.step_arrays(np.zeros((len(env.agents), 2)))

    episodes(warm, 0)
    before = rss()
    samples = []
    for chunk in range(CHUNKS):
        episodes(measured // CHUNKS, warm + chunk * (measured // CHUNKS))
        samples.append(rss())
    return before, samples


def batch(warm: int, measured: int, events: bool) -> tuple[int, list[int]]:
    """64 swarms of level 0 whose episodes end every 2 steps, each auto-reset in place (its bodies moved)
    or, with a robot leaving and one joining, rebuilt (bodies removed and added)."""
    venv = make_vector("level0_static", num_swarms=64, duration=0.04, **({"events": BATCH_EVENTS} if events else {}))
    venv.reset_arrays(seed=0)
    zeros = np.zeros((venv.num_rows, 2))

    def resets(count: int) -> None:  # every swarm resets once per 2 steps
        for _ in range(2 * count // venv.num_swarms):
            venv.step_arrays(zeros)

    resets(warm)
    before = rss()
    samples = []
    for _ in range(CHUNKS):
        resets(measured // CHUNKS)
        samples.append(rss())
    return before, samples


def main(argv: list[str]) -> None:
    case, warm, measured = argv[0], int(argv[1]), int(argv[2])
    if case == "single":
        before, samples = single(warm, measured)
    elif case in ("batch-place", "batch-rebuild"):
        before, samples = batch(warm, measured, case == "batch-rebuild")
    else:
        raise SystemExit(f"unknown case {case!r}; one of single, batch-place, batch-rebuild")
    print(json.dumps({"case": case, "warm": warm, "measured": measured, "before": before, "samples": samples,
                      "after": settled(samples), "steady": steady_growth(before, samples)}))


if __name__ == "__main__":
    main(sys.argv[1:])
