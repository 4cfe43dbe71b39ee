"""Swarm metrics: one module for the environment's infos, the reproduction, benchmarks and tests.

Per-step values of every swarm come from :func:`step_metrics` (arrays over the K swarms);
:class:`EpisodeRecord` keeps them step by step, each swarm's episode on its own clock, and
:class:`EpisodeMetrics` is one swarm's episode with its summary. Distances in m, times in s,
forces in N.

Names (keys of the dicts returned; per step unless said):
    time                  the swarm's schedule time
    robots                robots in the swarm
    lost                  robots the interface ended as lost, so far this episode
    fraction_inside       robots within ``inside_tolerance`` of the region, over robots + lost
    fraction_strictly_inside  robots with every f_l ≤ 0, over robots + lost
    max_outside_distance  the farthest robot's distance outside the region
    min_pair_distance     smallest centre distance between two robots
    min_pair_distance_over_rs  smallest ‖y_i − y_j‖ / r (physical distance over r·s), at most 1
    robots_inside_walls   robot centres inside a wall (a physics failure: always 0)
    centroid_lag          x_o,1 minus the swarm's mean x1
    robots_before_obstacle  robots not yet past the walls' far side (0 without walls)
    max_force, mean_force  of ‖u_i‖ over the step
    effort                Σ_i ‖u_i‖² dt over the step
    collisions_began, wall_hits_began  robot–robot and robot–wall contacts that began in the step
    fraction_in_formation  robots in formation, over robots + lost: within ``inside_tolerance`` of the
                          region, touching no robot, and no neighbour closer than ``formation_spacing``·r
                          in the region frame (‖y_i − y_j‖, i.e. formation_spacing·r·s apart); the
                          benchmark's time_avg_fraction_in_formation is its time average
    fraction_in_formation_80 … _100  the same at the spacing thresholds SCORE_SPACINGS (0.80 … 1.00 r·s,
                          whatever formation_spacing is); the benchmark's primary score, ``formation_score``,
                          is their time averages' mean (:meth:`EpisodeMetrics.summary`)
  and of a state only (:func:`state_metrics`; the final state's in an episode summary):
    mean_outside_distance, outside_distance_p50/p90/p99  distribution of the outside distance
    spacing_violations    pairs with g_ij > 0
    robots_in_contact, robots_touching_wall  robots in contact now
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

# The formation score's spacing thresholds, in r·s (region frame: r): the score averages the in-formation
# fraction over them, so that no single threshold (the learner's reward has an indicator at one) decides a rank.
SCORE_SPACINGS = (0.80, 0.85, 0.90, 0.95, 1.00)
SCORE_KEYS = tuple(f"fraction_in_formation_{round(100 * c)}" for c in SCORE_SPACINGS)
STEP_KEYS = ("time", "robots", "lost", "fraction_inside", "fraction_strictly_inside", "max_outside_distance",
             "min_pair_distance", "min_pair_distance_over_rs", "robots_inside_walls", "centroid_lag",
             "robots_before_obstacle", "max_force", "mean_force", "effort", "collisions_began", "wall_hits_began",
             "fraction_in_formation", *SCORE_KEYS)
_COL = {k: i for i, k in enumerate(STEP_KEYS)}
GATHERING_S = 2.0  # the score's first phase: the swarm gathers from its scattered start, s of schedule time
PHASES = ("gathering", "manoeuvre", "holding")


def manoeuvre_window(motion) -> tuple[float, float] | None:
    """(t0, t1), s: the span of the schedule over which the region's shape changes (its scalings or rotation
    leave their first value: door_circle's squeeze, 4–14 s; tunnel_ellipse's turn, 2–10 s); None when they
    are held (a translating region).

    Args:
        motion: the scenario's :class:`~swarm_region_env.config.MotionConfig`.
    """
    spans = []
    for schedule in (motion.s1, motion.s2, motion.theta):
        knots = schedule.knots
        moving = [i for i in range(1, len(knots)) if knots[i][1] != knots[i - 1][1]]
        if moving:
            spans.append((knots[moving[0] - 1][0], knots[moving[-1]][0]))
    if not spans:
        return None
    return min(a for a, _ in spans), max(b for _, b in spans)


def phase_masks(times: np.ndarray, window: tuple[float, float] | None) -> dict[str, np.ndarray]:
    """(T,) bool per phase of :data:`PHASES` for steps ending at schedule ``times`` (s): ``gathering``, the
    first :data:`GATHERING_S`; ``manoeuvre``, the rest of ``window`` (:func:`manoeuvre_window`);
    ``holding``, every other step. The three partition the steps."""
    gathering = times <= GATHERING_S
    manoeuvre = np.zeros_like(gathering) if window is None else \
        ~gathering & (times > window[0]) & (times <= window[1])
    return {"gathering": gathering, "manoeuvre": manoeuvre, "holding": ~gathering & ~manoeuvre}


def outside_distances(region, C_inv: np.ndarray, swarm: np.ndarray, y: np.ndarray, f: np.ndarray,
                      nearest=None) -> np.ndarray:
    """Distance (N,) of each robot to the region in the world frame; 0 inside.

    The nearest boundary point is found in the region frame (``nearest``, (P, 2) → (P, 2); by default
    the region's own), then mapped back with the robot's swarm's C⁻¹ (K, 2, 2), which is exact for equal
    scalings s1 = s2 (all the paper's scenarios).
    """
    out = np.zeros(y.shape[0])
    outside = np.any(f > 0.0, axis=1)
    if np.any(outside):
        q = (nearest or region.nearest_boundary_points)(y[outside])
        gap = y[outside] - q
        if len(C_inv) == 1:
            out[outside] = np.linalg.norm(gap @ C_inv[0].T, axis=1)
            return out
        B = C_inv[swarm[outside]]
        world = np.stack([B[:, 0, 0] * gap[:, 0] + B[:, 0, 1] * gap[:, 1],
                          B[:, 1, 0] * gap[:, 0] + B[:, 1, 1] * gap[:, 1]], axis=1)
        out[outside] = np.sqrt(world[:, 0] * world[:, 0] + world[:, 1] * world[:, 1])
    return out


STATE_KEYS = ("mean_outside_distance", "outside_distance_p50", "outside_distance_p90", "outside_distance_p99",
              "spacing_violations", "robots_in_contact", "robots_touching_wall")
# the step metrics that are about the step, not the state it left (forces, contacts that began)
_STEP_ONLY = ("max_force", "mean_force", "effort", "collisions_began", "wall_hits_began")


def state_metrics(snap, k: int) -> dict[str, float]:
    """What the per-step metrics do not say of swarm k's current state (:data:`STATE_KEYS`): the distribution
    of the outside distance, the spacing pairs, the robots in contact now. The rest of a state's metrics are
    the step kernel's (:func:`current_metrics`)."""
    rows = snap.rows_of(k)
    outside = snap.outside[rows]
    in_pair = snap.swarm[snap.spacing_pairs[:, 0]] == k if len(snap.spacing_pairs) else np.zeros(0, dtype=bool)
    out_only = outside[outside > 0]
    p50, p90, p99 = np.percentile(outside, [50, 90, 99]) if outside.size else (0.0, 0.0, 0.0)
    return {
        "mean_outside_distance": float(out_only.mean()) if out_only.size else 0.0,
        "outside_distance_p50": float(p50), "outside_distance_p90": float(p90), "outside_distance_p99": float(p99),
        "spacing_violations": int(np.count_nonzero(in_pair)),
        "robots_in_contact": int(np.count_nonzero(snap.contacts_robot[rows])),
        "robots_touching_wall": int(np.count_nonzero(snap.contacts_wall[rows])),
    }


def current_metrics(row: np.ndarray, snap, k: int) -> dict[str, float]:
    """Swarm k's metrics of a state: its step-metrics ``row`` (len(STEP_KEYS),; the kernel's, of that state)
    without the step-only keys, and :func:`state_metrics`."""
    out = {key: float(v) for key, v in zip(STEP_KEYS, row, strict=True) if key not in _STEP_ONLY}
    out.update(state_metrics(snap, k))
    return out


class EpisodeRecord:
    """Per-step metrics of K swarms, each swarm's episode starting when it is reset."""

    def __init__(self, num_swarms: int) -> None:
        self.num_swarms = num_swarms
        self._rows: list[np.ndarray] = []  # (K, len(STEP_KEYS)) per step
        self._base = 0  # global step number of _rows[0]
        self._start = np.zeros(num_swarms, dtype=np.int64)  # global step where each swarm's episode starts

    def restart(self, swarms: np.ndarray | list[int]) -> None:
        """Start new episodes for these swarms (after their reset)."""
        self._start[np.asarray(swarms, dtype=int)] = self._base + len(self._rows)
        drop = int(self._start.min()) - self._base
        if drop > 0:
            del self._rows[:drop]
            self._base += drop

    def add(self, row: np.ndarray) -> None:
        """Record one step, (K, len(STEP_KEYS)) from :func:`step_metrics`."""
        self._rows.append(row)

    def steps(self, k: int) -> int:
        """Steps recorded in swarm k's current episode."""
        return self._base + len(self._rows) - int(self._start[k])

    def episode(self, k: int, final: dict[str, float] | None = None, dt: float = 0.0,
                convergence_level: float = 0.95, manoeuvre: tuple[float, float] | None = None) -> EpisodeMetrics:
        """Swarm k's current episode so far (``manoeuvre``: the scenario's :func:`manoeuvre_window`)."""
        first = int(self._start[k]) - self._base
        rows = self._rows[first:]
        data = np.stack([r[k] for r in rows]) if rows else np.zeros((0, len(STEP_KEYS)))
        return EpisodeMetrics(data, final, convergence_level, manoeuvre)


@dataclass
class EpisodeMetrics:
    """One swarm's episode: its per-step metrics (T, len(STEP_KEYS)) and the final state's full metrics."""

    data: np.ndarray
    final: dict[str, float] | None = None
    convergence_level: float = 0.95
    manoeuvre: tuple[float, float] | None = None  # :func:`manoeuvre_window` of the scenario, for the phases

    @property
    def times(self) -> list[float]:
        return self.data[:, _COL["time"]].tolist()

    def series(self, key: str) -> np.ndarray:
        """One metric over time, (T,)."""
        return self.data[:, _COL[key]].copy()

    @property
    def collisions(self) -> int:
        return int(self.data[:, _COL["collisions_began"]].sum())

    @property
    def wall_hits(self) -> int:
        return int(self.data[:, _COL["wall_hits_began"]].sum())

    @property
    def effort_integral(self) -> float:
        return float(self.data[:, _COL["effort"]].sum())

    @property
    def peak_force(self) -> float:
        return float(self.data[:, _COL["max_force"]].max(initial=0.0))

    def formation_scores(self) -> dict[str, float]:
        """The primary score and what it is made of: ``formation_score``, the mean over
        :data:`SCORE_SPACINGS` of the time-averaged in-formation fraction; each threshold's time average
        (``time_avg_fraction_in_formation_80`` … ``_100``); and ``formation_score_<phase>`` over the steps
        of each phase of :func:`phase_masks` that has any (a translating region has no manoeuvre)."""
        columns = self.data[:, [_COL[k] for k in SCORE_KEYS]]  # (T, S)
        per_step = columns.mean(axis=1)
        out = {f"time_avg_{k}": float(v) for k, v in zip(SCORE_KEYS, columns.mean(axis=0), strict=True)}
        out["formation_score"] = float(per_step.mean())
        for phase, mask in phase_masks(self.data[:, _COL["time"]], self.manoeuvre).items():
            if mask.any():
                out[f"formation_score_{phase}"] = float(per_step[mask].mean())
        return out

    def time_to_convergence(self) -> float:
        """First time after which ``fraction_inside`` stays ≥ the convergence level (inf if never)."""
        frac = self.series("fraction_inside")
        if frac.size == 0 or frac[-1] < self.convergence_level:
            return float("inf")
        below = np.flatnonzero(frac < self.convergence_level)
        times = self.data[:, _COL["time"]]
        return float(times[0] if below.size == 0 else times[min(below[-1] + 1, len(times) - 1)])

    def summary(self) -> dict[str, Any]:
        """Episode values: final step's metrics (``final_*``), extremes and averages over time, totals.

        No value is NaN: a convergence never reached is ``inf`` with ``converged`` False."""
        if self.data.shape[0] == 0:
            return {}
        last = {k: float(v) for k, v in zip(STEP_KEYS, self.data[-1], strict=True)}
        last.update(self.final or {})
        out: dict[str, Any] = {f"final_{k}": v for k, v in last.items()}
        convergence = self.time_to_convergence()
        frac = self.series("fraction_inside")
        times = self.data[:, _COL["time"]]
        out.update(self.formation_scores())
        out.update(
            duration=float(times[-1]),
            steps=int(self.data.shape[0]),
            time_avg_fraction_in_formation=float(self.series("fraction_in_formation").mean()),
            time_avg_fraction_inside=float(frac.mean()),
            min_fraction_inside=float(frac.min()),
            min_pair_distance=float(self.series("min_pair_distance").min()),
            min_pair_distance_over_rs=float(self.series("min_pair_distance_over_rs").min()),
            collisions=self.collisions,
            wall_contacts=self.wall_hits,
            peak_force=self.peak_force,
            effort_integral=self.effort_integral,
            time_to_convergence=convergence,
            converged=bool(np.isfinite(convergence)),
            lost=int(last["lost"]),
        )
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
