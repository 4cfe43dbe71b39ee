"""The per-robot observation: layout as named slices, and its vectorised assembly.

Layout of one robot's flat vector (K = ``sensing.k_neighbors``), all in SI units, world frame:

    rel_position          2    Δx_i = x_i − x_o, m
    velocity              2    ẋ_i, m/s
    region               13    ẋ_o(2), ẍ_o(2), θ, θ̇, θ̈, s(2), ṡ(2), s̈(2)
    neighbor_rel_position 2K   x_j − x_i of the K nearest within the sensing radius, m (0 if empty)
    neighbor_rel_velocity 2K   ẋ_j − ẋ_i, m/s (0 if empty)
    neighbor_mask         K    1 where the slot holds a robot
    wall_vector           2    from x_i to the nearest wall point, m (0 if none in range)
    wall_distance         1    its length, m (the wall range if none)
"""

from __future__ import annotations

from functools import cache

import numpy as np

from swarm_region_env.motion import PUBLISHED_FIELDS


def layout_from_sizes(sizes: list[tuple[str, tuple[int, ...]]]) -> dict[str, tuple[slice, tuple[int, ...]]]:
    """Consecutive named fields → name → (slice into the flat vector, shape of the field)."""
    layout, start = {}, 0
    for name, shape in sizes:
        n = int(np.prod(shape))
        layout[name] = (slice(start, start + n), shape)
        start += n
    return layout


@cache
def observation_layout(k: int) -> dict[str, tuple[slice, tuple[int, ...]]]:
    """Name → (slice into the flat vector, shape of the field) for K neighbour slots."""
    sizes = [
        ("rel_position", (2,)),
        ("velocity", (2,)),
        ("region", (sum(n for _, n in PUBLISHED_FIELDS),)),
        ("neighbor_rel_position", (k, 2)),
        ("neighbor_rel_velocity", (k, 2)),
        ("neighbor_mask", (k,)),
        ("wall_vector", (2,)),
        ("wall_distance", (1,)),
    ]
    return layout_from_sizes(sizes)


@cache
def observation_size(k: int) -> int:
    return max(s.stop for s, _ in observation_layout(k).values())


def field_starts(layout: dict[str, tuple[slice, tuple[int, ...]]]) -> np.ndarray:
    """The start of each field of a layout, in its order, int64 (for the kernels; read-only)."""
    starts = np.array([sl.start for sl, _ in layout.values()], dtype=np.int64)
    starts.flags.writeable = False
    return starts


@cache
def layout_offsets(k: int) -> np.ndarray:
    """The start of each field in :func:`observation_layout` order, (8,) int64 (for the kernels)."""
    return field_starts(observation_layout(k))


def split(obs: np.ndarray, k: int) -> dict[str, np.ndarray]:
    """Views of a batch of observations (N, D) by field, each (N, *shape)."""
    return {name: obs[:, s].reshape(obs.shape[0], *shape) for name, (s, shape) in observation_layout(k).items()}
