"""The observation arrays: the paper interface's, the learner interface's, and the wall vectors."""

from __future__ import annotations

import math

import numpy as np

from swarm_region_env.kernels._jit import jit


@jit
def _observations(rel, vel, published, swarm, index, walls, offsets, obs):
    """The paper observation in one pass; ``walls`` = (wall vectors (N, 2), their lengths (N,));
    ``offsets`` = the layout's field starts (rel_position, velocity, region, neighbor_rel_position,
    neighbor_rel_velocity, neighbor_mask, wall_vector, wall_distance)."""
    wall_vec, wall_dist = walls
    n, k = index.shape
    npub = published.shape[1]
    o_rel, o_vel, o_pub, o_np, o_nv, o_mask, o_wall, o_wd = (offsets[0], offsets[1], offsets[2], offsets[3],
                                                            offsets[4], offsets[5], offsets[6], offsets[7])
    for i in range(n):
        row = obs[i]
        rx, ry, vx, vy = rel[i, 0], rel[i, 1], vel[i, 0], vel[i, 1]
        row[o_rel], row[o_rel + 1] = rx, ry
        row[o_vel], row[o_vel + 1] = vx, vy
        pub = published[swarm[i]]
        for c in range(npub):
            row[o_pub + c] = pub[c]
        for s in range(k):
            j = index[i, s]
            if j < 0:  # an empty slot reads as zeros, as in the numpy reference
                row[o_np + 2 * s], row[o_np + 2 * s + 1] = 0.0, 0.0
                row[o_nv + 2 * s], row[o_nv + 2 * s + 1] = 0.0, 0.0
                row[o_mask + s] = 0.0
            else:
                row[o_np + 2 * s], row[o_np + 2 * s + 1] = rel[j, 0] - rx, rel[j, 1] - ry
                row[o_nv + 2 * s], row[o_nv + 2 * s + 1] = vel[j, 0] - vx, vel[j, 1] - vy
                row[o_mask + s] = 1.0
        row[o_wall], row[o_wall + 1] = wall_vec[i, 0], wall_vec[i, 1]
        row[o_wd] = wall_dist[i]


def observations(rel_position: np.ndarray, velocity: np.ndarray, published: np.ndarray, swarm: np.ndarray,
                 neighbor_index: np.ndarray, walls: tuple[np.ndarray, np.ndarray], offsets: np.ndarray,
                 size: int) -> np.ndarray:
    """The paper observation (N, ``size``) in :func:`observations.observation_layout` order (tests/oracles.py's
    ``build_observations``); ``published`` (K, 13); ``walls`` = (wall vectors (N, 2), their lengths (N,))."""
    n = neighbor_index.shape[0]
    obs = np.empty((n, size))
    walls = (np.ascontiguousarray(walls[0]), np.ascontiguousarray(walls[1]))
    _observations(np.ascontiguousarray(rel_position), np.ascontiguousarray(velocity),
                  np.ascontiguousarray(published, dtype=np.float64), np.ascontiguousarray(swarm, dtype=np.int64),
                  np.ascontiguousarray(neighbor_index), walls, offsets, obs)
    return obs


@jit
def _wall_vectors(x, lo, hi, max_range, vec, dist):
    for i in range(x.shape[0]):
        best, bx, by = np.inf, 0.0, 0.0
        for w in range(lo.shape[0]):
            # the nearest point of a box is the position clamped into it
            dx = min(max(x[i, 0], lo[w, 0]), hi[w, 0]) - x[i, 0]
            dy = min(max(x[i, 1], lo[w, 1]), hi[w, 1]) - x[i, 1]
            d2 = dx * dx + dy * dy
            if d2 < best:
                best, bx, by = d2, dx, dy
        d = math.sqrt(best)
        if d >= max_range:
            vec[i, 0], vec[i, 1], dist[i] = 0.0, 0.0, max_range
        else:
            vec[i, 0], vec[i, 1], dist[i] = bx, by, d


def wall_vectors(x: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_range: float) -> tuple[np.ndarray, np.ndarray]:
    """Vector (N, 2) from each position to the nearest point of the boxes [lo, hi] (W, 2) and its length (N,),
    m; walls farther than ``max_range`` (or none, W = 0) read as a zero vector at distance ``max_range``."""
    n = x.shape[0]
    vec, dist = np.empty((n, 2)), np.empty(n)
    _wall_vectors(np.ascontiguousarray(x), lo, hi, float(max_range), vec, dist)
    return vec, dist


# What learner_observations reads, by name (tuples read by a compile-time index, as kernels/metrics.py explains;
# held to the names in tests/test_kernels.py): the step's arrays, the scenario's constants, and the learner
# layout's fields, in interfaces.learner.learner_layout's order (offsets holds their starts; the speed field
# is there only with observe_speed).
LEARNER_ARRAYS = ("y", "v", "rel", "xo_dot", "C", "C_dot", "s", "s_dot", "theta_dot", "swarm", "outside",
                  "neighbors", "wall_vector", "wall_distance", "cos_theta", "sin_theta")
(L_Y, L_V, L_REL, L_XO_DOT, L_C, L_C_DOT, L_S, L_S_DOT, L_THETA_DOT, L_SWARM, L_OUTSIDE, L_NEIGHBORS, L_WALL_VEC,
 L_WALL_DIST, L_COS, L_SIN) = range(len(LEARNER_ARRAYS))
LEARNER_CONSTANTS = ("extent", "velocity_scale", "spacing_r", "wall_range", "speed", "offsets", "lo", "hi")
Q_EXTENT, Q_VSCALE, Q_SPACING, Q_WALL_RANGE, Q_SPEED, Q_OFFSETS, Q_LO, Q_HI = range(len(LEARNER_CONSTANTS))
LEARNER_FIELDS = ("position", "velocity", "outside", "phase", "neighbor_position", "neighbor_velocity",
                  "neighbor_mask", "wall_vector", "wall_distance", "speed")
F_POS, F_VEL, F_OUT, F_PHASE, F_NPOS, F_NVEL, F_MASK, F_WALL, F_WALL_DIST, F_SPEED = range(len(LEARNER_FIELDS))


@jit
def learner_observations(arrays, constants):
    """:meth:`interfaces.learner.LearnerInterface.observe` in one pass, the same operations in the
    same order (ẏ summed as numpy's einsum, the clip as numpy's); ``arrays`` in :data:`LEARNER_ARRAYS` order
    (cos_theta, sin_theta (R,) of each row's region angle), ``constants`` in :data:`LEARNER_CONSTANTS` order
    (offsets the layout's field starts in :data:`LEARNER_FIELDS` order; lo, hi (D,) the clip bounds)."""
    y, v, rel, xo_dot, C, C_dot = (arrays[L_Y], arrays[L_V], arrays[L_REL], arrays[L_XO_DOT], arrays[L_C],
                                   arrays[L_C_DOT])
    s, s_dot, theta_dot, swarm, outside = arrays[L_S], arrays[L_S_DOT], arrays[L_THETA_DOT], arrays[L_SWARM], \
        arrays[L_OUTSIDE]
    neighbors, wall_vec, wall_dist = arrays[L_NEIGHBORS], arrays[L_WALL_VEC], arrays[L_WALL_DIST]
    cos_th, sin_th = arrays[L_COS], arrays[L_SIN]
    extent, velocity_scale, spacing_r = constants[Q_EXTENT], constants[Q_VSCALE], constants[Q_SPACING]
    wall_range, speed, offsets = constants[Q_WALL_RANGE], constants[Q_SPEED], constants[Q_OFFSETS]
    lo, hi = constants[Q_LO], constants[Q_HI]
    n, k = neighbors.shape
    D = lo.shape[0]
    o_pos, o_vel, o_out, o_phase = offsets[F_POS], offsets[F_VEL], offsets[F_OUT], offsets[F_PHASE]
    o_np, o_nv, o_mask, o_wall, o_wd = (offsets[F_NPOS], offsets[F_NVEL], offsets[F_MASK], offsets[F_WALL],
                                        offsets[F_WALL_DIST])
    yd = np.empty((n, 2))
    for i in range(n):
        sw = swarm[i]
        d0, d1 = v[i, 0] - xo_dot[sw, 0], v[i, 1] - xo_dot[sw, 1]
        r0, r1 = rel[i, 0], rel[i, 1]
        yd[i, 0] = (C_dot[sw, 0, 0] * r0 + C_dot[sw, 0, 1] * r1) + (C[sw, 0, 0] * d0 + C[sw, 0, 1] * d1)
        yd[i, 1] = (C_dot[sw, 1, 0] * r0 + C_dot[sw, 1, 1] * r1) + (C[sw, 1, 0] * d0 + C[sw, 1, 1] * d1)
    obs = np.zeros((n, D))
    for i in range(n):
        sw = swarm[i]
        row = obs[i]
        row[o_pos], row[o_pos + 1] = y[i, 0] / extent, y[i, 1] / extent
        row[o_vel], row[o_vel + 1] = yd[i, 0] / velocity_scale, yd[i, 1] / velocity_scale
        row[o_out] = outside[i] / (spacing_r * ((s[sw, 0] + s[sw, 1]) / 2.0))
        row[o_phase], row[o_phase + 1] = s[sw, 0], s[sw, 1]
        row[o_phase + 2], row[o_phase + 3], row[o_phase + 4] = s_dot[sw, 0], s_dot[sw, 1], theta_dot[sw]
        for q in range(k):
            j = neighbors[i, q]
            if j < 0:
                j = i  # an empty slot reads as zeros (its own offset), as in the numpy reference
            row[o_np + 2 * q] = (y[j, 0] - y[i, 0]) / spacing_r
            row[o_np + 2 * q + 1] = (y[j, 1] - y[i, 1]) / spacing_r
            row[o_nv + 2 * q] = (yd[j, 0] - yd[i, 0]) / velocity_scale
            row[o_nv + 2 * q + 1] = (yd[j, 1] - yd[i, 1]) / velocity_scale
            row[o_mask + q] = 1.0 if neighbors[i, q] >= 0 else 0.0
        w0, w1 = wall_vec[i, 0] / wall_range, wall_vec[i, 1] / wall_range
        c, sn = cos_th[i], sin_th[i]
        row[o_wall], row[o_wall + 1] = c * w0 + sn * w1, -sn * w0 + c * w1
        row[o_wd] = wall_dist[i] / wall_range
        if offsets.shape[0] > F_SPEED:  # the layout has the speed field
            row[offsets[F_SPEED]] = speed
        for d in range(D):  # numpy's clip: maximum, then minimum
            x = row[d]
            x = x if x >= lo[d] else lo[d]
            row[d] = x if x <= hi[d] else hi[d]
    return obs
