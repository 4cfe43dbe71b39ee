"""The learner's interface: region-frame observations of order one and a bounded reward.

The paper's interface asks a policy to compute y = C (x − x_o) from θ and s itself and pays it
a cost quartic in the distance outside; a new policy starts ten orders of magnitude below the
controller. This interface keeps the task and changes what a learner sees and is paid:

Observation (per robot, each field clipped to ±``clip`` and scaled to be of order one;
L is the region's half extent in its own frame, r the spacing radius, v the velocity scale):

    position             2    y_i / L, the robot in region coordinates (|·| ≤ 1 inside a circle)
    velocity             2    ẏ_i / v = C (ẋ_i − flow) / v, its velocity relative to the region's flow
    outside              1    distance outside the region / (r·s̄), 0 inside
    phase                5    s1, s2, ṡ1, ṡ2, θ̇ of the region (is it shrinking, turning?)
    neighbor_position   2K    (y_j − y_i) / r of the K nearest (|·| < 1: closer than the spacing)
    neighbor_velocity   2K    (ẏ_j − ẏ_i) / v
    neighbor_mask        K    1 where the slot holds a robot
    wall_vector          2    R · (nearest wall point − x_i) / wall range, in the region's axes
    wall_distance        1    its length / wall range, 1 if none in range
    speed                1    with ``observe_speed``: r / (10 v_max dt), the control periods (in tens) a robot
                              needs to cross one spacing at full speed; smaller at larger N, where v_max grows

Reward per robot and step, every term in [0, 1] and the total in [−Σ w, 0] (−4 by default); each weighted
term is in the infos (``reward_terms``: region, outside, spacing, collision, effort, formation, shaping, lost). The two
indicator terms are the two halves of the benchmark's formation score (beyond the tolerance; a
neighbour too close), with equal weights; sat(z) = z / (1 + z); d the distance outside (m); g_ij = r² − ‖y_i − y_j‖²:

    r_i = −( w_region sat(d / d0) + w_outside [d > tolerance] + w_spacing sat(Σ_j (g_ij⁺/r²)² / g0)
             + w_collision [robot in contact] + w_effort ‖u_i‖² / u_max²
             + w_formation [a neighbour closer than formation_spacing · r·s] )
          + shaping (γ Φ(s') − Φ(s)),   Φ = −sat(d / d0)   (potential-based: it changes no optimal policy)

With ``reward.neighbor_share`` β > 0 a robot is paid (1 − β) r_i + β mean_j r_j over its sensed neighbours
(the K slots it observes; term by term): its crowding costs its neighbours as much as itself, and a learner
paid r_i alone counts only its own half of that cost.

A robot more than ``lost_distance`` outside is lost: it is terminated (it leaves the swarm, as a
PettingZoo agent that is done) and paid −``lost_penalty`` once. The default penalty is the
per-step bound over (1 − γ), γ = ``reward.gamma``: the most a robot could lose by staying, for a
learner that discounts by γ or less, so being lost never pays it (``swarm-region train`` refuses a
training discount above γ with the default penalty).
The paper's cost is computed beside it and reported in infos and in every evaluation.
"""

from __future__ import annotations

from functools import cache

import gymnasium
import numpy as np

from swarm_region_env.backend import Backend
from swarm_region_env.config import LearnerConfig, SwarmConfig
from swarm_region_env.kernels import LEARNER_TERMS, LearnerRewardConstants
from swarm_region_env.observations import field_starts, layout_from_sizes
from swarm_region_env.rewards import Reward
from swarm_region_env.snapshot import Snapshot

_NO_POTENTIAL = np.empty(0)  # no shaping this step


@cache
def learner_layout(k: int, speed: bool = False) -> dict[str, tuple[slice, tuple[int, ...]]]:
    """Name → (slice into the flat vector, shape of the field) for K neighbour slots (and the ``speed``
    field last, with ``observe_speed``)."""
    sizes = [("position", (2,)), ("velocity", (2,)), ("outside", (1,)), ("phase", (5,)),
             ("neighbor_position", (k, 2)), ("neighbor_velocity", (k, 2)), ("neighbor_mask", (k,)),
             ("wall_vector", (2,)), ("wall_distance", (1,))] + ([("speed", (1,))] if speed else [])
    return layout_from_sizes(sizes)


def step_bound(w) -> float:
    """The most one step's reward can take from a robot: the sum of the weights (each term is in [0, 1])."""
    return w.w_region + w.w_outside + w.w_spacing + w.w_collision + w.w_effort + w.w_formation


def lost_penalty_bound(w, gamma: float) -> float:
    """The penalty that makes being lost never pay a learner discounting by ``gamma``: staying costs at
    most :func:`step_bound` per step, Σ_t γᵗ · bound = bound / (1 − γ) in all."""
    return step_bound(w) / (1.0 - gamma)


class LearnerInterface:
    """Region-frame observations, bounded reward, lost robots ended (see the module docstring)."""

    name = "learner"
    Settings = LearnerConfig
    can_lose = True
    fused_observation = False
    reward_is_paper = False

    def __init__(self, cfg: SwarmConfig, backend: Backend) -> None:
        self.cfg, self.backend = cfg, backend
        self.settings: LearnerConfig = cfg.interface
        self.shaping = self.settings.reward.shaping
        k = cfg.sensing.k_neighbors
        self.layout = learner_layout(k, self.settings.observe_speed)
        # r / (10 v_max dt): the control periods, in tens, to cross one spacing at full speed (observe_speed)
        self.speed = cfg.spacing_radius / (10.0 * cfg.action.v_max * cfg.control_dt)
        self.size = max(sl.stop for sl, _ in self.layout.values())
        region = cfg.region.build()
        self.extent = float(np.abs(np.concatenate(region.boundaries)).max())
        lo, hi = self.bounds()
        self.observation_space = gymnasium.spaces.Box(lo.astype(np.float32), hi.astype(np.float32), (self.size,),
                                                      np.float32)
        self._bounds = self.observation_space_bounds
        self._offsets = field_starts(self.layout)
        # what Σ_j k g_ij⁺² and ‖u‖² are divided by for their terms: Σ_j (g_ij⁺ / r²)² and ‖u‖² / u_max²
        self._spacing_unit = max(cfg.k_spacing, 1e-12) * cfg.spacing_radius**2 * cfg.spacing_radius**2
        self._effort_unit = cfg.action.u_max**2
        self._formation_d2 = (cfg.formation_spacing * cfg.spacing_radius) ** 2
        w = self.settings.reward
        self._constants = LearnerRewardConstants(
            float(cfg.inside_tolerance), float(w.region_scale), float(self._spacing_unit), float(w.spacing_scale),
            float(self._effort_unit), float(w.w_region), float(w.w_outside), float(w.w_spacing),
            float(w.w_collision), float(w.w_effort), float(w.shaping), float(w.gamma), float(self._formation_d2),
            float(w.w_formation), w.formation == "out_of_formation",
            (np.asarray(w.formation_spacings or (), dtype=float) * cfg.spacing_radius) ** 2)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Low and high (D,): ±clip, [0, clip] for the outside distance, [0, 1] for mask and wall distance."""
        c = self.settings.clip
        lo, hi = np.full(self.size, -c), np.full(self.size, c)
        for name, (low, high) in {"outside": (0.0, c), "neighbor_mask": (0.0, 1.0), "wall_vector": (-1.0, 1.0),
                                  "wall_distance": (0.0, 1.0), "speed": (0.0, c)}.items():
            if name not in self.layout:
                continue
            sl = self.layout[name][0]
            lo[sl], hi[sl] = low, high
        return lo, hi

    def observe(self, snap: Snapshot) -> np.ndarray:
        """(R, D) float64 observations in :func:`learner_layout` order, clipped into the space (one kernel pass)."""
        cfg, st = self.cfg, snap.region
        th = st.theta[snap.swarm]
        lo, hi = self._bounds
        return self.backend.learner_observations(
            (snap.y, snap.v, snap.rel, st.xo_dot, st.C, st.C_dot, st.s, st.s_dot, st.theta_dot, snap.swarm,
             snap.outside, snap.neighbors, snap.wall_vector, snap.wall_distance, np.cos(th), np.sin(th)),
            (float(self.extent), float(self.settings.velocity_scale), float(cfg.spacing_radius),
             float(cfg.sensing.wall_range), float(self.speed), self._offsets, lo, hi))

    @property
    def observation_space_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.observation_space.low.astype(float), self.observation_space.high.astype(float)

    def potential(self, snap: Snapshot) -> np.ndarray:
        """Φ (R,) = −sat(d / d0) of the shaping term (the backend's kernel, the reward's own region term)."""
        return self.backend.region_potential(snap.outside, float(self.settings.reward.region_scale))

    def reward(self, snap: Snapshot, prev_potential: np.ndarray | None, forces: np.ndarray) -> Reward:
        """The bounded reward (R,) of the last control period and its terms (see the module docstring; one kernel
        pass); ``prev_potential`` (R,) is Φ of each row before the step (None: no shaping this step)."""
        prev = prev_potential if (self._constants.shaping and prev_potential is not None) else _NO_POTENTIAL
        total, terms = self.backend.learner_reward(snap, prev, forces, self._constants)
        return Reward(total, terms, LEARNER_TERMS).shared(snap.neighbors, self.settings.reward.neighbor_share)

    def lost(self, snap: Snapshot) -> np.ndarray:
        """(R,) robots more than ``lost_distance`` outside the region."""
        return snap.outside > self.settings.lost_distance

    @property
    def lost_penalty(self) -> float:
        """What a lost robot is paid once, negated: the config's, or the per-step bound / (1 − reward.gamma)."""
        s = self.settings
        if s.lost_penalty is not None:
            return s.lost_penalty
        return lost_penalty_bound(s.reward, s.reward.gamma)

    @property
    def reward_range(self) -> tuple[float, float]:
        """The bounds of one step's reward (without the lost penalty)."""
        w = self.settings.reward
        low = -step_bound(w) - w.shaping * (1 + w.gamma)
        return low, w.shaping * (1 + w.gamma)
