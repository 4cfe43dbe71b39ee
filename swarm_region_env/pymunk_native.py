"""pymunk's internals, in one module: buffers that free their C arrays, and the physics steps of one
env step in one compiled call through pymunk's own C functions. Nothing else in the package touches
pymunk's private attributes or its C extension.

**Buffers.** pymunk 7's :class:`pymunk.batch.Buffer` allocates two C arrays (``pmFloatArrayNew``,
``pmIntArrayNew``) and never frees them: every Buffer made leaks them, plus whatever pymunk grew them
to (a world that made new ones on every reset, join or leave leaked tens of kB per episode, seen in
the process's RSS; ``tracemalloc`` cannot see C allocations). :class:`Buffer` is the same object with
the two arrays handed to ``ffi.gc`` with pymunk's own ``pmFloatArrayFree``/``pmIntArrayFree``. An array
given a caller's memory through ``set_float_buf``/``set_int_buf`` points at that memory afterwards; the
destructor puts pymunk's own allocation back before freeing, so the caller's memory (a numpy array) is
never passed to ``free``. Such a buffer is only read by pymunk (``set_space_bodies``), never appended to.

**Compiled steps.**

:meth:`physics.World.step` does, per physics step, three ``pymunk.batch`` calls (read the
velocities, write the updated ones, read the arbiters) and ``Space.step``; each is a C call
behind pymunk's Python wrapper, which at the paper's 100 robots costs more than the physics. The
kernel here makes the same C calls (``cpSpaceEachBody`` with pymunk's batched body reader and
writer, ``cpSpaceStep``, ``cpSpaceEachCachedArbiter`` with its batched arbiter reader) from
numba, on the same buffers, with the same velocity update and the same contact counting, so the
bodies and the contacts come out bit for bit as on the Python path (a test holds them). The
observation pass's read of every body's position and velocity (:meth:`physics.World.native`) is
made the same way (:func:`_read_state`).

What it relies on is pymunk's C extension (``pymunk._chipmunk``): the functions' addresses and the
layout of its ``pmFloatArray``/``pmIntArray``/``pmBatchedData`` structs, checked when this module
loads, and the space's attributes when :class:`NativeSteps` is made; anything missing and
:data:`AVAILABLE` is False, or the world gives up the compiled steps with a warning (the Python path is
used; never a crash). A step goes the Python way whenever pymunk's ``Space.step`` has bookkeeping of its
own to do (bodies added since the last step, whose masses it checks; shapes removed; collision handlers;
a threaded space).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pymunk.batch as pb

from swarm_region_env import kernels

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

_FUNCTIONS = ("cpSpaceEachBody", "pmSpaceBodyGetIteratorFuncBatched", "pmSpaceBodySetIteratorFuncBatched",
              "cpSpaceStep", "cpSpaceEachCachedArbiter", "pmSpaceArbiterIteratorFuncBatched")


def _layout_as_expected() -> bool:
    try:
        for array in ("pmFloatArray", "pmIntArray"):
            if (ffi.offsetof(array, "num"), ffi.offsetof(array, "max"), ffi.offsetof(array, "arr")) != (0, 4, 8):
                return False
            if ffi.sizeof(ffi.typeof(array).fields[0][1].type) != 4:
                return False
        return ffi.sizeof("void *") == 8 and ffi.sizeof("uintptr_t") == 8 and ffi.sizeof("cpFloat") == 8 and all(
            hasattr(lib, f) for f in _FUNCTIONS)
    except (AttributeError, TypeError, KeyError, ffi.error):
        return False


AVAILABLE = kernels.AVAILABLE and ffi is not None and _layout_as_expected()

# Slots of the address array the kernel reads.
_SPACE, _EACH_BODY, _GET, _SET, _STEP, _EACH_ARBITER, _ARBITERS = range(7)
_READ_DATA, _READ_ARRAY, _WRITE_DATA, _WRITE_ARRAY, _ARB_DATA, _ARB_ARRAY, _STATE_DATA, _STATE_ARRAY = range(7, 15)

if AVAILABLE:
    import numba
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic

    @intrinsic
    def _call3(typingctx, fn, a, b, c):
        """``void fn(void *, void *, void *)``: every argument an address (int64)."""
        def codegen(context, builder, signature, args):
            ptr = ir.IntType(8).as_pointer()
            fn_type = ir.FunctionType(ir.VoidType(), [ptr, ptr, ptr])
            builder.call(builder.inttoptr(args[0], fn_type.as_pointer()), [builder.inttoptr(v, ptr) for v in args[1:]])
            return context.get_dummy_value()
        return types.void(fn, a, b, c), codegen

    @intrinsic
    def _call_step(typingctx, fn, space, dt):
        """``void fn(void *, double)`` (cpSpaceStep)."""
        def codegen(context, builder, signature, args):
            ptr = ir.IntType(8).as_pointer()
            fn_type = ir.FunctionType(ir.VoidType(), [ptr, ir.DoubleType()])
            builder.call(builder.inttoptr(args[0], fn_type.as_pointer()), [builder.inttoptr(args[1], ptr), args[2]])
            return context.get_dummy_value()
        return types.void(fn, space, dt), codegen

    def _pointer_to(dtype):
        @intrinsic
        def at(typingctx, address):
            def codegen(context, builder, signature, args):
                return builder.inttoptr(args[0], context.get_value_type(types.CPointer(dtype)))
            return types.CPointer(dtype)(address), codegen
        return at

    _i32_at, _i64_at, _f64_at = _pointer_to(types.int32), _pointer_to(types.int64), _pointer_to(types.float64)
    carray = numba.carray
else:
    _call3 = _call_step = _i32_at = _i64_at = _f64_at = carray = None


@kernels.jit
def _data_address(ptrs, slot):
    """The address of the values of the pmFloatArray/pmIntArray at ``ptrs[slot]`` (its ``arr``, at
    offset 8): read after each call, since pymunk moves a buffer of its own when it grows it."""
    return carray(_i64_at(ptrs[slot] + 8), 1)[0]


@kernels.jit
def _row_of(body_id, sorted_ids, sorted_rows):
    """The row of a body id (−1 for a body that is not a robot: the static body), as World._rows_of."""
    m = sorted_ids.shape[0]
    if m == 0:
        return -1
    pos = min(np.searchsorted(sorted_ids, body_id), m - 1)
    return sorted_rows[pos] if sorted_ids[pos] == body_id else -1


@kernels.jit
def _physics_steps(ptrs, substeps, dt, command, row_native, native_u, track, gain, u_max, beta, dt_m, vel, force_sum,
                   sorted_ids, sorted_rows, swarm, num_swarms):
    """``substeps`` physics steps as :meth:`physics.World.step` takes them, ``command`` (R, 2) the
    forces (N) or the velocity targets (m/s) in row order; returns the contacts (robot (R,), wall
    (R,), new pairs (K,), new wall hits (K,)) and a status: 0, or −1 when the space holds other
    bodies than the ones the buffers were made for (nothing then stepped)."""
    n = swarm.shape[0]
    for i in range(n):  # the static body's record stays 0
        native_u[row_native[i], 0], native_u[row_native[i], 1] = command[i, 0], command[i, 1]
    records = vel.shape[0]
    robot, wall = np.zeros(n, np.int64), np.zeros(n, np.int64)
    new_pairs, new_walls = np.zeros(num_swarms, np.int64), np.zeros(num_swarms, np.int64)
    step_robot, step_wall = np.zeros(n, np.int64), np.zeros(n, np.int64)
    read = carray(_i32_at(ptrs[_READ_ARRAY]), 2)  # num, max of the read buffer
    write = carray(_i32_at(ptrs[_WRITE_ARRAY]), 2)
    arbiters = carray(_i32_at(ptrs[_ARB_ARRAY]), 2)
    space = ptrs[_SPACE]
    for _ in range(substeps):
        read[0] = 0
        _call3(ptrs[_EACH_BODY], space, ptrs[_GET], ptrs[_READ_DATA])
        if read[0] != 2 * records:
            return robot, wall, new_pairs, new_walls, -1
        v = carray(_f64_at(_data_address(ptrs, _READ_ARRAY)), (records, 2))
        if track:
            kernels.track_velocity(v, native_u, gain, u_max, beta, dt_m, vel, force_sum)
        else:
            kernels.semi_implicit_velocity(v, native_u, beta, dt_m, vel)
        full = write[0]
        write[0] = 0  # the writer reads from the start, as pymunk.batch.set_space_bodies
        _call3(ptrs[_EACH_BODY], space, ptrs[_SET], ptrs[_WRITE_DATA])
        write[0] = full
        _call_step(ptrs[_STEP], space, dt)
        arbiters[0] = 0
        _call3(ptrs[_EACH_ARBITER], space, ptrs[_ARBITERS], ptrs[_ARB_DATA])
        count = arbiters[0] // 4
        if count == 0:
            continue
        # (A, 4) records: body ids a, b, first contact, contact count (World._arbiters, World._contacts)
        arb = carray(_i64_at(_data_address(ptrs, _ARB_ARRAY)), (count, 4))
        for q in range(count):
            if arb[q, 3] <= 0:
                continue
            a = _row_of(arb[q, 0], sorted_ids, sorted_rows)
            b = _row_of(arb[q, 1], sorted_ids, sorted_rows)
            if a >= 0 and b >= 0:
                step_robot[a] += 1
                step_robot[b] += 1
                if arb[q, 2] != 0:
                    new_pairs[swarm[a]] += 1
            elif a >= 0 or b >= 0:
                w = a if a >= 0 else b
                step_wall[w] += 1
                if arb[q, 2] != 0:
                    new_walls[swarm[w]] += 1
        for i in range(n):
            robot[i] = max(robot[i], step_robot[i])
            wall[i] = max(wall[i], step_wall[i])
            step_robot[i], step_wall[i] = 0, 0
    return robot, wall, new_pairs, new_walls, 0


@kernels.jit
def _read_state(ptrs, out):
    """Every body's position and velocity into out (B, 4), pymunk's order (as World.native);
    False (out untouched) when the space holds another number of bodies."""
    state = carray(_i32_at(ptrs[_STATE_ARRAY]), 2)
    state[0] = 0
    _call3(ptrs[_EACH_BODY], ptrs[_SPACE], ptrs[_GET], ptrs[_STATE_DATA])
    if state[0] != out.size:
        return False
    src = carray(_f64_at(_data_address(ptrs, _STATE_ARRAY)), out.shape)
    out[:] = src
    return True


def _address(cdata) -> int:
    return int(ffi.cast("uintptr_t", cdata))


class NativeSteps:
    """One world's physics steps as one compiled call: the addresses of its space, pymunk's C
    functions and the batch buffers (made here and kept alive with it), for :func:`_physics_steps`.

    Args:
        space: the pymunk space. write_buffer: the ``pymunk.batch.Buffer`` over the velocity array
            (B, 2) that the writer reads (its float array set to that array). fields_*: the
            ``pymunk.batch`` field masks read for the velocities, the arbiters and the state.
            num_bodies: B, the bodies in the space (the static one included).
    """

    def __init__(self, space, write_buffer, fields_velocity: int, fields_arbiters: int, fields_state: int,
                 num_bodies: int) -> None:
        self.space = space
        self._check(space)
        self._read, self._arbiters, self._state = Buffer(), Buffer(), Buffer()
        self._write = write_buffer
        self.state = np.empty((num_bodies, 4))
        self._data = []
        for buffer, fields in ((self._read, fields_velocity), (self._write, fields_velocity),
                               (self._arbiters, fields_arbiters), (self._state, fields_state)):
            data = ffi.new("pmBatchedData *")
            data.fields = fields
            data.floatArray = buffer._float_arr
            data.intArray = buffer._int_arr
            self._data.append(data)
        functions = [_address(ffi.addressof(lib, f)) for f in _FUNCTIONS]
        self.ptrs = np.array([_address(space._space), *functions,
                              _address(self._data[0]), _address(self._read._float_arr),
                              _address(self._data[1]), _address(self._write._float_arr),
                              _address(self._data[2]), _address(self._arbiters._int_arr),
                              _address(self._data[3]), _address(self._state._float_arr)], dtype=np.int64)

    @staticmethod
    def _check(space) -> None:
        """The space's private attributes this module reads (raises AttributeError if pymunk renamed one)."""
        for name in ("_space", "_bodies_to_check", "_removed_shapes", "_handlers", "_post_step_callbacks",
                     "_add_later", "_remove_later", "threaded"):
            getattr(space, name)

    def resize(self, num_bodies: int) -> None:
        """The space now holds ``num_bodies`` bodies (the buffers stay; pymunk grows them as needed)."""
        self.state = np.empty((num_bodies, 4))

    def read_state(self) -> np.ndarray | None:
        """(B, 4) every body's position and velocity in pymunk's order (an array of this object,
        rewritten by the next read), or None when the space holds other bodies than it was made for."""
        return self.state if _read_state(self.ptrs, self.state) else None

    def ready(self) -> bool:
        """Whether pymunk's ``Space.step`` has nothing of its own to do this step (see the module docstring);
        False, with a warning once, if pymunk no longer has an attribute this reads (its own step then runs)."""
        s = self.space
        try:
            return not (s._bodies_to_check or s._removed_shapes or s._handlers or s._post_step_callbacks
                        or s._add_later or s._remove_later or s.threaded)
        except AttributeError as err:
            if not getattr(self, "_warned", False):
                warnings.warn(f"pymunk_native: {err}; the physics steps go through pymunk's own Space.step",
                              RuntimeWarning, stacklevel=2)
                self._warned = True
            return False

    def step(self, substeps, dt, command, row_native, native_u, track, gain, u_max, beta, dt_m, vel, force_sum,
             sorted_ids, sorted_rows, swarm, num_swarms):
        """:func:`_physics_steps` on this world's space. Raises RuntimeError if the space holds bodies
        the world did not make."""
        *contacts, status = _physics_steps(self.ptrs, substeps, dt, command, row_native, native_u, track, gain, u_max,
                                           beta, dt_m, vel, force_sum, sorted_ids, sorted_rows, swarm, num_swarms)
        if status < 0:
            raise RuntimeError("the pymunk space holds bodies that the World did not add; add robots "
                               "through World.add or World.add_swarm")
        return contacts
