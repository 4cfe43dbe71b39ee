"""Checks of what a caller hands the engine besides actions (those are :mod:`swarm_region_env.actions`'):
seeds, reset options, start positions, swarm counts. Each returns the value as the engine uses it, or raises a
ValueError naming the argument, before anything has changed."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np


def checked_seed(seed, field: str = "seed") -> int | None:
    """``seed`` as an int ≥ 0, or None (Gymnasium's rule for a reset's seed).

    Raises:
        ValueError: naming ``field``, for anything else.
    """
    if seed is None or (isinstance(seed, (int, np.integer)) and seed >= 0):
        return None if seed is None else int(seed)
    raise ValueError(f"{field}: expected a non-negative int or None, got {seed!r}")


def checked_options(options) -> Mapping:
    """A reset's ``options`` as a mapping ({} for None).

    Raises:
        TypeError: for anything but a mapping or None.
    """
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise TypeError(f"options: expected a dict or None, got {type(options).__name__}")
    return options


def checked_swarms(num_swarms) -> int:
    """``num_swarms`` as an int ≥ 1.

    Raises:
        ValueError: naming ``num_swarms``, for anything else.
    """
    if not isinstance(num_swarms, (int, np.integer)) or isinstance(num_swarms, bool) or num_swarms < 1:
        raise ValueError(f"num_swarms: expected an int of at least 1 swarm, got {num_swarms!r}")
    return int(num_swarms)


def checked_positions(positions, n: int, field: str = "options['positions']") -> np.ndarray:
    """Start positions as a finite (n, 2) float array, m.

    Raises:
        ValueError: naming ``field``, for anything else.
    """
    try:
        x = np.asarray(positions, dtype=float)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{field}: expected a finite array of shape ({n}, 2), got {type(positions).__name__} "
                         f"({err})") from None
    if x.shape != (n, 2):
        raise ValueError(f"{field}: expected a finite array of shape ({n}, 2), got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{field}: expected a finite array of shape ({n}, 2), got NaN or inf")
    return x


def checked_starts(seeds, positions, count: int, num_swarms: int, num_robots: int) -> tuple[list, list]:
    """A reset's per-swarm seeds and start positions, ``count`` of each (None where not given), checked
    (:func:`checked_seed`, :func:`checked_positions`); errors name ``seed`` and ``options['positions']`` for
    a single swarm, ``seeds[i]`` and ``positions[i]`` for K = ``num_swarms`` > 1.

    Raises:
        ValueError: a list of the wrong length, or a bad seed or positions.
    """

    def each(name: str, given) -> list:
        if given is not None and len(given) != count:
            raise ValueError(f"{name}: expected one per swarm reset ({count}), got {len(given)}")
        return [None] * count if given is None else list(given)

    one = num_swarms == 1
    seeds = [checked_seed(s, "seed" if one else f"seeds[{i}]") for i, s in enumerate(each("seeds", seeds))]
    positions = [None if p is None else
                 checked_positions(p, num_robots, "options['positions']" if one else f"positions[{i}]")
                 for i, p in enumerate(each("positions", positions))]
    return seeds, positions
