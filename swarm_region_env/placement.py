"""Start placement at t = 0: robots packed strictly inside the region, without overlap, by the seed."""

from __future__ import annotations

import numpy as np

from swarm_region_env.config import StartConfig
from swarm_region_env.packing import hex_packing, scatter
from swarm_region_env.regions import Region


def grid(n: int, spacing: float, center: tuple[float, float]) -> np.ndarray:
    """The paper-literal square grid (n, 2), world frame, ⌈√n⌉ per row."""
    side = int(np.ceil(np.sqrt(n)))
    k = np.arange(n)
    pts = np.stack([k % side, k // side], axis=1).astype(float) * spacing
    return pts - pts.mean(axis=0) + np.asarray(center)


def start_positions(region: Region, start: StartConfig, n: int, to_world, rng: np.random.Generator,
                    spacing: float, min_spacing: float, target: float, clear=None) -> np.ndarray:
    """World-frame start positions (n, 2). ``to_world`` maps region-frame y (n, 2) to x at t = 0.

    ``hex``: every robot strictly inside the region, every pair at least min(d, ``spacing``) apart
    in the region frame, d the widest lattice spacing that fits n, and d ≥ ``target`` for n up to
    the region's capacity at ``target`` (see :func:`packing.hex_packing`); ``min_spacing`` is the
    bodies' diameter in the region frame. ``scatter``: see :func:`packing.scatter`; ``clear(x)``
    tells which world positions are free of walls.
    """
    if start.kind == "grid":
        return grid(n, start.grid_spacing, start.grid_center)
    if start.kind == "scatter":
        allowed = None if clear is None else (lambda y: clear(to_world(y)))
        return to_world(scatter(region, n, rng, start.enlarge, max(spacing, min_spacing), allowed))
    y, _ = hex_packing(region, n, rng, spacing, min_spacing, start.margin, start.jitter, target)
    return to_world(y)
