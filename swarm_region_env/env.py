"""The PettingZoo parallel environment over a vectorised array path.

The array path (:meth:`SwarmRegionEnv.reset_arrays`, :meth:`SwarmRegionEnv.step_arrays`)
takes actions as an (N, 2) array in the order of ``env.agents`` and returns observations
(N, D) float64, rewards, terminations and truncations as arrays. The PettingZoo ``reset``
and ``step`` are a thin dict layer over it (observations cast to the float32 Box).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import gymnasium
import numpy as np
from gymnasium.utils import EzPickle
from pettingzoo import ParallelEnv

from swarm_region_env import kernels, neighbors
from swarm_region_env.config import SwarmConfig, load_config
from swarm_region_env.metrics import EpisodeMetrics, outside_distances, step_metrics
from swarm_region_env.motion import PUBLISHED_FIELDS, RegionMotion, RegionState, flow_velocity, to_world
from swarm_region_env.observations import build_observations, observation_layout, observation_size
from swarm_region_env.physics import World
from swarm_region_env.placement import start_positions
from swarm_region_env.rewards import region_terms, reward, spacing_terms

INFO_KEYS = ("region_violation", "spacing_violation", "contacts", "wall_contacts", "inside", "outside_distance")


def _info_dicts(names: list[str], columns: dict[str, np.ndarray]) -> dict[str, dict[str, Any]]:
    """A fresh info dict per agent from the per-robot columns (a dict literal: 3× faster than zip)."""
    k0, k1, k2, k3, k4, k5 = INFO_KEYS
    c0, c1, c2, c3, c4, c5 = (columns[k].tolist() for k in INFO_KEYS)
    return {a: {k0: v0, k1: v1, k2: v2, k3: v3, k4: v4, k5: v5}
            for a, v0, v1, v2, v3, v4, v5 in zip(names, c0, c1, c2, c3, c4, c5, strict=True)}


@dataclass
class StepResult:
    """Output of one array step; rows follow ``agents`` (the agents acted on, plus any that joined)."""

    observations: np.ndarray  # (N, D) float64
    rewards: np.ndarray  # (N,)
    terminated: np.ndarray  # (N,) bool: the robot left the swarm
    truncated: np.ndarray  # (N,) bool: the episode's time is up
    agents: list[str]
    indices: np.ndarray  # (N,) k of robot_k for each row
    infos: dict[str, np.ndarray] = field(default_factory=dict)  # per-robot terms, each (N,)


class SwarmRegionEnv(ParallelEnv, EzPickle):
    """A swarm of robots to keep inside a moving, rotating, scaling region (Hou, Cheah, Slotine 2009).

    Args:
        scenario: one of :func:`swarm_region_env.list_scenarios` (default ``"door_circle"``).
        config: a YAML path or dict merged over the scenario.
        render_mode: ``None``, ``"human"`` or ``"rgb_array"``.
        overrides: any config key (``num_robots=300``, ``substeps=2``, ``max_cycles=100``, ...).

    Action: a force per robot. With ``action_mode="normalized"`` (default) the space is
    Box([-1, 1]²) scaled by ``u_max``; with ``"newtons"`` it is Box([-u_max, u_max]²) in N.
    Either way the applied force is saturated to ‖u‖ ≤ u_max.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "name": "swarm_region_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": 30,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        scenario: str | None = "door_circle",
        config: str | Path | dict[str, Any] | SwarmConfig | None = None,
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        EzPickle.__init__(self, scenario, config, render_mode, **overrides)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: {render_mode!r} is not one of {self.metadata['render_modes']} or None")
        self.config: SwarmConfig = load_config(scenario, config, **overrides)
        self.render_mode = render_mode
        cfg = self.config
        self.region = cfg.region.build()
        self.motion = RegionMotion(cfg.motion)
        self.walls = cfg.obstacle.boxes()
        self._wall_far_side = max((w[1] for w in self.walls), default=np.inf)
        self.k_neighbors = cfg.sensing.k_neighbors
        self._compiled = kernels.use_kernels(cfg.kernels)
        self.observation_layout = observation_layout(self.k_neighbors)
        self._joins = [e for e in cfg.events if e.kind == "join"]
        self.possible_agents = [f"robot_{i}" for i in range(cfg.num_robots + len(self._joins))]
        self._index_of = {a: i for i, a in enumerate(self.possible_agents)}
        self.max_cycles = cfg.num_steps
        self._obs_space = gymnasium.spaces.Box(-np.inf, np.inf, (observation_size(self.k_neighbors),), np.float32)
        bound = 1.0 if cfg.action_mode == "normalized" else cfg.u_max
        self._obs_spaces = {a: self._obs_space for a in self.possible_agents}
        self._act_spaces = {a: gymnasium.spaces.Box(-bound, bound, (2,), np.float32) for a in self.possible_agents}
        n_state = 5 * len(self.possible_agents) + 2 + sum(n for _, n in PUBLISHED_FIELDS) + 4 + 4 + 1
        self.state_space = gymnasium.spaces.Box(-np.inf, np.inf, (n_state,), np.float32)
        self.observation_spaces = self._obs_spaces
        self.action_spaces = self._act_spaces
        self.agents: list[str] = []
        self._rng = np.random.default_rng()
        self._renderer = None
        self._view: tuple[float, float, float, float] | None = None
        self._fresh: tuple[np.ndarray, np.ndarray] | None = None
        self.world: World | None = None

    # ----- PettingZoo API -------------------------------------------------------------

    def observation_space(self, agent: str) -> gymnasium.spaces.Box:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> gymnasium.spaces.Box:
        return self._act_spaces[agent]

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs = self.reset_arrays(seed=seed, options=options)
        obs32 = obs.astype(np.float32)
        return dict(zip(self.agents, obs32, strict=True)), {a: {} for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if not self.agents:
            raise RuntimeError("step() called with no live agents: the episode is over, call reset()")
        unknown = [a for a in actions if a not in self._index_of or a not in self._row_of]
        if unknown:
            raise KeyError(f"actions: unknown or finished agents {unknown[:5]}; live agents are robot_k in env.agents")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise KeyError(f"actions: missing actions for live agents {missing[:5]} ({len(missing)} in all)")
        try:
            array = np.asarray([actions[a] for a in self.agents], dtype=float)
        except (TypeError, ValueError) as err:
            raise ValueError(f"actions: each action must be a numeric array of shape (2,): {err}") from None
        res = self.step_arrays(array)
        obs32 = res.observations.astype(np.float32)
        names = res.agents
        obs = dict(zip(names, obs32, strict=True))
        rew = dict(zip(names, res.rewards.tolist(), strict=True))
        term = dict(zip(names, res.terminated.tolist(), strict=True))
        trunc = dict(zip(names, res.truncated.tolist(), strict=True))
        infos = _info_dicts(names, res.infos)
        if res.truncated.any() or res.terminated.all():
            summary = self.episode_metrics.summary()
            for a in names:
                infos[a]["swarm"] = dict(summary)
        return obs, rew, term, trunc, infos

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        if self.world is None:
            raise RuntimeError("render() before reset()")
        if self._renderer is None:
            from swarm_region_env.render import Renderer

            self._renderer = Renderer(self.render_mode, view=self.view, fps=self.metadata["render_fps"])
        return self._renderer.draw(self.frame())

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def state(self) -> np.ndarray:
        """Global state (float32) for centralised critics, P = len(possible_agents):
        positions (P, 2) and velocities (P, 2) in the world frame (zeros for absent robots),
        the active mask (P,), x_o (2), the 13 published region values, C = R S (4) and Ċ (4)
        row-major, and t (1)."""
        if self.world is None:
            raise RuntimeError("state() before reset()")
        p = len(self.possible_agents)
        pos = np.zeros((p, 2))
        vel = np.zeros((p, 2))
        active = np.zeros(p)
        pos[self._agent_index], vel[self._agent_index] = self._x, self._v
        active[self._agent_index] = 1.0
        C, C_dot, _ = self._region_state.frame()
        parts = [pos.ravel(), vel.ravel(), active, self._region_state.xo, self._region_state.published(),
                 C.ravel(), C_dot.ravel(), [self._t]]
        return np.concatenate(parts).astype(np.float32)

    # ----- array path -----------------------------------------------------------------

    def reset_arrays(self, seed: int | None = None, options: dict | None = None) -> np.ndarray:
        """Rebuild the world; return observations (N, D) float64 in ``env.agents`` order.

        Args:
            seed: seeds the start placement and any drawn masses and damping; ``None``
                continues the generator of the last seeded reset (Gymnasium's rule).
            options: ``{"positions": (N, 2) array}`` places the robots there (m) instead.
        """
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        cfg = self.config
        n = cfg.num_robots
        self._t = 0.0
        self._step_count = 0
        self._region_state = self.motion(0.0)
        masses = self._draw(cfg.robot.mass, n)
        damping = self._draw(cfg.robot.damping, n)
        s0 = self._region_state.s
        x0 = start_positions(
            self.region, cfg.start, n, lambda y: to_world(self._region_state, y), self._rng,
            spacing=cfg.spacing_radius, min_spacing=2.0 * cfg.robot.radius / float(np.min(s0)) * 1.02,
            target=cfg.capacity_spacing * cfg.spacing_radius,
        )
        if options and options.get("positions") is not None:
            x0 = np.asarray(options["positions"], dtype=float)
            if x0.shape != (n, 2) or not np.all(np.isfinite(x0)):
                raise ValueError(f"options['positions']: expected a finite array of shape ({n}, 2), got {x0.shape}")
        self._join_params = [
            (self._draw(cfg.robot.mass, 1)[0], self._draw(cfg.robot.damping, 1)[0]) for _ in self._joins
        ]
        self.world = World(
            x0, masses, damping, cfg.robot.radius, self.walls, cfg.physics_dt,
            cfg.physics.iterations, cfg.physics.collision_slop, cfg.physics.spatial_hash,
            cfg.physics.overlap_correction,
        )
        if cfg.start.velocity == "flow":
            self.world.set_velocities(flow_velocity(self._region_state, x0))
        self._agent_index = np.arange(n)
        self._sync_agents()
        self._pending = sorted(cfg.events, key=lambda e: e.time)
        self._joined = 0
        self._last_force = np.zeros((n, 2))
        self.episode_metrics = EpisodeMetrics()
        self._returns = np.zeros(len(self.possible_agents))
        self._contacts_robot = np.zeros(n, dtype=np.int64)
        self._contacts_wall = np.zeros(n, dtype=np.int64)
        self._observe()
        return self._obs

    def step_arrays(self, actions: np.ndarray) -> StepResult:
        """Apply forces for one control period; see :class:`StepResult`.

        Args:
            actions: (N, 2) in the action space's units, rows in ``env.agents`` order.

        Raises:
            ValueError: wrong shape, non-numeric or non-finite actions (the state is left untouched).
            FloatingPointError: the simulation produced a non-finite state (names robot and step).
        """
        if self.world is None:
            raise RuntimeError("step before reset(): call reset() or reset_arrays() first")
        if not self.agents:
            raise RuntimeError("the episode is over (no live agents): call reset()")
        forces = self.action_to_force(actions)
        cfg = self.config
        contacts = self.world.step(forces, cfg.substeps)
        self._step_count += 1
        self._t = self._step_count * cfg.control_dt
        self._contacts_robot, self._contacts_wall = contacts.robot, contacts.wall
        self._read_checked()
        acted = len(self.agents)
        joined = self._apply_joins()
        self._last_force = np.vstack([forces, np.zeros((joined, 2))])
        self._observe()
        rewards = reward(self._region_pen, self._spacing_pen, self._last_force,
                         self._contacts_robot + self._contacts_wall, cfg.reward, cfg.control_dt)
        rewards[acted:] = 0.0
        self._returns[self._agent_index] += rewards
        n = len(self.agents)
        left = [e.robot for e in self._due("leave")] if self._pending else []
        leaving = np.isin(self._agent_index, left) if left else np.zeros(n, dtype=bool)
        truncated = np.full(n, self._step_count >= self.max_cycles) & ~leaving
        self.episode_metrics.add(self._t, self._metrics(full=False), self._last_force, cfg.control_dt,
                                 contacts.new_robot_pairs, contacts.new_wall_hits)
        if truncated.any() or leaving.all():
            self.episode_metrics.final = self.metrics()
        result = StepResult(self._obs, rewards, leaving, truncated, list(self.agents), self._agent_index.copy(),
                            self._infos())
        if leaving.any():
            self._remove(leaving)
            # Those who stay see the swarm without the robots that left, from this step on.
            result.observations = result.observations.copy()
            result.observations[~leaving] = self._obs
        if truncated.any():
            self.agents, self._row_of = [], {}
        return result

    def action_to_force(self, actions: np.ndarray) -> np.ndarray:
        """Validate actions (N, 2) and return the applied forces (N, 2), N, saturated to ‖u‖ ≤ u_max."""
        a = np.asarray(actions)
        n = len(self.agents)
        if a.dtype.kind not in "fiu":
            raise ValueError(f"actions: expected a numeric array of shape ({n}, 2), got dtype {a.dtype}")
        if a.shape != (n, 2):
            raise ValueError(f"actions: expected shape ({n}, 2) (one 2-D force per live agent), got {a.shape}")
        a = a.astype(float)
        if not np.all(np.isfinite(a)):
            bad = self.agents[int(np.flatnonzero(~np.all(np.isfinite(a), axis=1))[0])]
            raise ValueError(f"actions: non-finite value (NaN or inf) for {bad}; actions must be finite")
        u_max = self.config.u_max
        u = a * u_max if self.config.action_mode == "normalized" else a
        norm = np.hypot(u[:, 0], u[:, 1])
        over = norm > u_max
        if np.any(over):
            u[over] *= (u_max / norm[over])[:, None]
        return u

    # ----- published quantities -------------------------------------------------------

    @property
    def view(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max), m: a box holding the region over the whole episode and the walls
        (what the renderer and the figures show)."""
        if self._view is None:
            from swarm_region_env.render import view_box

            cfg = self.config
            times = np.union1d(np.linspace(0.0, cfg.duration, 81), [k[0] for sched in (
                cfg.motion.theta, cfg.motion.s1, cfg.motion.s2) for k in sched.knots if 0 <= k[0] <= cfg.duration])
            curves = [to_world(self.motion(t), c[::16]) for t in times for c in self.region.boundaries]
            self._view = view_box(curves, self.walls)
        return self._view

    @property
    def time(self) -> float:
        """Simulation time, s."""
        return self._t

    @property
    def region_state(self) -> RegionState:
        """The region's state at the current time (what the scenario publishes)."""
        return self._region_state

    @property
    def agent_indices(self) -> np.ndarray:
        """(N,) index k of ``robot_k`` for each row of the array path."""
        return self._agent_index.copy()

    @property
    def positions(self) -> np.ndarray:
        """(N, 2) world positions, m (for metrics, figures and tests)."""
        return self._x.copy()

    @property
    def velocities(self) -> np.ndarray:
        """(N, 2) world velocities, m/s."""
        return self._v.copy()

    @property
    def last_forces(self) -> np.ndarray:
        """(N, 2) forces applied over the last step, N (zeros after reset and for joiners)."""
        return self._last_force.copy()

    def episode_returns(self) -> np.ndarray:
        """Sum of rewards of each robot that took part in the episode so far, (P,) by agent index."""
        return self._returns.copy()

    def current_penalties(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-robot Σ_l k_l f_l⁺² and Σ_j k_ij g_ij⁺² (N,) at the current state."""
        return self._region_pen.copy(), self._spacing_pen.copy()

    def metrics(self, distribution: bool = True) -> dict[str, float]:
        """Swarm metrics of the current state (see :mod:`swarm_region_env.metrics`)."""
        return self._metrics(full=distribution)

    def _metrics(self, full: bool) -> dict[str, float]:
        """Swarm metrics; ``full=False`` is the cheap subset recorded every step for the episode."""
        cfg = self.config
        x = self._x
        m = step_metrics(self._f, self._outside, self._nearest, self._spacing_d2, cfg.spacing_radius,
                         cfg.inside_tolerance, self._contacts_robot, self._contacts_wall, full)
        m["time"] = self._t
        m["robots_inside_walls"] = int(np.count_nonzero(self._wall_dist <= 0.0)) if self.walls else 0
        m["centroid_lag"] = float(self._region_state.xo[0] - x[:, 0].mean()) if len(x) else 0.0
        if self.walls:
            m["robots_before_obstacle"] = int(np.count_nonzero(x[:, 0] < self._wall_far_side))
        return m

    def frame(self):
        """What the renderer and the figures draw at the current time (world frame)."""
        from swarm_region_env.render import Frame

        st = self._region_state
        return Frame(
            positions=self._x.copy(),
            inside=self._outside <= self.config.inside_tolerance,
            radius=self.config.robot.radius,
            boundaries=[to_world(st, c) for c in self.region.boundaries],
            walls=list(self.walls),
            violation_pairs=self._visible_violations(),
            time=self._t,
        )

    # ----- internals ------------------------------------------------------------------

    def _visible_violations(self, fraction: float = 0.9) -> np.ndarray:
        """Pairs closer than ``fraction`` · r in the region frame: at packing capacity nearly every
        neighbour pair has a tiny g_ij > 0, so drawing them all would hide the real violations."""
        return self._spacing_pairs[self._spacing_d2 < (fraction * self.config.spacing_radius) ** 2]

    def _draw(self, spec: float | tuple[float, float], n: int) -> np.ndarray:
        if isinstance(spec, tuple):
            return self._rng.uniform(spec[0], spec[1], size=n)
        return np.full(n, float(spec))

    def _sync_agents(self) -> None:
        self.agents = [self.possible_agents[i] for i in self._agent_index]
        self._row_of = {a: r for r, a in enumerate(self.agents)}

    def _read_checked(self) -> None:
        """Read the bodies once per step; raise if the state is no longer finite."""
        x, v = self.world.read()
        self._fresh = (x, v)
        if np.isfinite(x).all() and np.isfinite(v).all():
            return
        bad = ~(np.all(np.isfinite(x), axis=1) & np.all(np.isfinite(v), axis=1))
        if np.any(bad):
            robot = self.agents[int(np.flatnonzero(bad)[0])]
            raise FloatingPointError(
                f"non-finite state of {robot} at step {self._step_count} (t = {self._t:.4f} s); "
                "lower physics_dt or u_max, or start the robots inside the region"
            )

    def _observe(self) -> None:
        cfg = self.config
        self._region_state = st = self.motion(self._t)
        # the step's checked read, unless bodies joined or left since
        fresh, self._fresh = self._fresh, None
        x, v = fresh if fresh is not None else self.world.read()
        self._x, self._v = x, v
        C, _, _ = st.frame()
        rel = x - st.xo
        self._y = y = rel @ C.T
        self._f, self._region_pen = region_terms(self.region, y, cfg.k_region, self._compiled)
        sensed, idx, dist = neighbors.sense(x, cfg.sensing.radius, self.k_neighbors, self._compiled)
        # ‖y_i − y_j‖ < r implies ‖x_i − x_j‖ < r·max(s): the sensed pairs then hold every spacing pair.
        candidates = sensed if cfg.spacing_radius * float(np.max(st.s)) < cfg.sensing.radius else \
            neighbors.pairs_within(y, cfg.spacing_radius)
        self._spacing_pairs, self._spacing_d2, self._spacing_pen = spacing_terms(
            candidates, y, cfg.spacing_radius, cfg.k_spacing, self._compiled)
        self._outside = outside_distances(self.region, C, y, self._f, self._compiled)
        self._nearest = dist[:, 0]
        wall_vec, wall_dist = self.world.wall_vectors(x, cfg.sensing.wall_range, self._compiled)
        self._wall_dist = wall_dist
        self._obs = build_observations(rel, v, st.published(), idx, wall_vec, wall_dist, self._compiled)

    def _infos(self) -> dict[str, np.ndarray]:
        """Per-robot info columns, keys :data:`INFO_KEYS`, each (N,)."""
        return dict(zip(INFO_KEYS, (
            self._region_pen,
            self._spacing_pen,
            self._contacts_robot + self._contacts_wall,
            self._contacts_wall,
            self._outside <= self.config.inside_tolerance,
            self._outside,
        ), strict=True))

    def _due(self, kind: str) -> list:
        due = [e for e in self._pending if e.kind == kind and e.time <= self._t + 1e-9]
        self._pending = [e for e in self._pending if e not in due]
        return due

    def _apply_joins(self) -> int:
        joined = 0
        for ev in self._due("join"):
            mass, beta = self._join_params[self._joined]
            self.world.add(np.asarray(ev.position), mass, beta)
            self._agent_index = np.append(self._agent_index, self.config.num_robots + self._joined)
            self._joined += 1
            joined += 1
        if joined:
            self._fresh = None
            self._sync_agents()
            self._contacts_robot = np.append(self._contacts_robot, np.zeros(joined, dtype=np.int64))
            self._contacts_wall = np.append(self._contacts_wall, np.zeros(joined, dtype=np.int64))
        return joined

    def _remove(self, leaving: np.ndarray) -> None:
        keep = ~leaving
        self.world.remove(np.flatnonzero(leaving))
        self._agent_index = self._agent_index[keep]
        self._sync_agents()
        self._last_force = self._last_force[keep]
        self._contacts_robot, self._contacts_wall = self._contacts_robot[keep], self._contacts_wall[keep]
        self._observe()
