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

**Guarded.** Every :class:`Buffer` checks, when it is made, the layout it relies on (:func:`layout_problem`):
the cffi module, the arrays' C types and their ``arr`` field, the free functions' signatures. A pymunk
that differs gets a warning once per difference, and the buffer is pymunk's own, which works and leaks.

Every physics step goes through pymunk's public ``pymunk.batch`` and ``Space.step``. (Calling
pymunk's C functions from numba instead, by raw address through its private layout, was tried and
removed: it gained nothing measurable end to end; see docs/performance.md.)
"""

from __future__ import annotations

import warnings
from typing import Any

import pymunk.batch as pb

try:
    from pymunk._chipmunk import ffi, lib
except ImportError:  # a pymunk without its cffi module: pymunk's own buffers
    ffi = lib = None

_ARRAYS = (("_float_arr", "pmFloatArray", "pmFloatArrayFree"), ("_int_arr", "pmIntArray", "pmIntArrayFree"))
_warned: list[str] = []


def layout_problem(buffer: pb.Buffer) -> str | None:
    """Why ``buffer``'s C arrays cannot be freed by :class:`Buffer` on this pymunk, or None when they can:
    each array is the ``struct pm…Array *`` with an ``arr`` field it is in pymunk 7, and pymunk exports
    its free function with the signature ``void(struct pm…Array *)``."""
    if ffi is None:
        return "pymunk has no cffi module pymunk._chipmunk"
    for attr, struct, free in _ARRAYS:
        array, function = getattr(buffer, attr, None), getattr(lib, free, None)
        try:
            pointer = ffi.typeof(f"struct {struct} *")
            if array is None or ffi.typeof(array) is not pointer:
                return f"Buffer.{attr} is not a struct {struct} *"
            if "arr" not in dict(pointer.item.fields):
                return f"struct {struct} has no field arr"
            if function is None or ffi.typeof(function) is not ffi.typeof(f"void(*)(struct {struct} *)"):
                return f"pymunk does not export void {free}(struct {struct} *)"
        except (ffi.error, TypeError) as err:
            return f"{attr}: {err}"
    return None


def _warn_once(problem: str) -> None:
    if problem not in _warned:
        _warned.append(problem)
        warnings.warn(f"pymunk's buffer layout is not the one swarm_region_env knows ({problem}): its batch "
                      "buffers are used as they are, and their C arrays are never freed (a world leaks them "
                      "when it is made)", RuntimeWarning, stacklevel=3)


def _freeing(array, free, own: list):
    """``array`` (a ``pmFloatArray *``/``pmIntArray *``) owned by Python: ``free`` runs when it is collected,
    on pymunk's own allocation (``own[0]``, when a caller's buffer replaced it)."""

    def destroy(ptr) -> None:
        if own[0] is not None:
            ptr.arr = own[0]
        free(ptr)

    return ffi.gc(array, destroy)


class Buffer(pb.Buffer):
    """A :class:`pymunk.batch.Buffer` whose C arrays are freed when it is collected (see the module
    docstring). Each one checks pymunk's layout first (:func:`layout_problem`); where it differs, it
    warns once and is pymunk's own buffer, which works and leaks its arrays."""

    def __init__(self) -> None:
        super().__init__()
        problem = layout_problem(self)
        self._owns = problem is None
        self._own_float: list = [None]
        self._own_int: list = [None]
        if problem is not None:
            _warn_once(problem)
            return
        self._float_arr = _freeing(self._float_arr, lib.pmFloatArrayFree, self._own_float)
        self._int_arr = _freeing(self._int_arr, lib.pmIntArrayFree, self._own_int)

    def set_float_buf(self, buffer: Any) -> None:
        """pymunk's ``set_float_buf`` (the array then reads ``buffer`` in place), keeping pymunk's own
        allocation to free later."""
        if self._owns and self._own_float[0] is None:
            self._own_float[0] = self._float_arr.arr
        super().set_float_buf(buffer)

    def set_int_buf(self, buffer: Any) -> None:
        """pymunk's ``set_int_buf``, keeping pymunk's own allocation to free later."""
        if self._owns and self._own_int[0] is None:
            self._own_int[0] = self._int_arr.arr
        super().set_int_buf(buffer)
