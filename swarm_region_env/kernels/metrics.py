"""The swarm's per-step metrics, one pass."""

from __future__ import annotations

import math

import numpy as np

from swarm_region_env.kernels._jit import jit


@jit
def _step_metrics(swarm, outside, f, neighbor_distance, pairs, d2, wall_dist, x, xo, forces, t, dt, r, tol,
                  walls, far_side, new_pairs, new_walls, lost, contacts, formation_d2, score_d2, out):
    """One step's metrics (tests/oracles.py's ``step_metrics``) in one pass (columns in STEP_KEYS order;
    sums run in row order); the nearest neighbour is column 0 of neighbor_distance (R, K_nb), inf without slots.
    ``score_d2`` (S,): the squared region-frame spacings of the score's thresholds (metrics.SCORE_SPACINGS),
    whose in-formation fractions fill the last S columns."""
    K = out.shape[0]
    S = score_d2.shape[0]
    first = out.shape[1] - S
    bad = np.zeros(swarm.shape[0], np.bool_)  # out of formation (metrics.out_of_formation)
    nearest = np.full(swarm.shape[0], np.inf)  # each robot's closest spacing pair, squared, region frame
    for p in range(pairs.shape[0]):
        if d2[p] < formation_d2:
            bad[pairs[p, 0]] = True
            bad[pairs[p, 1]] = True
        nearest[pairs[p, 0]] = min(nearest[pairs[p, 0]], d2[p])
        nearest[pairs[p, 1]] = min(nearest[pairs[p, 1]], d2[p])
    formed = np.zeros(K)
    formed_at = np.zeros((K, S))
    robots, inside, strict, sum_x = np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K)
    max_out, min_near, min_d2 = np.zeros(K), np.full(K, np.inf), np.full(K, np.inf)
    in_walls, before, max_f, sum_f, sum_f2 = np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K)
    for i in range(swarm.shape[0]):
        k = swarm[i]
        robots[k] += 1.0
        inside[k] += 1.0 if outside[i] <= tol else 0.0
        placed = not (outside[i] > tol or contacts[i] > 0)
        formed[k] += 1.0 if placed and not bad[i] else 0.0
        if placed:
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
        out[k, 0], out[k, 1], out[k, 2] = t[k], robots[k], lost[k]
        out[k, 3], out[k, 4], out[k, 5] = inside[k] / denom, strict[k] / denom, max_out[k]
        out[k, 6], out[k, 7] = min_near[k], min(math.sqrt(min_d2[k]) / r, 1.0)
        out[k, 8] = in_walls[k]
        out[k, 9] = xo[k, 0] - sum_x[k] / n if robots[k] > 0 else 0.0
        out[k, 10], out[k, 11], out[k, 12] = before[k], max_f[k], sum_f[k] / n
        out[k, 13], out[k, 14], out[k, 15] = sum_f2[k] * dt, new_pairs[k], new_walls[k]
        out[k, 16] = formed[k] / denom
        for c in range(S):
            out[k, first + c] = formed_at[k, c] / denom
