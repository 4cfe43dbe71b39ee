"""Region and spacing violations (the same f and g the controller uses) and the reward.

``g_ij = r² − ‖y_i − y_j‖²`` is evaluated in the region frame, so the physical spacing
is r·s. Penalties are per robot; a pair's term counts for both of its robots.
"""

from __future__ import annotations

import numpy as np

from swarm_region_env.config import RewardConfig
from swarm_region_env.regions import Region


def region_penalty(f: np.ndarray, k_region: float) -> np.ndarray:
    """Σ_l k_l max(0, f_l)² per robot; f is (N, M). Returns (N,)."""
    fp = np.maximum(f, 0.0)
    return k_region * np.einsum("nm,nm->n", fp, fp)


def spacing_penalty(pairs: np.ndarray, d2: np.ndarray, n: int, r: float, k_spacing: float) -> np.ndarray:
    """Σ_j k_ij max(0, g_ij)² per robot (N,) with g_ij = r² − d2.

    Args:
        pairs: (P, 2) unordered pairs within r in the region frame; d2: (P,) their ‖y_i − y_j‖²;
        n: number of robots.
    """
    if pairs.size == 0:
        return np.zeros(n)
    w = k_spacing * np.maximum(r * r - d2, 0.0) ** 2
    return np.bincount(pairs[:, 0], w, minlength=n) + np.bincount(pairs[:, 1], w, minlength=n)


def region_terms(region: Region, y: np.ndarray, k_region: float) -> tuple[np.ndarray, np.ndarray]:
    """Constraint values f (N, M) at region-frame positions y (N, 2) and Σ_l k_l f_l⁺² (N,)."""
    f = region.values(y)
    return f, region_penalty(f, k_region)


def spacing_terms(candidates: np.ndarray, y: np.ndarray, r: float, k_spacing: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The spacing pairs among ``candidates`` (P, 2) at region-frame positions y (N, 2).

    Returns the pairs (Q, 2) with ‖y_i − y_j‖ < r, their ‖y_i − y_j‖² (Q,) and the penalty
    Σ_j k_ij g_ij⁺² per robot (N,).
    """
    d = y[candidates[:, 0]] - y[candidates[:, 1]]
    d2 = np.einsum("pi,pi->p", d, d)
    close = d2 < r * r
    pairs, d2 = candidates[close], d2[close]
    return pairs, d2, spacing_penalty(pairs, d2, y.shape[0], r, k_spacing)


def reward(
    region: np.ndarray, spacing: np.ndarray, forces: np.ndarray, contacts: np.ndarray, weights: RewardConfig, dt: float
) -> np.ndarray:
    """r_i = −dt (w_region·region_i + w_spacing·spacing_i + w_effort ‖u_i‖² + w_collision·contacts_i), (N,).

    Args:
        region, spacing: per-robot penalties (N,). forces: applied u (N, 2), N.
        contacts: robot–robot plus robot–wall contacts per robot (N,). dt: control period, s.
    """
    effort = np.einsum("ni,ni->n", forces, forces)
    cost = (
        weights.w_region * region
        + weights.w_spacing * spacing
        + weights.w_effort * effort
        + weights.w_collision * contacts
    )
    return -dt * cost
