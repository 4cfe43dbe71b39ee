"""The swarm's per-step metrics, one pass."""

from __future__ import annotations

import math

import numpy as np

from swarm_region_env.kernels._jit import jit
from swarm_region_env.metrics import STEP_KEYS

# What step_metrics reads, by name: the step's arrays (one tuple) and the scenario's constants (another). A
# tuple is read by a compile-time index, one constant per name, generated here from the names (and held to
# them in tests/test_kernels.py): numba types a plain tuple as fast as separate arguments, a namedtuple not.
METRIC_ARRAYS = ("swarm", "outside", "f", "neighbor_distance", "pairs", "d2", "wall_distance", "x", "xo", "forces",
                 "t", "new_pairs", "new_walls", "lost", "contacts")
(A_SWARM, A_OUTSIDE, A_F, A_NEAREST, A_PAIRS, A_D2, A_WALL, A_X, A_XO, A_FORCES, A_T, A_NEW_PAIRS, A_NEW_WALLS,
 A_LOST, A_CONTACTS) = range(len(METRIC_ARRAYS))
METRIC_CONSTANTS = ("dt", "r", "tolerance", "walls", "far_side", "formation_d2", "score_d2")
C_DT, C_R, C_TOL, C_WALLS, C_FAR_SIDE, C_FORMATION_D2, C_SCORE_D2 = range(len(METRIC_CONSTANTS))
# the output's columns, from STEP_KEYS (the score's thresholds fill the last ones)
(K_TIME, K_ROBOTS, K_LOST, K_INSIDE, K_STRICT, K_MAX_OUT, K_MIN_NEAR, K_MIN_RS, K_IN_WALLS, K_LAG, K_BEFORE,
 K_MAX_F, K_MEAN_F, K_EFFORT, K_NEW_PAIRS, K_NEW_WALLS, K_FORMED) = (STEP_KEYS.index(k) for k in (
    "time", "robots", "lost", "fraction_inside", "fraction_strictly_inside", "max_outside_distance",
    "min_pair_distance", "min_pair_distance_over_rs", "robots_inside_walls", "centroid_lag",
    "robots_before_obstacle", "max_force", "mean_force", "effort", "collisions_began", "wall_hits_began",
    "fraction_in_formation"))


@jit
def crowded(pairs, d2, formation_d2, n):
    """(n,) bool: the robots in a spacing pair (``pairs`` (Q, 2), squared region-frame distances ``d2`` (Q,))
    closer than √formation_d2. With :func:`placed`, the one definition of "out of formation"
    (metrics.out_of_formation): the step metrics and the learner's formation term read both."""
    out = np.zeros(n, np.bool_)
    for p in range(pairs.shape[0]):
        if d2[p] < formation_d2:
            out[pairs[p, 0]] = True
            out[pairs[p, 1]] = True
    return out


@jit
def closest_pair_d2(pairs, d2, n):
    """(n,) each robot's smallest squared region-frame distance over the spacing pairs (``pairs`` (Q, 2),
    ``d2`` (Q,)); inf for a robot in none."""
    nearest = np.full(n, np.inf)
    for p in range(pairs.shape[0]):
        nearest[pairs[p, 0]] = min(nearest[pairs[p, 0]], d2[p])
        nearest[pairs[p, 1]] = min(nearest[pairs[p, 1]], d2[p])
    return nearest


@jit
def placed(outside, contacts, tolerance):
    """A robot inside the region (its outside distance within ``tolerance``, m) and touching no robot."""
    return not (outside > tolerance or contacts > 0)


@jit
def step_metrics(arrays, constants, out):
    """One step's metrics (tests/oracles.py's ``step_metrics``) in one pass (columns in STEP_KEYS order;
    sums run in row order). ``arrays``: the step's arrays in :data:`METRIC_ARRAYS` order; ``constants``:
    :data:`METRIC_CONSTANTS`. The nearest neighbour is column 0 of neighbor_distance (R, K_nb), inf without
    slots; ``score_d2`` (S,): the squared region-frame spacings of the score's thresholds
    (metrics.SCORE_SPACINGS), whose in-formation fractions fill the last S columns."""
    swarm, outside, f, neighbor_distance = arrays[A_SWARM], arrays[A_OUTSIDE], arrays[A_F], arrays[A_NEAREST]
    pairs, d2, wall_dist, x, xo = arrays[A_PAIRS], arrays[A_D2], arrays[A_WALL], arrays[A_X], arrays[A_XO]
    forces, t, new_pairs, new_walls = arrays[A_FORCES], arrays[A_T], arrays[A_NEW_PAIRS], arrays[A_NEW_WALLS]
    lost, contacts = arrays[A_LOST], arrays[A_CONTACTS]
    dt, r, tol, walls = constants[C_DT], constants[C_R], constants[C_TOL], constants[C_WALLS]
    far_side, formation_d2, score_d2 = constants[C_FAR_SIDE], constants[C_FORMATION_D2], constants[C_SCORE_D2]
    K = out.shape[0]
    S = score_d2.shape[0]
    first = out.shape[1] - S
    bad = crowded(pairs, d2, formation_d2, swarm.shape[0])
    nearest = closest_pair_d2(pairs, d2, swarm.shape[0])
    formed = np.zeros(K)
    formed_at = np.zeros((K, S))
    robots, inside, strict, sum_x = np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K)
    max_out, min_near, min_d2 = np.zeros(K), np.full(K, np.inf), np.full(K, np.inf)
    in_walls, before, max_f, sum_f, sum_f2 = np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K)
    for i in range(swarm.shape[0]):
        k = swarm[i]
        robots[k] += 1.0
        inside[k] += 1.0 if outside[i] <= tol else 0.0
        ok = placed(outside[i], contacts[i], tol)
        formed[k] += 1.0 if ok and not bad[i] else 0.0
        if ok:
            for c in range(S):
                formed_at[k, c] += 1.0 if nearest[i] >= score_d2[c] else 0.0
        fmax = -np.inf
        for c in range(f.shape[1]):
            fmax = max(fmax, f[i, c])
        strict[k] += 1.0 if fmax <= 0.0 else 0.0
        max_out[k] = max(max_out[k], outside[i])
        min_near[k] = min(min_near[k], neighbor_distance[i, 0] if neighbor_distance.shape[1] else np.inf)
        sum_x[k] += x[i, 0]
        if walls:
            in_walls[k] += 1.0 if wall_dist[i] <= 0.0 else 0.0
            before[k] += 1.0 if x[i, 0] < far_side else 0.0
        u2 = forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]
        u = math.sqrt(u2)
        max_f[k] = max(max_f[k], u)
        sum_f[k] += u
        sum_f2[k] += u2
    for p in range(pairs.shape[0]):
        k = swarm[pairs[p, 0]]
        min_d2[k] = min(min_d2[k], d2[p])
    for k in range(K):
        denom = max(robots[k] + lost[k], 1.0)
        n = max(robots[k], 1.0)
        out[k, K_TIME], out[k, K_ROBOTS], out[k, K_LOST] = t[k], robots[k], lost[k]
        out[k, K_INSIDE], out[k, K_STRICT], out[k, K_MAX_OUT] = inside[k] / denom, strict[k] / denom, max_out[k]
        out[k, K_MIN_NEAR], out[k, K_MIN_RS] = min_near[k], min(math.sqrt(min_d2[k]) / r, 1.0)
        out[k, K_IN_WALLS] = in_walls[k]
        out[k, K_LAG] = xo[k, 0] - sum_x[k] / n if robots[k] > 0 else 0.0
        out[k, K_BEFORE], out[k, K_MAX_F], out[k, K_MEAN_F] = before[k], max_f[k], sum_f[k] / n
        out[k, K_EFFORT], out[k, K_NEW_PAIRS], out[k, K_NEW_WALLS] = sum_f2[k] * dt, new_pairs[k], new_walls[k]
        out[k, K_FORMED] = formed[k] / denom
        for c in range(S):
            out[k, first + c] = formed_at[k, c] / denom
