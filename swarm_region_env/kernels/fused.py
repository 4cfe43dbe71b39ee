"""The step's fused observation pass: the regions' states and every observation term from pymunk's
body records in one compiled call (:func:`take_pass`)."""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba.core import types
from numba.experimental import structref

from swarm_region_env.kernels._jit import jit
from swarm_region_env.kernels.neighbors import _sense, _spacing
from swarm_region_env.kernels.observations import _observations, _wall_vectors
from swarm_region_env.kernels.regions import (
    PUBLISHED_END,
    PUBLISHED_FIRST,
    _outside_distances,
    _region_block,
    _region_terms,
)

_CONSTANT_FIELDS = (
    "start", "velocity",  # the path: x_o(t) = start + velocity t
    "theta", "s1", "s2",  # the schedules, each (times, values, linear)
    "a", "b", "p", "factor", "k_region",  # the region's constraints (Region.parameters) and gain
    "radius", "k", "spacing_r", "k_spacing",  # sensing radius and neighbour slots; spacing radius and gain
    "outside_kind", "outside_size",  # the closed-form outside distance (−1: the caller's polyline path)
    "wall_range", "obs_offsets", "obs_size")  # wall sensing; the paper observation's field starts and size


@structref.register
class PassConstantsType(types.StructRef):
    """numba's type of a :class:`PassConstants`: its fields' types, never their values (one compiled
    :func:`take_pass` per scenario layout, not one per value)."""

    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(t)) for name, t in fields)


class PassConstants(structref.StructRefProxy):
    """The scenario's constants of the fused pass, bound once (:meth:`backend.Backend.pass_constants`) and
    read by name in :func:`take_pass`; built by keyword, one per field of ``_CONSTANT_FIELDS`` (what each is:
    the comments there). A structref, not a namedtuple: numba reads a namedtuple argument's type field
    by field on every call, a structref's at once."""

    __slots__ = ()

    def __new__(cls, **fields):
        missing = [name for name in _CONSTANT_FIELDS if name not in fields]
        unknown = sorted(set(fields) - set(_CONSTANT_FIELDS))
        if missing or unknown:
            raise TypeError(f"PassConstants: missing fields {missing}, unknown fields {unknown}; "
                            f"it takes {', '.join(_CONSTANT_FIELDS)}")
        return _new_constants(*(fields[name] for name in _CONSTANT_FIELDS))


structref.define_proxy(PassConstants, PassConstantsType, _CONSTANT_FIELDS)


@jit
def _new_constants(*values):
    """A :class:`PassConstants` from its fields' values in order, built in compiled code (cached on disk,
    unlike structref's own constructor)."""
    return PassConstants(*values)


# namedtuples, not dataclasses: numba builds and returns them in compiled code, read by field name there and
# in Python.
PassArrays = namedtuple("PassArrays", [
    "x", "v", "rel", "y", "f", "region_penalty", "neighbors", "neighbor_distance", "spacing_pairs", "spacing_d2",
    "spacing_penalty", "outside", "wall_vector", "wall_distance", "sensed", "status"])
"""The observation pass's arrays, named as the :class:`~swarm_region_env.snapshot.Snapshot` fields,
with the sensed pairs and the status (see :func:`_observe_pass`)."""

FusedPass = namedtuple("FusedPass", ["block", "arrays", "in_sensed", "observation"])
"""What :func:`take_pass` returns: the regions' block (K, 31), the :class:`PassArrays`, whether the spacing
pairs are within the sensed ones, and the paper observation ((0, 0) where none was built)."""


@jit
def _observe_pass(bodies, num_swarms, frames, spacing_from_sensed, walls, c):
    """The whole observation pass of :meth:`snapshot.Observer.take` in one call, from pymunk's body records.

    ``bodies`` = (native, robot_native, offsets, swarm): ``native`` (B, 4) position and velocity of every
    body in pymunk's order, ``robot_native`` (R,) the record of each row, ``offsets`` (K, 2) each swarm's
    place in the space (subtracted when K > 1, as :meth:`physics.World.read`), ``swarm`` (R,) each row's
    swarm; ``frames`` = (x_o (K, 2), C (K, 2, 2), C⁻¹ (K, 2, 2)) of the regions; ``walls`` = (lo, hi)
    (W, 2), the wall boxes' corners; ``c`` the :class:`PassConstants`. The pieces are the kernels
    above, in the same order. ``spacing_from_sensed`` False leaves the spacing pairs to the caller (they
    need a wider search than sensing); ``c.outside_kind`` −1 leaves the outside distances to the caller (a
    region without a closed form). Returns the snapshot's arrays, then a status: −1, or the
    first row whose state is not finite (nothing else is then filled), or −2 when the grid was
    too sparse and the caller must sense (the rest is filled).
    """
    native, robot_native, offsets, swarm = bodies
    xo, C, C_inv = frames
    lo, hi = walls
    n = robot_native.shape[0]
    x, v = np.empty((n, 2)), np.empty((n, 2))
    rel, y = np.empty((n, 2)), np.empty((n, 2))
    m = c.a.shape[0]
    f, region_pen = np.empty((n, m)), np.empty(n)
    index, distance = np.empty((n, c.k), np.int64), np.empty((n, c.k))
    outside, wall_vec, wall_dist = np.empty(n), np.empty((n, 2)), np.empty(n)
    spacing_pen = np.zeros(n)
    status = -1
    shift = num_swarms > 1
    for i in range(n):
        q = robot_native[i]
        x0, x1 = native[q, 0], native[q, 1]
        if shift:
            x0 -= offsets[swarm[i], 0]
            x1 -= offsets[swarm[i], 1]
        x[i, 0], x[i, 1], v[i, 0], v[i, 1] = x0, x1, native[q, 2], native[q, 3]
        if status < 0 and not (math.isfinite(x0) and math.isfinite(x1) and math.isfinite(native[q, 2])
                               and math.isfinite(native[q, 3])):
            status = i
    pairs = np.empty((8 * n, 2), np.int64)
    if status >= 0:
        return PassArrays(x, v, rel, y, f, region_pen, index, distance, pairs[:0], np.empty(0), spacing_pen, outside,
                          wall_vec, wall_dist, pairs[:0], status)
    for i in range(n):
        sw = swarm[i]
        r0, r1 = x[i, 0] - xo[sw, 0], x[i, 1] - xo[sw, 1]
        rel[i, 0], rel[i, 1] = r0, r1
        # y = C (x − x_o), summed in the order of numpy's einsum (no fused multiply-add)
        y[i, 0] = C[sw, 0, 0] * r0 + C[sw, 0, 1] * r1
        y[i, 1] = C[sw, 1, 0] * r0 + C[sw, 1, 1] * r1
    _region_terms(y, c.a, c.b, c.p, c.factor, c.k_region, f, region_pen)
    count = 0
    if n < 2:
        index.fill(-1)
        distance.fill(np.inf)
    else:
        count = _sense(x, swarm, num_swarms, c.radius, index, distance, pairs)
        if count > pairs.shape[0]:
            pairs = np.empty((count, 2), np.int64)
            _sense(x, swarm, num_swarms, c.radius, index, distance, pairs)
        if count < 0:
            status, count = -2, 0
    sensed = pairs[:count]
    close, d2 = np.empty((count, 2), np.int64), np.empty(count)
    kept = 0
    if spacing_from_sensed and status == -1:
        kept = _spacing(sensed, y, c.spacing_r, c.k_spacing, close, d2, spacing_pen)
    if c.outside_kind >= 0:
        _outside_distances(y, f, C_inv, swarm, c.outside_kind, c.outside_size, outside)
    _wall_vectors(x, lo, hi, c.wall_range, wall_vec, wall_dist)
    return PassArrays(x, v, rel, y, f, region_pen, index, distance, close[:kept], d2[:kept], spacing_pen, outside,
                      wall_vec, wall_dist, sensed, status)


@jit
def take_pass(t, native, robot_native, offsets, swarm, lo, hi, c):
    """The regions' states at times t (K,) (:func:`region_states`) and then the observation pass
    (:func:`_observe_pass`), with the scenario's :class:`PassConstants` ``c``, in one call; returns a
    :class:`FusedPass`, whose paper observation (R, c.obs_size) is built by :func:`_observations`
    with field starts ``c.obs_offsets``, or is (0, 0) when those are empty or the pass did not
    finish its neighbour table."""
    block, xo, s, C, C_inv = _region_block(t, c.start, c.velocity, c.theta, c.s1, c.s2)
    s_max = -np.inf
    for i in range(s.shape[0]):
        s_max = max(s_max, s[i, 0], s[i, 1])
    # ‖y_i − y_j‖ < r implies ‖x_i − x_j‖ < r·max(s): the sensed pairs then hold every spacing pair
    in_sensed = c.spacing_r * s_max < c.radius
    out = _observe_pass((native, robot_native, offsets, swarm), t.shape[0], (xo, C, C_inv), in_sensed, (lo, hi), c)
    if c.obs_offsets.shape[0] == 0 or out.status != -1:
        return FusedPass(block, out, in_sensed, np.empty((0, 0)))
    obs = np.empty((robot_native.shape[0], c.obs_size))
    _observations(out.rel, out.v, block[:, PUBLISHED_FIRST:PUBLISHED_END], swarm, out.neighbors,
                  (out.wall_vector, out.wall_distance), c.obs_offsets, obs)
    return FusedPass(block, out, in_sensed, obs)
