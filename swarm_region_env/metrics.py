"""Swarm metrics: one module for the environment's infos, the reproduction, benchmarks and tests.

Per-step values come from :func:`step_metrics`; :class:`EpisodeMetrics` accumulates them
into per-episode values. Distances in m, times in s, forces in N.

Names (keys of the dicts returned):
    fraction_inside       robots within ``inside_tolerance`` of the region
    fraction_strictly_inside  robots with every f_l ≤ 0
    max_outside_distance, mean_outside_distance  distance of outside robots to the region
    outside_distance_p50/p90/p99  distribution of the outside distance over all robots
    min_pair_distance     smallest centre distance between two robots
    min_pair_distance_over_rs  smallest ‖y_i − y_j‖ / r (physical distance over r·s)
    spacing_violations    pairs with g_ij > 0
    robots_in_contact, robots_touching_wall  robots in contact now
    collisions_began, wall_hits_began  (per step) robot–robot and robot–wall contacts that began in it
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from swarm_region_env import kernels
from swarm_region_env.motion import inverse2


def outside_distances(region, C: np.ndarray, y: np.ndarray, f: np.ndarray, compiled: bool = False) -> np.ndarray:
    """Distance (N,) of each robot to the region in the world frame; 0 inside.

    The nearest boundary point is found in the region frame, then mapped back with C⁻¹,
    which is exact for equal scalings s1 = s2 (all the paper's scenarios). ``compiled`` runs
    the numba kernel for the circle and the square (same values).
    """
    if compiled and region.closed_form is not None:
        return kernels.outside_distances(y, f, inverse2(C), *region.closed_form)
    out = np.zeros(y.shape[0])
    outside = np.any(f > 0.0, axis=1)
    if np.any(outside):
        q = region.nearest_boundary_points(y[outside])
        out[outside] = np.linalg.norm((y[outside] - q) @ inverse2(C).T, axis=1)
    return out


def step_metrics(
    f: np.ndarray,
    outside: np.ndarray,
    nearest_distance: np.ndarray,
    spacing_d2: np.ndarray,
    r: float,
    tolerance: float,
    robot_contacts: np.ndarray,
    wall_contacts: np.ndarray,
    full: bool = True,
) -> dict[str, float]:
    """Swarm-level metrics of one state.

    Args:
        f: (N, M) region constraint values. outside: (N,) outside distance, m.
        nearest_distance: (N,) distance to the nearest robot (inf if none sensed), m.
        spacing_d2: (P,) ‖y_i − y_j‖² of the pairs within r in the region frame.
        robot_contacts, wall_contacts: (N,) contact counts.
        full: also the distribution of outside distances and the counts (what the per-step
            episode record does not need; the percentiles are the costly part).
    """
    n = max(f.shape[0], 1)
    min_y = float(np.sqrt(spacing_d2.min())) if spacing_d2.size else float("inf")
    metrics = {
        "fraction_inside": np.count_nonzero(outside <= tolerance) / n,
        "fraction_strictly_inside": np.count_nonzero(f.max(axis=1, initial=-np.inf) <= 0.0) / n,
        "max_outside_distance": float(outside.max(initial=0.0)),
        "min_pair_distance": float(nearest_distance.min(initial=np.inf)),
        "min_pair_distance_over_rs": min(min_y / r, 1.0),
    }
    if full:
        out_only = outside[outside > 0]
        p50, p90, p99 = np.percentile(outside, [50, 90, 99]) if outside.size else (0.0, 0.0, 0.0)
        metrics.update(
            mean_outside_distance=float(out_only.mean()) if out_only.size else 0.0,
            outside_distance_p50=float(p50), outside_distance_p90=float(p90), outside_distance_p99=float(p99),
            spacing_violations=int(spacing_d2.size),
            robots_in_contact=int(np.count_nonzero(robot_contacts)),
            robots_touching_wall=int(np.count_nonzero(wall_contacts)),
        )
    return metrics


@dataclass
class EpisodeMetrics:
    """Accumulates per-step values into episode values (see :meth:`summary`)."""

    convergence_level: float = 0.95
    times: list[float] = field(default_factory=list)
    steps: list[dict[str, float]] = field(default_factory=list)
    final: dict[str, float] | None = None  # full metrics of the last state, set at the episode's end
    collisions: int = 0
    wall_hits: int = 0
    effort_integral: float = 0.0
    peak_force: float = 0.0

    def add(self, t: float, metrics: dict[str, float], forces: np.ndarray, dt: float, new_collisions: int,
            new_wall_hits: int, extra: dict[str, float] | None = None) -> None:
        """Record one step: its metrics, the force applied over it (N, 2) and the new contacts."""
        row = dict(metrics)
        if extra:
            row.update(extra)
        norms = np.sqrt(np.einsum("ni,ni->n", forces, forces)) if forces.size else np.zeros(1)
        row["max_force"] = float(norms.max(initial=0.0))
        row["mean_force"] = float(norms.mean()) if norms.size else 0.0
        row["collisions_began"] = new_collisions
        row["wall_hits_began"] = new_wall_hits
        self.times.append(float(t))
        self.steps.append(row)
        self.collisions += new_collisions
        self.wall_hits += new_wall_hits
        self.effort_integral += float(np.sum(norms**2) * dt)
        self.peak_force = max(self.peak_force, row["max_force"])

    def series(self, key: str) -> np.ndarray:
        """One metric over time, (T,)."""
        return np.array([row.get(key, np.nan) for row in self.steps])

    def time_to_convergence(self) -> float:
        """First time after which ``fraction_inside`` stays ≥ the convergence level (nan if never)."""
        frac = self.series("fraction_inside")
        if frac.size == 0 or frac[-1] < self.convergence_level:
            return float("nan")
        below = np.flatnonzero(frac < self.convergence_level)
        return self.times[0] if below.size == 0 else self.times[min(below[-1] + 1, len(self.times) - 1)]

    def summary(self) -> dict[str, Any]:
        """Episode values: final step's metrics (``final_*``), extremes over time, totals."""
        if not self.steps:
            return {}
        last = {**self.steps[-1], **(self.final or {})}
        out: dict[str, Any] = {f"final_{k}": v for k, v in last.items()}
        out.update(
            {
                "duration": self.times[-1],
                "min_fraction_inside": float(np.min(self.series("fraction_inside"))),
                "min_pair_distance": float(np.min(self.series("min_pair_distance"))),
                "min_pair_distance_over_rs": float(np.min(self.series("min_pair_distance_over_rs"))),
                "collisions": self.collisions,
                "wall_contacts": self.wall_hits,
                "peak_force": self.peak_force,
                "effort_integral": self.effort_integral,
                "time_to_convergence": self.time_to_convergence(),
            }
        )
        for key in ("centroid_lag", "last_clear_time"):
            if key in last:
                out[f"final_{key}"] = last[key]
        return out


def lyapunov(
    s: np.ndarray,
    theta_hat: np.ndarray,
    mass: np.ndarray,
    damping: np.ndarray,
    region_penalty: np.ndarray,
    spacing_penalty: np.ndarray,
    alpha: float,
    gamma: float,
    k_p: float,
    L: np.ndarray,
) -> float:
    """V of eq. 19, with the true M_i, β_i (evaluation only).

    V = Σ ½ M_i ‖s_i‖² + Σ ½ Δθ_iᵀ L⁻¹ Δθ_i + (α k_p / 2) Σ_i Σ_l k_l f_l⁺² + (γ k_p / 4) Σ_i Σ_j k_ij g_ij⁺²,
    where ``region_penalty`` (N,) is Σ_l k_l f_l⁺² and ``spacing_penalty`` (N,) is Σ_j k_ij g_ij⁺²
    per robot (so the double sum over ordered pairs is their total).
    """
    d_theta = theta_hat - np.stack([mass, damping], axis=1)
    kinetic = 0.5 * np.sum(mass * np.einsum("ni,ni->n", s, s))
    adaptation = 0.5 * np.sum(d_theta**2 / np.asarray(L))
    potential = 0.5 * alpha * k_p * region_penalty.sum() + 0.25 * gamma * k_p * spacing_penalty.sum()
    return float(kinetic + adaptation + potential)


def lyapunov_rate(s: np.ndarray, delta_eps: np.ndarray, damping: np.ndarray, K_s: float, k_p: float) -> float:
    """dV/dt of eq. 20: −Σ s_iᵀ (K_s + β_i) s_i − k_p Σ ‖Δε_i‖²."""
    return float(-np.sum((K_s + damping) * np.einsum("ni,ni->n", s, s)) - k_p * np.sum(delta_eps**2))
