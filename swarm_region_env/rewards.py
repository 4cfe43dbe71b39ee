"""Region and spacing violations (the same f and g the controller uses) and the reward.

``g_ij = r² − ‖y_i − y_j‖²`` is evaluated in the region frame, so the physical spacing
is r·s. Penalties are per robot; a pair's term counts for both of its robots.
"""

from __future__ import annotations

import numpy as np

from swarm_region_env.config import RewardConfig


def region_penalty(f: np.ndarray, k_region: float) -> np.ndarray:
    """Σ_l k_l max(0, f_l)² per robot; f is (N, M). Returns (N,)."""
    fp = np.maximum(f, 0.0)
    return k_region * np.einsum("nm,nm->n", fp, fp)


def spacing_terms(y: np.ndarray, pairs: np.ndarray, r: float) -> np.ndarray:
    """max(0, g_ij) (P,) for unordered pairs (P, 2) of region-frame positions y (N, 2)."""
    if pairs.size == 0:
        return np.zeros(0)
    d = y[pairs[:, 0]] - y[pairs[:, 1]]
    return np.maximum(r * r - np.einsum("pi,pi->p", d, d), 0.0)


def spacing_penalty(y: np.ndarray, pairs: np.ndarray, r: float, k_spacing: float) -> np.ndarray:
    """Σ_j k_ij max(0, g_ij)² per robot (N,), over the pairs within r in the region frame."""
    g = spacing_terms(y, pairs, r)
    n = y.shape[0]
    if g.size == 0:
        return np.zeros(n)
    w = k_spacing * g**2
    return np.bincount(pairs[:, 0], w, minlength=n) + np.bincount(pairs[:, 1], w, minlength=n)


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
