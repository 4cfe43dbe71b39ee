"""Hexagonal packings of robots in a region: the region's capacity and the start placement.

Everything here is in the region frame ``y`` (m of the unscaled region), where the spacing rule
``‖y_i − y_j‖ ≥ r`` and the region ``f_l(y) ≤ 0`` do not depend on the scaling s. Points are
"inside" when every ``f_l(y) ≤ −INSIDE_EPS``: strictly inside, with room for the rounding of the
map to the world frame and back.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from swarm_region_env.errors import ConfigError
from swarm_region_env.regions import Region

INSIDE_EPS = 1e-9
# Lattice placements (rotation, offset) tried for the capacity: a fixed set, so that the
# capacity of a region is one number.
_CAPACITY_TRIES = 64
_CAPACITY_SEED = 20090512


def _unit_lattice(reach: float, angle: float, offset: np.ndarray) -> np.ndarray:
    """Points (P, 2) of a hexagonal lattice of unit spacing covering [−reach, reach]², shifted by
    ``offset`` (2,) lattice units and rotated by ``angle`` (rad); at spacing d it is d × these."""
    # Rows j are √3/2 apart and sheared by j/2, so the index square is a parallelogram: take
    # the index ranges that cover the disk around the (rotated) box, then keep that disk.
    rho = np.sqrt(2.0) * reach + 2.0
    nj, ni = int(np.ceil(rho * 2.0 / np.sqrt(3.0))), int(np.ceil(rho * (1.0 + 1.0 / np.sqrt(3.0))))
    i, j = np.meshgrid(np.arange(-ni, ni + 1), np.arange(-nj, nj + 1), indexing="ij")
    pts = np.stack([i + 0.5 * j, j * (np.sqrt(3.0) / 2.0)], axis=-1).reshape(-1, 2) + offset
    pts = pts[np.einsum("pi,pi->p", pts, pts) <= rho * rho]
    c, s = np.cos(angle), np.sin(angle)
    return pts @ np.array([[c, s], [-s, c]])


def inside(region: Region, y: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Boolean (N,): every f_l(y) ≤ −INSIDE_EPS and, if ``margin`` > 0, at least ``margin`` (m) from the boundary."""
    ok = np.all(region.values(y) <= -INSIDE_EPS, axis=1)
    if margin > 0 and np.any(ok):
        gap = np.linalg.norm(y[ok] - region.nearest_boundary_points(y[ok]), axis=1)
        ok[np.flatnonzero(ok)[gap < margin]] = False
    return ok


class _Placement:
    """One lattice rotation and offset over a region: its points inside at any spacing."""

    def __init__(self, region: Region, angle: float, offset: np.ndarray, smallest: float, margin: float) -> None:
        self.region, self.margin = region, margin
        self.extent = max(float(np.abs(np.concatenate(region.boundaries)).max()), 1e-6)
        # covers the region's bounding box at every spacing ≥ smallest
        self.unit = _unit_lattice(self.extent / smallest, angle, offset)
        self._reach = np.abs(self.unit).max(axis=1)

    def points(self, spacing: float) -> np.ndarray:
        pts = spacing * self.unit[self._reach * spacing <= self.extent]
        return pts[inside(self.region, pts, self.margin)]


def widest_spacing(region: Region, n: int, angle: float, offset: np.ndarray, margin: float = 0.0,
                   known: float = 0.0) -> float:
    """The largest lattice spacing (m, to 1e-4 relative) at which ≥ n points of this placement lie
    inside; never below ``known`` if that spacing holds n (so a spacing tested exactly is kept)."""
    # bracketed around the spacing whose hexagonal cell (√3/2 d²) tiles the area n times
    guess = np.sqrt(2.0 * region.area / (np.sqrt(3.0) * max(n, 1)))
    lo, hi = 0.6 * guess, 1.5 * guess
    if known > 0:
        lo, hi = min(lo, known), max(hi, 1.01 * known)
    place = _Placement(region, angle, offset, lo, margin)
    if known > 0 and len(place.points(known)) >= n:
        lo = known
    while len(place.points(lo)) < n:  # very thin regions: widen the bracket downwards
        lo *= 0.5
        place = _Placement(region, angle, offset, lo, margin)
    while len(place.points(hi)) >= n:
        lo, hi = hi, 2.0 * hi
    while hi - lo > 1e-4 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if len(place.points(mid)) >= n else (lo, mid)
    return lo


def lattice_points(region: Region, spacing: float, angle: float, offset: np.ndarray, margin: float = 0.0
                   ) -> np.ndarray:
    """The points (P, 2) of one lattice placement at ``spacing`` that lie inside the region."""
    return _Placement(region, angle, offset, spacing, margin).points(spacing)


def _placements(count: int, rng: np.random.Generator) -> list[tuple[float, np.ndarray]]:
    return [(float(rng.uniform(0.0, np.pi / 3)), rng.uniform(0.0, 1.0, size=2)) for _ in range(count)]


def capacity(region: Region, spacing: float) -> int:
    """How many robots the region holds with every pair at least ``spacing`` apart (region frame, m):
    the most points of a hexagonal lattice inside it, over a fixed set of 64 rotations and offsets."""
    placements = _placements(_CAPACITY_TRIES, np.random.default_rng(_CAPACITY_SEED))
    return max(len(lattice_points(region, spacing, a, o)) for a, o in placements)


def hex_packing(region: Region, n: int, rng: np.random.Generator, spacing_cap: float, min_spacing: float = 0.0,
                margin: float = 0.0, jitter: float = 0.1, target: float = 0.0, tries: int = 8
                ) -> tuple[np.ndarray, float]:
    """n points (n, 2) strictly inside the region and the least pair distance they keep.

    Of ``tries`` seeded lattice rotations and offsets, the one whose widest spacing d that fits
    n points is largest is used; n of its points inside are drawn at random. If that d is below
    ``target``, the fixed placements of :func:`capacity` are tried too, so that n up to
    ``capacity(region, target)`` always has d ≥ ``target``. The floor no pair may close below is
    ``spacing_cap`` when d ≥ ``spacing_cap``, else min(d, ``target``). Then each point moves by up
    to ``jitter`` × d in each coordinate, but only where it stays inside and keeps the floor:
    rejected moves are undone, round by round, until no pair is closer than the floor.

    Args:
        spacing_cap: the spacing the task asks for (r); robots need not be spread wider.
        min_spacing: the closest two bodies may start (their diameter, region frame).

    Returns:
        points (n, 2) and the floor they keep, m.

    Raises:
        ConfigError: if n robots cannot be placed at least ``min_spacing`` apart.
    """
    def widest(placements):
        return max(((widest_spacing(region, n, a, o, margin, target), a, o) for a, o in placements),
                   key=lambda b: b[0])

    spacing, angle, offset = widest(_placements(tries, rng))
    if spacing < target:
        spacing, angle, offset = max((spacing, angle, offset), widest(
            _placements(_CAPACITY_TRIES, np.random.default_rng(_CAPACITY_SEED))), key=lambda b: b[0])
    # Room to spare: pairs keep the spacing asked for. Near capacity the lattice is as wide as n
    # allows and pairs keep the spacing the region allows, ``target``, which leaves the jitter room.
    floor = spacing_cap if spacing >= spacing_cap else min(spacing, target) if target > 0 else spacing
    if floor < min_spacing:
        raise ConfigError(
            f"num_robots = {n} do not fit in the {region.shape} region at t = 0 with bodies "
            f"{min_spacing:.3f} m apart (best lattice spacing {spacing:.3f} m); use fewer robots or a bigger region"
        )
    pts = lattice_points(region, spacing, angle, offset, margin)
    pts = pts[rng.choice(len(pts), size=n, replace=False)]
    if jitter > 0 and n > 0:
        pts = _jitter(region, pts, rng.uniform(-jitter, jitter, size=pts.shape) * spacing, floor, margin)
    return pts, floor


def _jitter(region: Region, pts: np.ndarray, moves: np.ndarray, floor: float, margin: float) -> np.ndarray:
    """Apply ``moves`` (n, 2) where the point stays inside and no pair closes below ``floor``."""
    moved = pts + moves
    keep = inside(region, moved, margin)
    out = np.where(keep[:, None], moved, pts)
    # A pair closer than the floor has a moved point: undo it (the lattice itself keeps the floor).
    # Undoing can bring a point close to a neighbour that moved, so repeat until none is left.
    while keep.any():
        pairs = cKDTree(out).query_pairs(floor * (1.0 - 1e-12), output_type="ndarray")
        if pairs.size == 0:
            break
        bad = np.unique(pairs.ravel())
        bad = bad[keep[bad]]
        if bad.size == 0:
            break
        keep[bad] = False
        out[bad] = pts[bad]
    return out


def min_pair_distance(pts: np.ndarray) -> float:
    """Smallest distance between two of the points (N, 2); inf for fewer than two."""
    if len(pts) < 2:
        return float("inf")
    d, _ = cKDTree(pts).query(pts, k=2)
    return float(d[:, 1].min())


def scatter(region: Region, n: int, rng: np.random.Generator, enlarge: float, min_spacing: float,
            allowed=None, attempts: int = 200) -> np.ndarray:
    """n points (n, 2) drawn uniformly in the region enlarged ``enlarge`` times (y/enlarge inside it),
    every pair at least ``min_spacing`` apart; ``allowed(y) -> (N,) bool`` can exclude more (walls).

    A fraction 1 − 1/enlarge² of them lands outside the region, whatever its shape.

    Raises:
        ConfigError: if n points do not fit after ``attempts`` rounds of draws.
    """
    extent = max(float(np.abs(np.concatenate(region.boundaries)).max()), 1e-6) * enlarge
    chosen: list[np.ndarray] = []
    for _ in range(attempts):
        cand = rng.uniform(-extent, extent, size=(4 * n + 16, 2))
        keep = region.contains(cand / enlarge)
        if allowed is not None:
            keep &= allowed(cand)
        for y in cand[keep]:
            if not chosen or np.min(np.sum((np.asarray(chosen) - y) ** 2, axis=1)) >= min_spacing**2:
                chosen.append(y)
                if len(chosen) == n:
                    return np.asarray(chosen)
    raise ConfigError(f"num_robots = {n} do not fit {min_spacing:.3f} m apart in the {region.shape} region "
                     f"enlarged {enlarge:g} times; use fewer robots or a smaller start.spacing")
