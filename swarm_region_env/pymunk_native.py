"""pymunk's internals, in one module: buffers that free their C arrays. Nothing else in the package
touches pymunk's private attributes or its C extension.

**Buffers.** pymunk 7's :class:`pymunk.batch.Buffer` allocates two C arrays (``pmFloatArrayNew``,
``pmIntArrayNew``) and never frees them: every Buffer made leaks them, plus whatever pymunk grew them
to (a world that made new ones on every reset, join or leave leaked tens of kB per episode, seen in
the process's RSS; ``tracemalloc`` cannot see C allocations). :class:`Buffer` is the same object with
the two arrays handed to ``ffi.gc`` with pymunk's own ``pmFloatArrayFree``/``pmIntArrayFree``. An array
given a caller's memory through ``set_float_buf``/``set_int_buf`` points at that memory afterwards; the
destructor puts pymunk's own allocation back before freeing, so the caller's memory (a numpy array) is
never passed to ``free``. Such a buffer is only read by pymunk (``set_space_bodies``), never appended to.

Every physics step goes through pymunk's public ``pymunk.batch`` and ``Space.step``. (Calling
pymunk's C functions from numba instead, by raw address through its private layout, was tried and
removed: it gained nothing measurable end to end; see docs/performance.md.)
"""

from __future__ import annotations

from typing import Any

import pymunk.batch as pb

try:
    from pymunk._chipmunk import ffi, lib
except ImportError:  # a pymunk without its cffi module: the Python path
    ffi = lib = None


def _freeing(array, free, own: list):
    """``array`` (a ``pmFloatArray *``/``pmIntArray *``) owned by Python: ``free`` runs when it is collected,
    on pymunk's own allocation (``own[0]``, when a caller's buffer replaced it)."""

    def destroy(ptr) -> None:
        if own[0] is not None:
            ptr.arr = own[0]
        free(ptr)

    return ffi.gc(array, destroy)


class Buffer(pb.Buffer):
    """A :class:`pymunk.batch.Buffer` whose C arrays are freed when it is collected (see the module docstring)."""

    def __init__(self) -> None:
        super().__init__()
        self._own_float: list = [None]
        self._own_int: list = [None]
        if ffi is not None and hasattr(lib, "pmFloatArrayFree") and hasattr(lib, "pmIntArrayFree"):
            self._float_arr = _freeing(self._float_arr, lib.pmFloatArrayFree, self._own_float)
            self._int_arr = _freeing(self._int_arr, lib.pmIntArrayFree, self._own_int)

    def set_float_buf(self, buffer: Any) -> None:
        """pymunk's ``set_float_buf`` (the array then reads ``buffer`` in place), keeping pymunk's own
        allocation to free later."""
        if self._own_float[0] is None:
            self._own_float[0] = self._float_arr.arr
        super().set_float_buf(buffer)

    def set_int_buf(self, buffer: Any) -> None:
        """pymunk's ``set_int_buf``, keeping pymunk's own allocation to free later."""
        if self._own_int[0] is None:
            self._own_int[0] = self._int_arr.arr
        super().set_int_buf(buffer)
