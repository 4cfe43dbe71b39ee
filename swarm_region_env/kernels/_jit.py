"""numba's njit with this project's settings."""

import numba


def jit(fn):
    """``numba.njit`` with this project's settings (cached on disk, no GIL, no bounds checks)."""
    return numba.njit(cache=True, nogil=True, boundscheck=False)(fn)
