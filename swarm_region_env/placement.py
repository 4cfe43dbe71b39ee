"""Start placement at t = 0: robots packed inside the region, without overlap, by the seed."""

from __future__ import annotations

import numpy as np

from swarm_region_env.config import StartConfig
from swarm_region_env.regions import Region


def _hex_lattice(spacing: float, half_width: float, angle: float, offset: np.ndarray) -> np.ndarray:
    n = int(np.ceil(half_width / spacing)) + 2
    i, j = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1), indexing="ij")
    pts = np.stack([(i + 0.5 * j) * spacing, j * spacing * np.sqrt(3) / 2], axis=-1).reshape(-1, 2)
    pts = pts + offset * spacing
    c, s = np.cos(angle), np.sin(angle)
    return pts @ np.array([[c, s], [-s, c]])


def hex_packing(region: Region, n: int, rng: np.random.Generator, margin: float = 0.0, jitter: float = 0.1,
                min_spacing: float = 0.0) -> np.ndarray:
    """n points (n, 2) in the region frame on a randomly rotated and offset hexagonal lattice.

    The lattice spacing is the largest (found by bisection) at which at least n lattice
    points satisfy every f_l ≤ 0 at distance ``margin`` inside the boundary; n of them
    are drawn at random, then each moves by up to ``jitter`` × spacing.

    Raises:
        ValueError: if n robots cannot be placed at least ``min_spacing`` apart.
    """
    angle = rng.uniform(0, np.pi / 3)
    offset = rng.uniform(0, 1, size=2)
    extent = max(np.abs(np.concatenate(region.boundaries)).max(), 1e-6)

    def candidates(spacing: float) -> np.ndarray:
        pts = _hex_lattice(spacing, extent, angle, offset)
        pts = pts[region.contains(pts)]
        if margin > 0 and pts.size:
            gap = np.linalg.norm(pts - region.nearest_boundary_points(pts), axis=1)
            pts = pts[gap >= margin]
        return pts

    lo, hi = 1e-4 * extent, 2.0 * extent
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if len(candidates(mid)) >= n else (lo, mid)
    spacing = lo
    # Each coordinate moves by up to jitter·spacing, so two points close by at most 2√2 of it.
    if spacing * (1.0 - 2.0 * np.sqrt(2.0) * jitter) < min_spacing:
        raise ValueError(
            f"num_robots = {n} do not fit in the {region.shape} region at t = 0 with bodies "
            f"{min_spacing} m apart (best lattice spacing {spacing:.3f} m); use fewer robots or a bigger region"
        )
    pts = candidates(spacing)
    pts = pts[rng.choice(len(pts), size=n, replace=False)]
    return pts + rng.uniform(-jitter, jitter, size=pts.shape) * spacing


def grid(n: int, spacing: float, center: tuple[float, float]) -> np.ndarray:
    """The paper-literal square grid (n, 2), world frame, ⌈√n⌉ per row."""
    side = int(np.ceil(np.sqrt(n)))
    k = np.arange(n)
    pts = np.stack([k % side, k // side], axis=1).astype(float) * spacing
    return pts - pts.mean(axis=0) + np.asarray(center)


def start_positions(region: Region, start: StartConfig, n: int, to_world, rng: np.random.Generator,
                    min_spacing: float) -> np.ndarray:
    """World-frame start positions (n, 2). ``to_world`` maps region-frame y (n, 2) to x at t = 0."""
    if start.kind == "grid":
        return grid(n, start.grid_spacing, start.grid_center)
    return to_world(hex_packing(region, n, rng, start.margin, start.jitter, min_spacing))
