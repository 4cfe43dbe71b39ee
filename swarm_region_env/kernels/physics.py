"""The robots' velocity update, the P loop of velocity commands, force saturation and the
flow-velocity command of the learner's action."""

from __future__ import annotations

import math

import numpy as np

from swarm_region_env.kernels._jit import jit


@jit
def semi_implicit_velocity(v, u, beta, dt_m, out):
    """out = v + dt/M · (u − β v), row by row (physics.World.step's update, the same operations)."""
    for i in range(v.shape[0]):
        for d in range(2):
            out[i, d] = v[i, d] + (u[i, d] - beta[i, 0] * v[i, d]) * dt_m[i, 0]


@jit
def track_velocity(v, target, gain, u_max, beta, dt_m, out, force_sum):
    """One physics step of velocity commands: u = gain (v_cmd − v) saturated to ‖u‖ ≤ u_max (added to
    force_sum), then out = v + dt/M (u − β v); as tests/oracles.py's ``_track_velocity``, operation by operation."""
    for i in range(v.shape[0]):
        u0 = (target[i, 0] - v[i, 0]) * gain
        u1 = (target[i, 1] - v[i, 1]) * gain
        norm = math.hypot(u0, u1)
        if norm > u_max:
            scale = u_max / norm
            u0 *= scale
            u1 *= scale
        force_sum[i, 0] += u0
        force_sum[i, 1] += u1
        out[i, 0] = v[i, 0] + (u0 - beta[i, 0] * v[i, 0]) * dt_m[i, 0]
        out[i, 1] = v[i, 1] + (u1 - beta[i, 0] * v[i, 1]) * dt_m[i, 0]


@jit
def force_command(a, box, factor, u_max):
    """:func:`actions.forces` in one pass: forces (n, 2) from actions clipped to [−box, box] per component,
    and the first non-finite row (−1 if none)."""
    n = a.shape[0]
    u = np.empty((n, 2))
    for i in range(n):
        if not (math.isfinite(a[i, 0]) and math.isfinite(a[i, 1])):
            return u, i
    for i in range(n):
        u0, u1 = min(max(a[i, 0], -box), box), min(max(a[i, 1], -box), box)
        if factor != 1.0:
            u0, u1 = u0 * factor, u1 * factor
        norm = math.hypot(u0, u1)
        if norm > u_max:
            scale = u_max / norm
            u0, u1 = u0 * scale, u1 * scale
        u[i, 0], u[i, 1] = u0, u1
    return u, -1


@jit
def flow_velocity_targets(a, xo_dot, C_inv, C_dot, rel, swarm, cos_th, sin_th):
    """:func:`actions.to_command` for ``flow_velocity`` in one pass: ẋ_o − C⁻¹Ċ (x − x_o) + Rᵀ a, the
    products summed as numpy's einsum; a (R, 2) already scaled to m/s, cos_th, sin_th (R,)."""
    K, n = xo_dot.shape[0], a.shape[0]
    A = np.empty((K, 2, 2))
    for k in range(K):
        for i in range(2):
            for j in range(2):
                A[k, i, j] = C_inv[k, i, 0] * C_dot[k, 0, j] + C_inv[k, i, 1] * C_dot[k, 1, j]
    out = np.empty((n, 2))
    for i in range(n):
        k = swarm[i]
        r0, r1 = rel[i, 0], rel[i, 1]
        c, s = cos_th[i], sin_th[i]
        out[i, 0] = (xo_dot[k, 0] - (A[k, 0, 0] * r0 + A[k, 0, 1] * r1)) + (c * a[i, 0] + -s * a[i, 1])
        out[i, 1] = (xo_dot[k, 1] - (A[k, 1, 0] * r0 + A[k, 1, 1] * r1)) + (s * a[i, 0] + c * a[i, 1])
    return out


@jit
def _row_of(body_id, sorted_ids, sorted_rows):
    """The row of the body with this id (−1: not a robot)."""
    at = np.searchsorted(sorted_ids, body_id)
    if at < sorted_ids.shape[0] and sorted_ids[at] == body_id:
        return sorted_rows[at]
    return -1


@jit
def rows_of(body_ids, sorted_ids, sorted_rows):
    """The row of each body id (B,) through ``sorted_ids`` (ascending) and ``sorted_rows`` (−1: not a robot)."""
    out = np.empty(body_ids.shape[0], np.int64)
    for i in range(body_ids.shape[0]):
        out[i] = _row_of(body_ids[i], sorted_ids, sorted_rows)
    return out


@jit
def count_contacts(ints, sorted_ids, sorted_rows, swarm, counts, scratch):
    """One physics step's arbiters into the env step's contact counts, in place.

    ``ints`` (4A,) int64: pymunk's arbiter records (body id a, body id b, first contact, contact count);
    an arbiter without contacts counts for nothing. A body id is a robot's row through ``sorted_ids``
    (ascending) and ``sorted_rows``, or none (a wall's static body). ``counts`` = (robot, wall, new_pairs,
    new_walls): per robot, ``robot`` / ``wall`` (R,) keep the most robot–robot / robot–wall contacts at any
    step so far (this step's counts in ``scratch`` (2, R)); per swarm, ``new_pairs`` / ``new_walls`` (K,)
    add the contacts that began at this step.
    """
    robot, wall, new_pairs, new_walls = counts
    step_robot, step_wall = scratch[0], scratch[1]
    step_robot[:] = 0
    step_wall[:] = 0
    for p in range(ints.shape[0] // 4):
        if ints[4 * p + 3] <= 0:
            continue
        a, b = _row_of(ints[4 * p], sorted_ids, sorted_rows), _row_of(ints[4 * p + 1], sorted_ids, sorted_rows)
        first = ints[4 * p + 2] != 0
        if a >= 0 and b >= 0:
            step_robot[a] += 1
            step_robot[b] += 1
            if first:
                new_pairs[swarm[a]] += 1
        elif a >= 0 or b >= 0:
            r = a if a >= 0 else b
            step_wall[r] += 1
            if first:
                new_walls[swarm[r]] += 1
    for i in range(robot.shape[0]):
        robot[i] = max(robot[i], step_robot[i])
        wall[i] = max(wall[i], step_wall[i])
