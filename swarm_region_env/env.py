"""The PettingZoo parallel environment: one swarm of the core (:class:`core.SwarmBatch`, K = 1).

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

from swarm_region_env import actions as act
from swarm_region_env.arguments import checked_options
from swarm_region_env.config import SwarmConfig, load_config
from swarm_region_env.core import INFO_KEYS, SwarmBatch
from swarm_region_env.metrics import EpisodeMetrics
from swarm_region_env.motion import PUBLISHED_FIELDS, RegionState, to_world


def _info_dicts(names: list[str], columns: dict[str, np.ndarray], terms: tuple[str, ...]
                ) -> dict[str, dict[str, Any]]:
    """A fresh info dict per agent from the per-robot columns (a dict literal per agent, the cheapest way
    to build them), with ``reward_terms``: its reward's terms by name (``terms``), which sum to the reward."""
    k0, k1, k2, k3, k4, k5, k6 = INFO_KEYS
    c0, c1, c2, c3, c4, c5, c6 = (columns[k].tolist() for k in INFO_KEYS)
    rows = columns["reward_terms"].tolist()
    return {a: {k0: v0, k1: v1, k2: v2, k3: v3, k4: v4, k5: v5, k6: v6,
                "reward_terms": dict(zip(terms, t, strict=True))}
            for a, v0, v1, v2, v3, v4, v5, v6, t in zip(names, c0, c1, c2, c3, c4, c5, c6, rows, strict=True)}


def _filled(method):
    def call(self, *args, **kwargs):
        self._fill()
        return method(self, *args, **kwargs)
    call.__name__, call.__doc__ = method.__name__, method.__doc__
    return call


class LazyInfos(dict):
    """PettingZoo's ``infos``: a real dict, agent → info dict, whose per-agent dicts are built from
    the step's columns when a value is first read (building a hundred small dicts each step is a large share of it,
    and most training loops never read them). Keys, ``len`` and ``in`` need no
    building; every read of a value, every write and every copy builds them all first, after which
    it is an ordinary dict. It pickles as a plain dict."""

    __slots__ = ("_columns", "_names", "_terms")

    def __init__(self, names: list[str], columns: dict[str, np.ndarray], blank: dict | None = None,
                 terms: tuple[str, ...] = ()) -> None:
        dict.__init__(self, dict.fromkeys(names) if blank is None else blank)  # blank: names → None, copied
        self._names, self._columns, self._terms = names, columns, terms

    def _fill(self) -> None:
        if self._columns is not None:
            columns, self._columns = self._columns, None
            dict.update(self, _info_dicts(self._names, columns, self._terms))

    __getitem__ = _filled(dict.__getitem__)
    get = _filled(dict.get)
    values = _filled(dict.values)
    items = _filled(dict.items)
    copy = _filled(dict.copy)
    pop = _filled(dict.pop)
    popitem = _filled(dict.popitem)
    setdefault = _filled(dict.setdefault)
    update = _filled(dict.update)
    __setitem__ = _filled(dict.__setitem__)
    __delitem__ = _filled(dict.__delitem__)
    __eq__ = _filled(dict.__eq__)
    __ne__ = _filled(dict.__ne__)
    __repr__ = _filled(dict.__repr__)
    __or__ = _filled(dict.__or__)
    __ior__ = _filled(dict.__ior__)
    __hash__ = None

    def __iter__(self):
        # defined so that dict(infos) and {**infos} go through keys() and __getitem__ (CPython copies a
        # dict whose type keeps dict's own iterator straight from its storage, unbuilt values included)
        return dict.__iter__(self)

    def __reduce__(self):
        return dict, (dict(self.items()),)


@dataclass
class StepResult:
    """Output of one array step; rows follow ``agents`` (the agents acted on, plus any that joined)."""

    observations: np.ndarray  # (N, D) float64
    rewards: np.ndarray  # (N,)
    terminated: np.ndarray  # (N,) bool: the robot left the swarm (an event, or lost)
    truncated: np.ndarray  # (N,) bool: the episode's time is up
    agents: list[str]
    indices: np.ndarray  # (N,) k of robot_k for each row
    infos: dict[str, np.ndarray] = field(default_factory=dict)  # per-robot terms, each (N,)
    any_terminated: bool = False  # terminated.any()
    any_truncated: bool = False  # truncated.any()


class SwarmRegionEnv(ParallelEnv, EzPickle):
    """A swarm of robots to keep inside a moving, rotating, scaling region (Hou, Cheah, Slotine 2009).

    Args:
        scenario: one of :func:`swarm_region_env.list_scenarios` (default ``"door_circle"``).
        config: a YAML path or dict merged over the scenario.
        render_mode: ``None``, ``"human"`` or ``"rgb_array"``.
        overrides: any config key (``num_robots=300``, ``substeps=2``, ``max_cycles=100``, ...).

    Action: see :class:`~swarm_region_env.config.ActionConfig` (by default a force, Box([−1, 1]²)
    times ``action.u_max``, saturated to ‖u‖ ≤ u_max). Observation and reward: the config's
    ``interface`` (:mod:`swarm_region_env.interfaces`).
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
        self.core = SwarmBatch(self.config, 1)
        cfg = self.config
        self.region = self.core.region
        self.motion = self.core.motion
        self.walls = self.core.walls
        self.interface = self.core.interface
        self.k_neighbors = cfg.sensing.k_neighbors
        self.observation_layout = self.interface.layout
        self.possible_agents = [f"robot_{i}" for i in range(self.core.slots)]
        self._index_of = {a: i for i, a in enumerate(self.possible_agents)}
        self.max_cycles = cfg.num_steps
        obs_space, act_space = self.interface.observation_space, act.space(cfg.action)
        self.observation_spaces = {a: obs_space for a in self.possible_agents}
        self.action_spaces = {a: act_space for a in self.possible_agents}
        self.state_space = self.core.state_space
        self.agents: list[str] = []
        self._row_of: dict[str, int] = {}
        self._renderer = None
        self._drawn_at = -np.inf
        self._blank: tuple[list[str], dict, dict] | None = None  # see _blank_dicts

    # ----- PettingZoo API -------------------------------------------------------------

    def observation_space(self, agent: str) -> gymnasium.spaces.Box:
        return self.observation_spaces[self._known(agent)]

    def action_space(self, agent: str) -> gymnasium.spaces.Box:
        return self.action_spaces[self._known(agent)]

    def _known(self, agent: str) -> str:
        if agent not in self._index_of:
            raise KeyError(f"agent {agent!r} is not one of possible_agents (robot_0 … robot_{len(self._index_of) - 1})")
        return agent

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs = self.reset_arrays(seed=seed, options=options)
        obs32 = obs.astype(np.float32)
        return dict(zip(self.agents, obs32, strict=True)), {a: {} for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        """PettingZoo's parallel step. Actions for agents that have left are ignored (libraries
        such as TorchRL and AgileRL send one for every agent); an unknown name or a live agent
        without an action is an error."""
        if not self.agents:
            if self.core.world is None:
                raise RuntimeError("step before reset(): call reset() or reset_arrays() first")
            raise RuntimeError("step() called with no live agents: the episode is over, call reset()")
        # a dict built from env.agents holds exactly the live agents in their order: nothing to check
        # by name, and its values need no lookup
        in_order = list(actions) == self.agents
        if not in_order and not actions.keys() <= self._index_of.keys():
            unknown = [a for a in actions if a not in self._index_of]
            raise KeyError(f"actions: unknown agents {unknown[:5]}; agents are robot_k in possible_agents")
        if not in_order and not self._row_of.keys() <= actions.keys():
            missing = [a for a in self.agents if a not in actions]
            raise KeyError(f"actions: missing actions for live agents {missing[:5]} ({len(missing)} in all)")
        rows = list(actions.values()) if in_order else [actions[a] for a in self.agents]
        try:  # one conversion of all the rows; step_arrays checks their values
            array = act.check_shape(np.asarray(rows), len(rows))
        except (TypeError, ValueError):
            raise act.agent_action_error(self.agents, rows) from None
        res = self.step_arrays(array)
        obs32 = res.observations.astype(np.float32)
        names = res.agents
        obs = dict(zip(names, obs32, strict=True))
        rew = dict(zip(names, res.rewards.tolist(), strict=True))
        # most steps end no one: one shared False per agent instead of a list of them
        any_term, any_trunc = res.any_terminated, res.any_truncated
        no_one, blank = self._blank_dicts(names)
        term = dict(zip(names, res.terminated.tolist(), strict=True)) if any_term else no_one.copy()
        trunc = dict(zip(names, res.truncated.tolist(), strict=True)) if any_trunc else no_one.copy()
        infos = LazyInfos(names, res.infos, blank, self.core.reward_terms)
        if any_trunc or (any_term and res.terminated.all()):
            summary = self.summary()
            for a in names:
                infos[a]["swarm"] = dict(summary)
        return obs, rew, term, trunc, infos

    def _blank_dicts(self, names: list[str]) -> tuple[dict, dict]:
        """Agent → False and agent → None for these names, made once while the agents stay the same
        (copying a dict is much cheaper than building one from a hundred keys)."""
        if self._blank is None or self._blank[0] != names:
            self._blank = (list(names), dict.fromkeys(names, False), dict.fromkeys(names))
        return self._blank[1], self._blank[2]

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'human'")
            return None
        self._require_reset("render()")
        if self.render_mode == "human" and self.time - self._drawn_at < 1.0 / self.metadata["render_fps"] - 1e-9:
            return None  # shown at simulated time: one frame per 1/render_fps s of the simulation
        if self._renderer is None:
            from swarm_region_env.render import Renderer

            self._renderer = Renderer(self.render_mode, view=self.view, fps=self.metadata["render_fps"])
        self._drawn_at = self.time
        return self._renderer.draw(self.frame())

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def state(self) -> np.ndarray:
        """Global state (S,) float32 for centralised critics, in :mod:`swarm_region_env.global_state`'s layout
        (P = len(possible_agents) slots: positions relative to x_o, velocities, mask, x_o, the 13 region
        values, C, Ċ, t); in :attr:`state_space`."""
        self._require_reset("state()")
        return self.core.global_state()[0]

    # ----- array path -----------------------------------------------------------------

    def reset_arrays(self, seed: int | None = None, options: dict | None = None) -> np.ndarray:
        """Rebuild the world; return observations (N, D) float64 in ``env.agents`` order.

        Args:
            seed: seeds the start placement and any drawn masses, damping and start time; ``None``
                continues the generator of the last seeded reset (Gymnasium's rule).
            options: ``{"positions": (N, 2) array}`` places the robots there (m) instead.
        """
        # other keys are ignored (PettingZoo's api_test sends one)
        positions = checked_options(options).get("positions")
        obs = self.core.reset([seed], None if positions is None else [positions])
        self._sync_agents()
        self._drawn_at = -np.inf
        return obs

    def step_arrays(self, actions: np.ndarray) -> StepResult:
        """Act for one control period; see :class:`StepResult`.

        Args:
            actions: (N, 2) in the action space's units, rows in ``env.agents`` order.

        Raises:
            ValueError: wrong shape, non-numeric or non-finite actions (the state is left untouched).
            NonFiniteStateError: (a FloatingPointError) the simulation produced a non-finite state (names robot
                and step).
        """
        if self.core.world is None:
            raise RuntimeError("step before reset(): call reset() or reset_arrays() first")
        if not self.agents:
            raise RuntimeError("the episode is over (no live agents): call reset()")
        before = self.agents
        res = self.core.step(actions)
        rows_changed = len(res.slot) != len(before) or res.any_left
        names = [self.possible_agents[i] for i in res.slot] if rows_changed else list(before)
        result = StepResult(res.observations, res.rewards, res.terminated, res.truncated, names, res.slot, res.infos,
                            res.any_left, res.any_truncated)
        if res.ended[0]:
            self.agents, self._row_of = [], {}
        elif rows_changed:
            self._sync_agents()
        return result

    def action_to_force(self, actions: np.ndarray) -> np.ndarray:
        """Validate force actions (N, 2) and return the applied forces (N, 2), N, saturated to ‖u‖ ≤ u_max."""
        self._require_reset("action_to_force()")
        command = self.core.command(actions)
        if not isinstance(command, np.ndarray):
            raise ValueError(f"action.kind {self.config.action.kind!r} commands a velocity, not a force")
        return command

    def force_to_action(self, forces: np.ndarray) -> np.ndarray:
        """The actions (N, 2) that command these forces (N, 2), N (force actions only)."""
        return act.force_to_action(np.asarray(forces, dtype=float), self.config.action)

    # ----- published quantities -------------------------------------------------------

    def _require_reset(self, what: str):
        if self.core.snapshot is None:
            raise RuntimeError(f"{what} before reset(): call reset() or reset_arrays() first")
        return self.core.snapshot

    @property
    def view(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max), m: a box holding the region over the whole episode and the walls
        (what the renderer and the figures show)."""
        return self.core.view

    @property
    def world(self):
        """The pymunk world (None before the first reset)."""
        return self.core.world

    @property
    def snapshot(self):
        """The :class:`~swarm_region_env.snapshot.Snapshot` of the current state."""
        return self._require_reset("snapshot")

    @property
    def time(self) -> float:
        """Simulation (schedule) time, s."""
        self._require_reset("env.time")
        return float(self.core.time[0])

    @property
    def region_state(self) -> RegionState:
        """The region's state at the current time (what the scenario publishes)."""
        return self._require_reset("region_state").region.state(0)

    @property
    def agent_indices(self) -> np.ndarray:
        """(N,) index k of ``robot_k`` for each row of the array path."""
        return self._require_reset("agent_indices").slot.copy()

    @property
    def positions(self) -> np.ndarray:
        """(N, 2) world positions, m (for metrics, figures and tests)."""
        return self._require_reset("positions").x.copy()

    @property
    def velocities(self) -> np.ndarray:
        """(N, 2) world velocities, m/s."""
        return self._require_reset("velocities").v.copy()

    @property
    def last_forces(self) -> np.ndarray:
        """(N, 2) forces applied over the last step, N (zeros after reset and for joiners)."""
        self._require_reset("last_forces")
        return self.core.last_forces.copy()

    @property
    def episode_metrics(self) -> EpisodeMetrics:
        """This episode's per-step record and summary (:mod:`swarm_region_env.metrics`)."""
        self._require_reset("episode_metrics")
        return self.core.episode(0)

    def summary(self) -> dict:
        """This episode's summary so far: :meth:`EpisodeMetrics.summary` with returns and collisions per robot."""
        self._require_reset("summary()")
        return self.core.summary(0)

    def episode_returns(self) -> np.ndarray:
        """Sum of rewards of each robot that took part in the episode so far, (P,) by agent index."""
        return self.core.episodes.returns[0].copy()

    def paper_returns(self) -> np.ndarray:
        """The paper's return of each robot so far, (P,) by agent index (equal to the returns with the
        paper interface)."""
        return self.core.episodes.paper_returns[0].copy()

    def current_penalties(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-robot Σ_l k_l f_l⁺² and Σ_j k_ij g_ij⁺² (N,) at the current state."""
        snap = self._require_reset("current_penalties()")
        return snap.region_penalty.copy(), snap.spacing_penalty.copy()

    def metrics(self) -> dict[str, float]:
        """Swarm metrics of the current state (see :mod:`swarm_region_env.metrics`)."""
        self._require_reset("metrics()")
        return self.core.metrics(0)

    def frame(self):
        """What the renderer and the figures draw at the current time (world frame)."""
        from swarm_region_env.render import Frame

        snap = self._require_reset("frame()")
        st = snap.region.state(0)
        close = snap.spacing_pairs[snap.spacing_d2 < (0.9 * self.config.spacing_radius) ** 2]
        return Frame(
            positions=snap.x.copy(),
            inside=snap.outside <= self.config.inside_tolerance,
            radius=self.config.robot.radius,
            boundaries=[to_world(st, c) for c in self.region.boundaries],
            walls=list(self.walls),
            violation_pairs=close,
            time=float(self.core.time[0]),
        )

    # ----- internals ------------------------------------------------------------------

    def _sync_agents(self) -> None:
        self.agents = [self.possible_agents[i] for i in self.core.slot]
        self._row_of = {a: r for r, a in enumerate(self.agents)}


__all__ = ["PUBLISHED_FIELDS", "StepResult", "SwarmRegionEnv"]
