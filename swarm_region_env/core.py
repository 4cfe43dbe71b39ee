"""The engine: K independent swarms of one scenario stepped as one array program.

Every view of the environment is a thin layer over :class:`SwarmBatch`: the PettingZoo parallel
env is the case K = 1, :func:`swarm_region_env.make_vector` the case of many swarms, and the SB3
and TorchRL adapters sit on those. One step, for all swarms at once:

    actions (R, 2) ──check──► command (forces, or velocities a P loop tracks) ──► World.step (pymunk)
    positions, velocities ──► Snapshot (region frame, f, neighbours, spacing, outside, walls)
    Snapshot ──► interface.observe / interface.reward / interface.lost, metrics per swarm

Rows are robots ordered by swarm (each swarm a contiguous block, its robots in slot order: robot_k
is slot k). Each swarm has its own seed, clock (start phase and step count), pending leave and
join events, lost robots and episode record; a swarm whose episode ended waits for
:meth:`SwarmBatch.reset_swarms` (the vector env resets it at once, the single env at ``reset()``).
"""

from __future__ import annotations

from functools import cached_property

import gymnasium
import numpy as np

from swarm_region_env import actions as act
from swarm_region_env.arguments import checked_starts, checked_swarms
from swarm_region_env.backend import make_backend
from swarm_region_env.clock import Clocks
from swarm_region_env.config import SwarmConfig
from swarm_region_env.episodes import Episodes
from swarm_region_env.errors import NonFiniteStateError
from swarm_region_env.global_state import global_state, state_bounds
from swarm_region_env.interfaces import make_interface
from swarm_region_env.metrics import EpisodeMetrics, EpisodeRecord, current_metrics, manoeuvre_window, state_metrics
from swarm_region_env.motion import RegionMotion, flow_velocity, to_world
from swarm_region_env.phases import INFO_KEYS, NO_ARRIVALS, Arrivals, CoreStep, Ends, Paid
from swarm_region_env.physics import Contacts, World
from swarm_region_env.placement import start_positions
from swarm_region_env.rewards import Reward
from swarm_region_env.snapshot import NonFiniteState, Observer, Snapshot

# Room between two swarms' bands in the one pymunk space, m: swarms k and j collide only if k ≡ j (mod 31), so
# a robot that strays into a neighbouring band meets nothing there; sensing is per swarm too.
_SWARM_GAP = 1.0


def scenario_view(cfg: SwarmConfig) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max), m: a box holding the region over the whole episode and the walls."""
    from swarm_region_env.render import view_box

    motion, region = RegionMotion(cfg.motion), cfg.region.build()
    t_end = max(cfg.start_time if isinstance(cfg.start_time, float) else cfg.start_time[1], 0.0) + cfg.duration
    knots = [k[0] for sched in (cfg.motion.theta, cfg.motion.s1, cfg.motion.s2) for k in sched.knots]
    times = np.union1d(np.linspace(0.0, t_end, 81), [t for t in knots if 0 <= t <= t_end])
    states = motion.states(times)
    curves = [to_world(states.state(i), c[::16]) for i in range(len(times)) for c in region.boundaries]
    return view_box(curves, cfg.obstacle.boxes())


class SwarmBatch:
    """K swarms of one scenario (see the module docstring).

    Args:
        config: the validated scenario; every swarm runs it.
        num_swarms: K ≥ 1.
    """

    def __init__(self, config: SwarmConfig, num_swarms: int = 1) -> None:
        cfg = self.config = config
        self.num_swarms = K = checked_swarms(num_swarms)
        self.backend = make_backend(cfg.kernels)
        self.region = cfg.region.build()
        self.motion = RegionMotion(cfg.motion)
        self.walls = cfg.obstacle.boxes()
        self.wall_far_side = max((w[1] for w in self.walls), default=np.inf)
        self.interface = make_interface(cfg, self.backend)
        self.observer = Observer(cfg, self.region, self.motion, self.backend, self.interface.fused_observation)
        self.joins = [e for e in cfg.events if e.kind == "join"]
        self._has_events = bool(cfg.events)
        self.slots = cfg.num_robots + len(self.joins)
        self.max_steps = cfg.num_steps
        self.control_dt = cfg.control_dt  # s; read a few times a step (a property of the config)
        self._formation_d2 = (cfg.formation_spacing * cfg.spacing_radius) ** 2
        self._manoeuvre = manoeuvre_window(cfg.motion)
        self.view = scenario_view(cfg)
        self._state_bounds = state_bounds(cfg, self.slots, self.view)  # (S,) low, high: global_state clips into them
        band = self.view[3] - self.view[2] + _SWARM_GAP
        self.offsets = np.column_stack([np.zeros(K), band * np.arange(K)])
        self.world: World | None = None
        self.snapshot: Snapshot | None = None
        self.slot = np.empty(0, dtype=np.int64)
        self._rngs = [np.random.default_rng() for _ in range(K)]
        self.record = EpisodeRecord(K)
        self.clock = Clocks.stopped(K, self.control_dt, self.max_steps)
        self.episodes = Episodes.empty(K, self.slots)
        self.last_forces = np.zeros((0, 2))
        self._shaping = bool(getattr(self.interface, "shaping", 0.0))
        self.reward_terms: tuple[str, ...] = ()  # the names of infos["reward_terms"]' columns, once stepped
        self._contacts = self._no_contacts(0)
        self._paper = None

    # ----- resets -----------------------------------------------------------------------

    def reset(self, seeds: list[int | None] | None = None, positions: list[np.ndarray | None] | None = None
              ) -> np.ndarray:
        """Rebuild the world with every swarm at the start; observations (R, D) float64.

        Args:
            seeds: one per swarm; ``None`` continues that swarm's generator (Gymnasium's rule).
            positions: per swarm, (N, 2) start positions (m) instead of the packing, or None.
        """
        cfg = self.config
        K = self.num_swarms
        seeds, positions = checked_starts(seeds, positions, K, K, cfg.num_robots)  # before anything changes
        self.world = World(cfg.robot.radius, self.walls, cfg.physics_dt, cfg.physics.iterations,
                           cfg.physics.collision_slop, cfg.physics.spatial_hash, cfg.physics.overlap_correction,
                           self.offsets, self.backend)
        self.slot = np.empty(0, dtype=np.int64)
        for k in range(self.num_swarms):
            self._populate(k, seeds[k], positions[k])
        self.record.restart(np.arange(self.num_swarms))
        self.last_forces = np.zeros((self.world.num_robots, 2))
        self._contacts = self._no_contacts(self.world.num_robots)
        self._observe()
        return self.interface.observe(self.snapshot)

    def reset_swarms(self, swarms: np.ndarray, seeds: list[int | None] | None = None) -> None:
        """Start new episodes for these swarms in place (their robots re-placed, their clocks reset)."""
        swarms = np.asarray(swarms, dtype=int)
        if swarms.ndim != 1 or np.any((swarms < 0) | (swarms >= self.num_swarms)):
            raise ValueError(f"swarms: expected indices of swarms in [0, {self.num_swarms}), got {swarms.tolist()}")
        seeds, _ = checked_starts(seeds, None, len(swarms), self.num_swarms, self.config.num_robots)
        world = self.world
        for i, k in enumerate(swarms):
            rows = np.flatnonzero(world.swarm == k)
            if len(rows) == self.config.num_robots and not self.joins:
                self._populate(int(k), seeds[i], None, rows)
            else:
                world.remove(rows)
                self.slot = np.delete(self.slot, rows)
                self.last_forces = np.delete(self.last_forces, rows, axis=0)
                self._populate(int(k), seeds[i], None)
        self.record.restart(swarms)
        self._contacts = self._no_contacts(world.num_robots)
        self._observe()

    def _draw(self, rng: np.random.Generator, spec: float | tuple[float, float], n: int) -> np.ndarray:
        if isinstance(spec, tuple):
            return rng.uniform(spec[0], spec[1], size=n)
        return np.full(n, float(spec))

    def _clear_of_walls(self, x: np.ndarray) -> np.ndarray:
        """(N,) world positions at least a body radius (and 1 cm) from every wall."""
        if not self.walls:
            return np.ones(len(x), dtype=bool)
        lo, hi = self.world.wall_boxes
        _, dist = self.backend.walls(x, lo, hi, 1.0)
        return dist > self.config.robot.radius + 0.01

    def _populate(self, k: int, seed: int | None, positions: np.ndarray | None, rows: np.ndarray | None = None
                  ) -> None:
        """Place swarm k's robots for a new episode: as new bodies, or moving the bodies at ``rows``."""
        cfg = self.config
        if seed is not None:
            self._rngs[k] = np.random.default_rng(seed)
        rng = self._rngs[k]
        n = cfg.num_robots
        st0 = cfg.start_time
        t0 = rng.uniform(st0[0], st0[1]) if isinstance(st0, tuple) else float(st0)
        state = self.backend.region_states(self.motion, np.array([t0])).state(0)
        masses = self._draw(rng, cfg.robot.mass, n)
        damping = self._draw(rng, cfg.robot.damping, n)
        x0 = start_positions(self.region, cfg.start, n, lambda y: to_world(state, y), rng,
                             spacing=cfg.spacing_radius,
                             min_spacing=2.0 * cfg.robot.radius / float(np.min(state.s)) * 1.02,
                             target=cfg.capacity_spacing * cfg.spacing_radius, clear=self._clear_of_walls)
        if positions is not None:
            x0 = positions  # checked by reset
        join_params = [(self._draw(rng, cfg.robot.mass, 1)[0], self._draw(rng, cfg.robot.damping, 1)[0])
                       for _ in self.joins]
        world = self.world
        if rows is None:
            world.add_swarm(k, x0, masses, damping)
            at = int(np.searchsorted(world.swarm, k))
            self.slot = np.insert(self.slot, at, np.arange(n))
            self.last_forces = np.insert(self.last_forces, at, np.zeros((n, 2)), axis=0)
            rows = np.arange(at, at + n)
        else:
            world.place(rows, x0, masses, damping)
            self.last_forces[rows] = 0.0
        if cfg.start.velocity == "flow":
            world.set_velocities(flow_velocity(state, x0, self.backend.flow_velocity_targets), rows)
        self.episodes.start(k, cfg.events, join_params)
        self.clock = self.clock.started(k, t0)

    # ----- stepping ---------------------------------------------------------------------

    @property
    def time(self) -> np.ndarray:
        """(K,) each swarm's schedule time, s."""
        return self.clock.time

    @property
    def done(self) -> np.ndarray:
        """(K,) bool: the swarm's episode is over (or none has started)."""
        return self.clock.done

    @property
    def steps(self) -> np.ndarray:
        """(K,) control periods since each swarm's episode started."""
        return self.clock.steps

    def name(self, row: int) -> str:
        """A row's label for messages: robot_k, with its swarm when there are several."""
        if self.num_swarms == 1:
            return f"robot_{self.slot[row]}"
        return f"swarm {self.world.swarm[row]} robot_{self.slot[row]}"

    def command(self, actions: np.ndarray):
        """Actions (R, 2), checked and clipped to the action box → what they command (forces or a velocity
        command)."""
        if self.config.action.kind == "force":
            return act.forces(actions, self.config.action, self.world.num_robots, self.name,
                              self.backend.force_command)
        a = act.check(actions, self.world.num_robots, self.name, act.bound(self.config.action))
        return act.to_command(a, self.config.action, self.snapshot, self.backend.flow_velocity_targets)

    def step(self, actions: np.ndarray) -> CoreStep:
        """Act for one control period with actions (R, 2) in row order; see :class:`CoreStep`.

        The step is its phases in order, each a method below that says the state it changes:
        act → integrate → tick → events → observe → reward → account → view.

        Raises:
            ValueError: wrong shape, non-numeric or non-finite actions (the state is left untouched).
            NonFiniteStateError: (a FloatingPointError) the simulation produced a non-finite state (names robot
                and step).
        """
        command = self.command(actions)  # act: nothing changes before the actions are checked
        potential = self.interface.potential(self.snapshot) if self._shaping else None
        contacts = self.world.step(command, self.config.substeps)  # integrate: the world
        self.clock, time, time_up, any_up = self.clock.tick(self.backend)  # tick: the clocks
        arrivals = self._arrive(time)  # events: joins (the world, the slots), due leaves
        contacts, potential = arrivals.spread(contacts, potential)
        self.last_forces, self._contacts = contacts.mean_force, contacts
        snap = self._observe(time)  # observe: the snapshot
        paid = self._pay(snap, potential, contacts, arrivals)  # reward: lost robots counted
        ends = self._account(snap, paid, contacts, time_up, any_up)  # account: returns, record, clocks, finals
        return self._view(snap, paid, ends)  # view: observations; the robots that left removed

    def _arrive(self, time: np.ndarray) -> Arrivals:
        """The events phase: the joins due now placed (changes the world, :attr:`slot` and the episodes'
        pending events), and the leaves due now marked (taken off the pending events)."""
        if not self._has_events:
            return NO_ARRIVALS
        due = ~self.done & (time + 1e-9 >= self.episodes.next_event)  # swarms with a leave or join due now
        if not due.any():
            return NO_ARRIVALS
        acted = None
        if self.joins:
            before = self.world.swarm * self.slots + self.slot
            if self._apply_joins(np.flatnonzero(due)):
                acted = np.isin(self.world.swarm * self.slots + self.slot, before)
        return Arrivals(acted, self._due_leaves(np.flatnonzero(due), self.world.swarm, self.slot))

    def _pay(self, snap: Snapshot, potential: np.ndarray | None, contacts: Contacts, arrivals: Arrivals) -> Paid:
        """The reward phase: the interface's reward and its terms, the paper's cost beside it, the lost robots and
        their penalty, and who leaves (changes the episodes' lost counts)."""
        interface, forces = self.interface, contacts.mean_force
        reward = interface.reward(snap, potential, forces)
        reward = reward if isinstance(reward, Reward) else Reward.unnamed(reward)
        rewards = reward.total
        if interface.reward_is_paper:
            paper = rewards.copy()
        else:
            paper = self.backend.paper_reward(snap.region_penalty, snap.spacing_penalty, forces, snap.contacts_robot,
                                              snap.contacts_wall, self.config.reward, self.control_dt)
        if arrivals.acted is not None:  # a robot that joined in this step did not act in it
            rewards[~arrivals.acted] = 0.0
            paper[~arrivals.acted] = 0.0
            reward.terms[~arrivals.acted] = 0.0
        lost = interface.lost(snap)
        any_lost = interface.can_lose and lost.any()
        leaving = arrivals.leaving if arrivals.leaving is not None else lost
        if any_lost:
            rewards[lost] -= interface.lost_penalty
            if "lost" in reward.names:
                reward.terms[lost, reward.names.index("lost")] -= interface.lost_penalty
            leaving = leaving | lost
            self.episodes.lost += np.bincount(self.world.swarm[lost], minlength=self.num_swarms)
        any_leaving = any_lost or (arrivals.leaving is not None and bool(leaving.any()))
        return Paid(reward, paper, lost, leaving, any_leaving)

    def _account(self, snap: Snapshot, paid: Paid, contacts: Contacts, time_up: np.ndarray, any_up: bool) -> Ends:
        """The account phase: returns, the step's metrics row, which episodes ended (changes the episodes'
        returns and final metrics, the record and the clocks)."""
        cfg, world = self.config, self.world
        truncated, contacts_all, inside = self.backend.account(
            paid.reward.total, paid.paper, world.swarm, self.slot, self.episodes.returns, self.episodes.paper_returns,
            time_up, snap.contacts_robot, snap.contacts_wall, snap.outside, cfg.inside_tolerance)
        self.record.add(self.backend.step_metrics(snap, contacts.mean_force, self.control_dt, cfg.spacing_radius,
                                                  cfg.inside_tolerance, bool(self.walls), self.wall_far_side,
                                                  contacts.new_robot_pairs, contacts.new_wall_hits, self.episodes.lost,
                                                  self._formation_d2))
        if paid.any_leaving:
            truncated &= ~paid.leaving
            stays = np.bincount(world.swarm[~paid.leaving], minlength=self.num_swarms)
            ended = time_up | (~self.done & (stays == 0))
            any_ended = bool(ended.any())
        else:
            ended, any_ended = time_up, any_up
        if any_ended:
            for k in np.flatnonzero(ended):  # the last row has the rest of the final state's metrics
                self.episodes.final[k] = state_metrics(snap, int(k))
            self.clock = self.clock.ended(ended)
        return Ends(truncated, ended, any_ended, bool(any_up and truncated.any()), contacts_all, inside)

    def _view(self, snap: Snapshot, paid: Paid, ends: Ends) -> CoreStep:
        """The view phase: the observations and infos of the step's rows; the robots that left are removed
        (changes the world, :attr:`slot` and the snapshot), and those who stay see the swarm without them."""
        interface = self.interface
        swarm, slot = self.world.swarm.copy(), self.slot.copy()
        obs = interface.observe(snap)
        infos = dict(zip(INFO_KEYS, (snap.region_penalty, snap.spacing_penalty, ends.contacts, snap.contacts_wall,
                                     ends.inside, snap.outside, paid.paper), strict=True))
        infos["reward_terms"] = paid.reward.terms
        self.reward_terms = paid.reward.names
        if paid.any_leaving:
            self._remove(paid.leaving)
            obs = obs.copy()
            obs[~paid.leaving] = interface.observe(self.snapshot)
        return CoreStep(swarm, slot, obs, paid.reward.total, paid.leaving, ends.truncated, paid.lost, ends.ended,
                        infos, paid.any_leaving, ends.any_ended, ends.any_truncated)

    def _non_finite(self, row: int) -> NonFiniteStateError:
        k = int(self.world.swarm[row])
        return NonFiniteStateError(
            f"non-finite state of {self.name(row)} at step {self.steps[k]} (t = {self.time[k]:.4f} s); "
            "lower physics_dt or action.u_max, or start the robots inside the region")

    def _apply_joins(self, swarms: np.ndarray) -> int:
        joined = 0
        for k in swarms:
            for ev in self.episodes.due(int(k), "join", self.time[k]):
                j, mass, beta = self.episodes.next_join(int(k))
                self.world.add(int(k), np.asarray(ev.position), mass, beta)
                at = int(np.searchsorted(self.world.swarm, k, side="right")) - 1
                self.slot = np.insert(self.slot, at, self.config.num_robots + j)
                joined += 1
        return joined

    def _due_leaves(self, swarms: np.ndarray, swarm: np.ndarray, slot: np.ndarray) -> np.ndarray:
        leaving = np.zeros(len(swarm), dtype=bool)
        for k in swarms:
            robots = [e.robot for e in self.episodes.due(int(k), "leave", self.time[k])]
            if robots:
                leaving |= (swarm == k) & np.isin(slot, robots)
        return leaving

    def _remove(self, rows: np.ndarray) -> None:
        keep = ~rows
        self.world.remove(np.flatnonzero(rows))
        self.slot = self.slot[keep]
        self.last_forces = self.last_forces[keep]
        c = self._contacts
        self._contacts = Contacts(c.robot[keep], c.wall[keep], c.new_robot_pairs, c.new_wall_hits, c.mean_force[keep])
        self._observe()

    def _no_contacts(self, n: int) -> Contacts:
        z = np.zeros(n, dtype=np.int64)
        K = self.num_swarms
        return Contacts(z, z.copy(), np.zeros(K, dtype=np.int64), np.zeros(K, dtype=np.int64), np.zeros((n, 2)))

    def _observe(self, time: np.ndarray | None = None) -> Snapshot:
        """Take the snapshot of the current state of the bodies (at ``time``, (K,) s: default :attr:`time`)."""
        c = self._contacts
        try:
            self.snapshot = self.observer.take(self.time if time is None else time, self.world, self.slot, c.robot,
                                               c.wall)
        except NonFiniteState as err:
            raise self._non_finite(err.row) from None
        return self.snapshot

    # ----- what the views read ------------------------------------------------------------

    def episode(self, k: int) -> EpisodeMetrics:
        """Swarm k's episode so far (its final full metrics once it ended)."""
        return self.record.episode(k, self.episodes.final[k], manoeuvre=self._manoeuvre)

    def summary(self, k: int) -> dict:
        """Swarm k's episode summary (:meth:`EpisodeMetrics.summary`) with its returns per robot (own and
        the paper's) and collisions per robot, per robot that took part."""
        out = self.episode(k).summary()
        episodes = self.episodes
        took_part = episodes.took_part(k, self.config.num_robots)
        out["return_per_robot"] = float(episodes.returns[k].sum() / took_part)
        out["paper_return_per_robot"] = float(episodes.paper_returns[k].sum() / took_part)
        out["collisions_per_robot"] = out.get("collisions", 0) / took_part
        out["lost_per_robot"] = out.get("lost", 0) / took_part
        return out

    def paper_observations(self) -> np.ndarray:
        """(R, D) the paper interface's observation of the current state (what the analytic
        controller reads), whatever interface the agents use."""
        if self._paper is None:
            from swarm_region_env.interfaces.paper import PaperInterface

            self._paper = PaperInterface(self.config, self.backend)
        return self._paper.observe(self.snapshot)

    @cached_property
    def state_space(self) -> gymnasium.spaces.Box:
        """Box (S,) float32 holding each swarm's row of :meth:`global_state`."""
        lo, hi = self._state_bounds
        return gymnasium.spaces.Box(lo.astype(np.float32), hi.astype(np.float32), dtype=np.float32)

    def global_state(self) -> np.ndarray:
        """(K, S) float32: each swarm's global state (:mod:`swarm_region_env.global_state`), in :attr:`state_space`."""
        return global_state(self.snapshot, self.slots, self._state_bounds).astype(np.float32)

    def metrics(self, k: int = 0) -> dict[str, float]:
        """Swarm k's metrics of the current state (see :mod:`swarm_region_env.metrics`): the step kernel's of
        this state (no force, no contact begun) and :func:`metrics.state_metrics`."""
        cfg, K = self.config, self.num_swarms
        zeros = np.zeros(K, dtype=np.int64)
        rows = self.backend.step_metrics(self.snapshot, np.zeros((self.world.num_robots, 2)), self.control_dt,
                                         cfg.spacing_radius, cfg.inside_tolerance, bool(self.walls),
                                         self.wall_far_side, zeros, zeros, self.episodes.lost, self._formation_d2)
        return current_metrics(rows[k], self.snapshot, k)
