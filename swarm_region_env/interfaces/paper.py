"""The paper's interface: world-frame observations in SI units and the paper's cost as reward.

This is what the analytic controller reads (and nothing more): each robot's Δx_i = x_i − x_o and
ẋ_i, the region's published state, its neighbours' relative positions and velocities, the nearest
wall. Reward per robot and step, with f and g the controller's own functions and Δt the control
period: ``r_i = −Δt (w_region Σ_l k_l f_l⁺² + w_spacing Σ_j k_ij g_ij⁺² + w_effort ‖u_i‖² +
w_collision · contacts_i)``. Layout: :func:`swarm_region_env.observations.observation_layout`.
"""

from __future__ import annotations

import gymnasium
import numpy as np

from swarm_region_env.backend import Backend
from swarm_region_env.config import PaperSettings, SwarmConfig
from swarm_region_env.kernels import PAPER_TERMS
from swarm_region_env.observations import observation_layout, observation_size
from swarm_region_env.rewards import Reward
from swarm_region_env.snapshot import Snapshot

# Fields the optional clip applies to: the only ones without a bound of their own.
UNBOUNDED = ("rel_position", "velocity", "neighbor_rel_velocity")


def region_bounds(cfg: SwarmConfig) -> tuple[np.ndarray, np.ndarray]:
    """Low and high (13,) of the published region values over every time (from the schedules)."""
    m = cfg.motion
    v = np.asarray(m.velocity, dtype=float)
    th, s1, s2 = (sched.build().bounds() for sched in (m.theta, m.s1, m.s2))
    lo = [v[0], v[1], 0.0, 0.0, th[0][0], th[1][0], th[2][0], s1[0][0], s2[0][0], s1[1][0], s2[1][0], s1[2][0],
          s2[2][0]]
    hi = [v[0], v[1], 0.0, 0.0, th[0][1], th[1][1], th[2][1], s1[0][1], s2[0][1], s1[1][1], s2[1][1], s1[2][1],
          s2[2][1]]
    return np.array(lo), np.array(hi)


class PaperInterface:
    """The paper's observation, reward and no lost robots (see the module docstring)."""

    name = "paper"
    Settings = PaperSettings

    def __init__(self, cfg: SwarmConfig, backend: Backend) -> None:
        self.cfg, self.backend = cfg, backend
        self._dt = cfg.control_dt
        k = cfg.sensing.k_neighbors
        self.layout = observation_layout(k)
        self.size = observation_size(k)
        self.clip = cfg.observation_clip
        lo, hi = self.bounds()
        self.observation_space = gymnasium.spaces.Box(lo.astype(np.float32), hi.astype(np.float32), (self.size,),
                                                      np.float32)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Low and high (D,) of each observation component: finite wherever the field has a bound
        (the sensing radius, the wall range, the mask, the schedules), ± the clip or ±inf elsewhere;
        a constant value v gets [v − 1, v + 1]."""
        cfg = self.cfg
        lo, hi = np.full(self.size, -np.inf), np.full(self.size, np.inf)
        if self.clip is not None:
            for name in UNBOUNDED:
                sl = self.layout[name][0]
                lo[sl], hi[sl] = -self.clip, self.clip
        rl, rh = region_bounds(cfg)
        parts = {"region": (rl, rh), "neighbor_rel_position": (-cfg.sensing.radius, cfg.sensing.radius),
                 "neighbor_mask": (0.0, 1.0), "wall_vector": (-cfg.sensing.wall_range, cfg.sensing.wall_range),
                 "wall_distance": (0.0, cfg.sensing.wall_range)}
        for name, (low, high) in parts.items():
            sl = self.layout[name][0]
            lo[sl], hi[sl] = low, high
        # a value that never changes (ẋ_o of a steady path, θ of a region that does not turn) gets
        # [v − 1, v + 1]: normalising wrappers divide by high − low
        fixed = lo == hi
        lo[fixed] -= 1.0
        hi[fixed] += 1.0
        return lo, hi

    def observe(self, snap: Snapshot) -> np.ndarray:
        """(R, D) float64 observations in the layout's order: the compiled pass's read-only array of the
        snapshot where it built one and nothing is clipped (the same array for every call), else a new one."""
        obs = snap.observation
        if obs is None:
            obs = self.backend.observations(snap.rel, snap.v, snap.region.published(), snap.swarm, snap.neighbors,
                                            snap.wall_vector, snap.wall_distance)
        elif self.clip is not None:
            obs = obs.copy()
        if self.clip is not None:
            for name in UNBOUNDED:
                sl = self.layout[name][0]
                np.clip(obs[:, sl], -self.clip, self.clip, out=obs[:, sl])
        return obs

    lost_penalty = 0.0
    can_lose = False  # lost() is always all False: the core skips it
    fused_observation = True  # the Observer's compiled pass writes observe()'s array
    reward_is_paper = True
    shaping = 0.0

    def potential(self, snap: Snapshot) -> np.ndarray:
        """(R,) zeros: the paper's reward has no shaping."""
        return np.zeros(snap.num_rows)

    def reward(self, snap: Snapshot, prev_potential: np.ndarray | None, forces: np.ndarray) -> Reward:
        """The paper's cost (R,) over the last control period, negated, and its four terms."""
        terms = np.empty((snap.num_rows, len(PAPER_TERMS)))
        total = self.backend.paper_reward(snap.region_penalty, snap.spacing_penalty, forces, snap.contacts_robot,
                                          snap.contacts_wall, self.cfg.reward, self._dt, terms)
        return Reward(total, terms, PAPER_TERMS)

    def lost(self, snap: Snapshot) -> np.ndarray:
        """(R,) False: the paper ends no robot."""
        return np.zeros(snap.num_rows, dtype=bool)
