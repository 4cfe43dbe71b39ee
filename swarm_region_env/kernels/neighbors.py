"""Neighbour search over a uniform cell grid of the sensing radius, and the spacing pairs' terms.

A counting sort into cells, then the 3×3 cells around each robot: what the paper's fixed sensing
radius asks for. When the robots are spread so thinly that the grid would have far more cells than
robots, the caller falls back to scipy's cKDTree (:mod:`swarm_region_env.neighbors`)."""

from __future__ import annotations

import math

import numpy as np

from swarm_region_env.kernels._jit import jit

# A grid with more cells than this many per robot is too sparse to pay; cKDTree takes over.
_MAX_CELLS_PER_ROBOT = 16


@jit
def _grid(x, swarm, num_swarms, cell):
    """Counting sort of the points (N, 2) into square cells of side ``cell``, one grid per swarm
    (``swarm`` (N,) in 0..num_swarms−1), each over that swarm's own bounding box.

    Returns nx, ny, base (each (K,): swarm k's cells are base[k] + ix·ny[k] + iy), start
    (cells + 1) and items (N): the points of cell c are items[start[c]:start[c+1]], in increasing
    index. nx[0] = −1 when the grids would be too sparse or a coordinate is not finite.
    """
    n = x.shape[0]
    K = num_swarms
    lo0, lo1 = np.full(K, np.inf), np.full(K, np.inf)
    hi0, hi1 = np.full(K, -np.inf), np.full(K, -np.inf)
    finite = True
    for i in range(n):
        s = swarm[i]
        finite &= math.isfinite(x[i, 0]) and math.isfinite(x[i, 1])
        lo0[s], hi0[s] = min(lo0[s], x[i, 0]), max(hi0[s], x[i, 0])
        lo1[s], hi1[s] = min(lo1[s], x[i, 1]), max(hi1[s], x[i, 1])
    nx, ny, base = np.zeros(K, np.int64), np.zeros(K, np.int64), np.zeros(K, np.int64)
    cells_f = 0.0
    total = 0
    for s in range(K):
        if hi0[s] < lo0[s]:  # an empty swarm
            continue
        fx, fy = (hi0[s] - lo0[s]) / cell + 1.0, (hi1[s] - lo1[s]) / cell + 1.0
        if not (math.isfinite(fx) and math.isfinite(fy)):
            finite = False
            break
        cells_f += fx * fy
        nx[s], ny[s] = np.int64(fx), np.int64(fy)
        base[s] = total
        total += nx[s] * ny[s]
    # a position that is not finite would index outside the grid; too sparse a grid does not pay:
    # either way the tree takes over
    if not finite or cells_f > _MAX_CELLS_PER_ROBOT * n + 64 * K:
        nx[0] = -1
        return nx, ny, base, np.empty(0, np.int64), np.empty(0, np.int64)
    cells = np.empty(n, np.int64)
    start = np.zeros(total + 1, np.int64)
    for i in range(n):
        s = swarm[i]
        c = base[s] + np.int64((x[i, 0] - lo0[s]) / cell) * ny[s] + np.int64((x[i, 1] - lo1[s]) / cell)
        cells[i] = c
        start[c + 1] += 1
    for c in range(total):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    items = np.empty(n, np.int64)
    for i in range(n):
        items[fill[cells[i]]] = i
        fill[cells[i]] += 1
    return nx, ny, base, start, items


@jit
def _sense(x, swarm, num_swarms, radius, index, distance, pairs):
    """Pairs within ``radius`` (≤) in the same swarm and the K nearest of each robot, in one pass
    over the grids.

    Fills index (N, K) / distance (N, K) (−1 / inf for empty slots; ties broken by the offset
    vector, as :func:`neighbors.nearest_from_pairs`) and the first rows of pairs (cap, 2) with
    (i, j), i < j. Returns the number of pairs (more than cap: call again with room for them),
    or −1 if the grid is too sparse.
    """
    n, k = index.shape
    cap = pairs.shape[0]
    r2 = radius * radius
    nxs, nys, bases, start, items = _grid(x, swarm, num_swarms, radius)
    if nxs[0] < 0:
        return -1
    xs = np.empty((n, 2))
    for q in range(n):
        xs[q, 0], xs[q, 1] = x[items[q], 0], x[items[q], 1]
    cand = np.empty(n, np.int64)
    best_j = np.empty(k, np.int64)
    best_d, best_x, best_y = np.empty(k), np.empty(k), np.empty(k)
    npairs = 0
    for sw in range(num_swarms):
        nx, ny, base = nxs[sw], nys[sw], bases[sw]
        for ix in range(nx):
            for iy in range(ny):
                c0 = base + ix * ny + iy
                for p in range(start[c0], start[c0 + 1]):
                    px, py = xs[p, 0], xs[p, 1]
                    m = 0
                    for a in range(max(ix - 1, 0), min(ix + 2, nx)):
                        lo, hi = start[base + a * ny + max(iy - 1, 0)], start[base + a * ny + min(iy + 2, ny)]
                        for q in range(lo, hi):
                            ox, oy = xs[q, 0] - px, xs[q, 1] - py
                            # branch-free: the within-radius test is a coin flip the CPU cannot predict
                            cand[m] = q
                            m += (ox * ox + oy * oy <= r2) & (q != p)
                    i = items[p]
                    filled = 0
                    for c in range(m):
                        q = cand[c]
                        j = items[q]
                        if q > p:
                            if npairs < cap:
                                pairs[npairs, 0], pairs[npairs, 1] = min(i, j), max(i, j)
                            npairs += 1
                        ox, oy = x[j, 0] - x[i, 0], x[j, 1] - x[i, 1]
                        d = math.sqrt(ox * ox + oy * oy)
                        s = filled
                        while s > 0 and (best_d[s - 1] > d or (best_d[s - 1] == d and (
                                best_x[s - 1] > ox or (best_x[s - 1] == ox and best_y[s - 1] > oy)))):
                            s -= 1
                        if s >= k:
                            continue
                        for t in range(min(filled, k - 1), s, -1):
                            best_j[t], best_d[t] = best_j[t - 1], best_d[t - 1]
                            best_x[t], best_y[t] = best_x[t - 1], best_y[t - 1]
                        best_j[s], best_d[s], best_x[s], best_y[s] = j, d, ox, oy
                        filled = min(filled + 1, k)
                    for t in range(filled):
                        index[i, t], distance[i, t] = best_j[t], best_d[t]
                    for t in range(filled, k):
                        index[i, t], distance[i, t] = -1, np.inf
    return npairs


def sense(points: np.ndarray, radius: float, k: int, swarm: np.ndarray | None = None, num_swarms: int = 1
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Pairs (P, 2) with ‖p_i − p_j‖ ≤ radius in the same swarm, and index (N, K), distance (N, K)
    of the K nearest of each robot among its swarm.

    Same results as ``neighbors.sense`` (pairs in another order); ``None`` when the points are
    too spread out for the grid. ``swarm`` (N,) defaults to one swarm.
    """
    n = points.shape[0]
    index = np.empty((n, k), np.int64)
    distance = np.empty((n, k))
    if n < 2:
        index.fill(-1)
        distance.fill(np.inf)
        return np.empty((0, 2), np.int64), index, distance
    x = np.ascontiguousarray(points, dtype=np.float64)
    sw = np.zeros(n, np.int64) if swarm is None else np.ascontiguousarray(swarm, dtype=np.int64)
    pairs = np.empty((8 * n, 2), np.int64)
    count = _sense(x, sw, int(num_swarms), float(radius), index, distance, pairs)
    if count < 0:
        return None
    if count > pairs.shape[0]:
        pairs = np.empty((count, 2), np.int64)
        _sense(x, sw, int(num_swarms), float(radius), index, distance, pairs)
    return pairs[:count], index, distance


@jit
def _spacing(pairs, y, r, k_spacing, close, d2_out, penalty):
    """Keep the pairs with ‖y_i − y_j‖ < r; their d² and Σ_j k g⁺² per robot. Returns how many."""
    r2 = r * r
    n = y.shape[0]
    first = np.zeros(n)
    second = np.zeros(n)
    m = 0
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        d0, d1 = y[i, 0] - y[j, 0], y[i, 1] - y[j, 1]
        d2 = d0 * d0 + d1 * d1
        if d2 < r2:
            close[m, 0], close[m, 1] = i, j
            d2_out[m] = d2
            g = max(r2 - d2, 0.0)
            w = k_spacing * g * g
            first[i] += w
            second[j] += w
            m += 1
    for i in range(n):
        penalty[i] = first[i] + second[i]
    return m


def spacing(pairs: np.ndarray, y: np.ndarray, r: float, k_spacing: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The spacing pairs among ``pairs`` (P, 2) in the region frame y (N, 2): pairs (Q, 2) with
    ‖y_i − y_j‖ < r, their squared distances (Q,), and Σ_j k_ij g_ij⁺² per robot (N,).
    As tests/oracles.py's ``spacing_penalty`` over the filtered pairs."""
    close = np.empty((pairs.shape[0], 2), np.int64)
    d2 = np.empty(pairs.shape[0])
    penalty = np.empty(y.shape[0])
    m = _spacing(np.ascontiguousarray(pairs, dtype=np.int64), np.ascontiguousarray(y), float(r), float(k_spacing),
                 close, d2, penalty)
    return close[:m], d2[:m], penalty
