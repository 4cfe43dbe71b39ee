"""Neighbour search by scipy's cKDTree: pairs within a radius, then the K nearest per robot.

The step senses with the kernels' cell grid (:mod:`kernels`, numba: both in one pass); this is the
path it gives way to when a swarm is spread too thin for the grid, and the spacing search wider than
sensing. ``query_pairs`` at the sensing radius, then the K nearest picked from the pairs by one
sort, with the grid's result.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def sense(points: np.ndarray, radius: float, k: int, swarm: np.ndarray | None = None, num_swarms: int = 1
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pairs (P, 2), i < j, within ``radius`` (≤) of points (N, 2) in the same swarm, and the K
    nearest of each (see :func:`nearest_from_pairs`); ``swarm`` (N,) defaults to one swarm."""
    pairs = pairs_within(points, radius, strict=False, swarm=swarm, num_swarms=num_swarms)
    index, distance = nearest_from_pairs(points, pairs, k)
    return pairs, index, distance


def pairs_within(points: np.ndarray, radius: float, strict: bool = True, swarm: np.ndarray | None = None,
                 num_swarms: int = 1) -> np.ndarray:
    """Unordered index pairs (P, 2), i < j, with ‖p_i − p_j‖ < radius (≤ if not ``strict``); points (N, 2),
    pairs only within a swarm when ``swarm`` (N,) is given."""
    if swarm is not None and num_swarms > 1:
        parts = []
        for s in range(num_swarms):
            rows = np.flatnonzero(swarm == s)
            if len(rows) > 1:
                parts.append(rows[pairs_within(points[rows], radius, strict)])
        return np.concatenate(parts) if parts else np.empty((0, 2), dtype=np.intp)
    if points.shape[0] < 2:
        return np.empty((0, 2), dtype=np.intp)
    pairs = cKDTree(points).query_pairs(radius, output_type="ndarray")
    if strict and pairs.size:
        # query_pairs includes distance == radius; the spacing rule g_ij > 0 is strict.
        d = np.linalg.norm(points[pairs[:, 0]] - points[pairs[:, 1]], axis=1)
        pairs = pairs[d < radius]
    return pairs


def nearest_from_pairs(points: np.ndarray, pairs: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The K nearest other robots of each robot among the pairs (P, 2) found within the radius.

    Returns:
        index (N, K) of neighbours by increasing distance, −1 for an empty slot;
        distance (N, K), inf for an empty slot. Ties are broken by the offset vector
        (not by index), so relabelling robots permutes the result and nothing else.
    """
    n = points.shape[0]
    index = np.full((n, k), -1, dtype=np.intp)
    distance = np.full((n, k), np.inf)
    if pairs.size == 0:
        return index, distance
    src = np.concatenate([pairs[:, 0], pairs[:, 1]])
    dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
    offset = points[dst] - points[src]
    # sqrt of the sum, not hypot: the compiled kernels compute it the same way (so the two agree bit for bit)
    dist = np.sqrt(offset[:, 0] * offset[:, 0] + offset[:, 1] * offset[:, 1])
    # One float key, robot then distance: one argsort instead of a two-key lexsort.
    key = src + dist * (0.999 / (dist.max() + 1e-300))
    order = np.argsort(key)
    s_key = key[order]
    if np.any(s_key[1:] == s_key[:-1]):
        # Ties (lattice starts, or distances equal to the key's resolution): break them by
        # the offset, not by labels. Rare, and the four-key sort is slow, so only then.
        # (robots at one spot, which bodies cannot be, fall back to the index)
        order = np.lexsort((dst, offset[:, 1], offset[:, 0], dist, src))
    src, dst, dist = src[order], dst[order], dist[order]
    first = np.searchsorted(src, src, side="left")
    rank = np.arange(src.size) - first
    keep = rank < k
    index[src[keep], rank[keep]] = dst[keep]
    distance[src[keep], rank[keep]] = dist[keep]
    return index, distance
