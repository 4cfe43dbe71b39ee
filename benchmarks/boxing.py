"""What numba charges to hand arrays back to Python, the cost behind the fused pass's returned arrays.

    python -m benchmarks.boxing

Times a compiled call that returns nothing, one new (100,) array, and seventeen of them (what
``kernels.take_pass`` returns: the regions' block, fifteen arrays of the snapshot and the paper
observation). Each returned array is boxed: numba builds the ndarray object and fetches its dtype
through a Python call (``numba.core.serialize._numba_unpickle``), which cProfile shows 19 times per
``take_pass`` (17 arrays, 2 namedtuple classes). Best of five rounds of 20,000 calls, µs per call.
"""

from __future__ import annotations

import time

import numba
import numpy as np


@numba.njit
def _nothing(n):
    return n


@numba.njit
def _one(n):
    return np.empty(n)


@numba.njit
def _seventeen(n):
    e = np.empty
    return (e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n), e(n))


def _per_call(fn, calls: int = 20000) -> float:
    fn(100)
    best = np.inf
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls):
            fn(100)
        best = min(best, (time.perf_counter() - start) / calls)
    return best * 1e6


def main() -> int:
    nothing, one, seventeen = (_per_call(f) for f in (_nothing, _one, _seventeen))
    print(f"compiled call returning an int {nothing:.2f} µs; one new array {one:.2f} µs; seventeen {seventeen:.2f} µs "
          f"({(seventeen - nothing) / 17:.2f} µs per array)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
