"""numba's njit with this project's settings, or the plain function without numba."""

try:
    import numba
except ImportError:  # the numpy path is used instead
    numba = None

AVAILABLE = numba is not None


def jit(fn):
    """``numba.njit`` with this project's settings (cached on disk); the function itself without numba."""
    return numba.njit(cache=True, nogil=True, boundscheck=False)(fn) if AVAILABLE else fn

