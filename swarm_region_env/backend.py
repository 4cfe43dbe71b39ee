"""The step's hot loops, behind one object the engine calls: the compiled numba kernels.

    backend = make_backend()           # the package's kernels ("numba")
    pairs, index, distance = backend.sense(x, radius, k, swarm, num_swarms)

:class:`Backend` is the one implementation the package runs (:mod:`kernels`); where a kernel gives
way it takes the general path: scipy's cKDTree (:mod:`neighbors`) for a swarm too sparse for the
grid, the polyline nearest point (:func:`metrics.outside_distances`) for a region without a
closed form. ``tests/oracles.py`` holds the numpy references the tests compare every kernel with,
as a backend registered under ``kernels: numpy``. Shapes: N robots (rows), K swarms; ``swarm``
(N,) gives each row's swarm.
"""

from __future__ import annotations

import functools

import numpy as np

from swarm_region_env import kernels, neighbors
from swarm_region_env.metrics import SCORE_SPACINGS, STEP_KEYS, outside_distances
from swarm_region_env.motion import RegionMotion, RegionStates
from swarm_region_env.observations import layout_offsets, observation_size
from swarm_region_env.regions import Region
from swarm_region_env.registry import BACKENDS, backend_class


class Backend:
    """The compiled kernels, and the general path where one gives way (see the module docstring)."""

    name = "numba"

    def sense(self, x: np.ndarray, radius: float, k: int, swarm: np.ndarray, num_swarms: int
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pairs (P, 2) within ``radius`` (≤) in the same swarm; index (N, K), distance (N, K) of the K nearest."""
        found = kernels.sense(x, radius, k, swarm, num_swarms)
        return found if found is not None else neighbors.sense(x, radius, k, swarm, num_swarms)

    def pairs_within(self, y: np.ndarray, radius: float, swarm: np.ndarray, num_swarms: int) -> np.ndarray:
        """Pairs (P, 2) closer than ``radius`` in the same swarm (the spacing candidates when sensing
        does not hold them all)."""
        return neighbors.pairs_within(y, radius, True, swarm, num_swarms)

    def region_terms(self, region: Region, y: np.ndarray, k_region: float) -> tuple[np.ndarray, np.ndarray]:
        """f (N, M) at region-frame positions y (N, 2) and Σ_l k_l f_l⁺² (N,)."""
        return kernels.region_terms(y, region.parameters, k_region)

    def spacing(self, candidates: np.ndarray, y: np.ndarray, r: float, k_spacing: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Spacing pairs (Q, 2) with ‖y_i − y_j‖ < r, their d² (Q,), Σ_j k_ij g_ij⁺² (N,)."""
        return kernels.spacing(candidates, y, r, k_spacing)

    def outside(self, region: Region, C_inv: np.ndarray, swarm: np.ndarray, y: np.ndarray, f: np.ndarray
                ) -> np.ndarray:
        """World-frame distance (N,) of each robot outside the region, m; C_inv (K, 2, 2)."""
        if region.closed_form is None:
            return outside_distances(region, C_inv, swarm, y, f)
        return kernels.outside_distances(y, f, C_inv, swarm, *region.closed_form)

    def walls(self, x: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_range: float
              ) -> tuple[np.ndarray, np.ndarray]:
        """Vector (N, 2) to the nearest wall point and its length (N,), m (``max_range`` if none nearer)."""
        return kernels.wall_vectors(x, lo, hi, max_range)

    def observations(self, rel: np.ndarray, v: np.ndarray, published: np.ndarray, swarm: np.ndarray,
                     index: np.ndarray, wall_vec: np.ndarray, wall_dist: np.ndarray) -> np.ndarray:
        """The paper observation (N, D) float64; ``published`` (K, 13)."""
        k = index.shape[1]
        return kernels.observations(rel, v, published, swarm, index, (wall_vec, wall_dist), layout_offsets(k),
                                    observation_size(k))

    def paper_reward(self, region: np.ndarray, spacing: np.ndarray, forces: np.ndarray, contacts_robot: np.ndarray,
                     contacts_wall: np.ndarray, weights, dt: float, terms: np.ndarray | None = None) -> np.ndarray:
        """(R,) r = −dt (w_region·region + w_spacing·spacing + w_effort ‖u‖² + w_collision·contacts) of the
        penalties (R,), forces (R, 2) and contacts (R,); with ``terms`` (R, 4), each product's share is written
        there (:data:`kernels.PAPER_TERMS` order)."""
        c = kernels.PaperRewardConstants(float(weights.w_region), float(weights.w_spacing), float(weights.w_effort),
                                         float(weights.w_collision), float(dt))
        return kernels.paper_reward(region, spacing, forces, contacts_robot, contacts_wall, c,
                                    _NO_TERMS if terms is None else terms)

    def learner_reward(self, snap, prev_potential: np.ndarray, forces: np.ndarray,
                       constants: kernels.LearnerRewardConstants) -> tuple[np.ndarray, np.ndarray]:
        """The learner's reward (R,) and its terms (R, 8) (:data:`kernels.LEARNER_TERMS`) of a snapshot, the
        forces (R, 2) of the period, Φ before it (``prev_potential`` (R,), or empty for no shaping)."""
        terms = np.empty((snap.num_rows, len(kernels.LEARNER_TERMS)))
        total = kernels.learner_reward(snap.outside, snap.spacing_penalty, forces,
                                       (snap.contacts_robot, snap.contacts_wall), prev_potential,
                                       (snap.spacing_pairs, snap.spacing_d2), constants, terms)
        return total, terms

    # the learner's observation (R, D) of the step's arrays and the scenario's constants (kernels.LEARNER_ARRAYS,
    # kernels.LEARNER_CONSTANTS)
    learner_observations = staticmethod(kernels.learner_observations)
    # out = v + dt/M (u − β v): the semi-implicit velocity step (rows (P, 2); β, dt/M (P, 1))
    velocity_update = staticmethod(kernels.semi_implicit_velocity)
    # the same after a velocity command's P loop u = gain (v_cmd − v), ‖u‖ ≤ u_max
    track_velocity = staticmethod(kernels.track_velocity)
    # actions (R, 2) float64 → (forces saturated to u_max, first non-finite row or −1)
    force_command = staticmethod(kernels.force_command)
    # (R, 2) flow-relative velocity commands: ẋ_o − C⁻¹Ċ (x − x_o) + Rᵀ a (actions.to_command)
    flow_velocity_targets = staticmethod(kernels.flow_velocity_targets)
    # Φ (R,) = −sat(d / d0) of outside distances (R,) and the region scale: the learner's shaping potential
    region_potential = staticmethod(kernels.region_potential)
    # (B,) the row of each body id through the world's sorted ids (−1: not a robot, e.g. the static body)
    rows_of = staticmethod(kernels.rows_of)
    # one physics step's arbiters (pymunk's records, (4A,) int64) into the env step's contact counts, in place
    count_contacts = staticmethod(kernels.count_contacts)

    def tick(self, steps: np.ndarray, done: np.ndarray, t0: np.ndarray, dt: float, max_steps: int
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
        """One control period on K swarms' clocks (:class:`~swarm_region_env.clock.Clocks`): returns
        ``steps`` (K,) int64 advanced where not ``done`` (K,) (a new array), the schedule times
        t0 + steps·dt (K,), s, which live swarms reached ``max_steps`` (K,), and whether any did."""
        return kernels.tick(steps, done, t0, float(dt), int(max_steps))

    def account(self, rewards: np.ndarray, paper: np.ndarray, swarm: np.ndarray, slot: np.ndarray,
                returns: np.ndarray, paper_returns: np.ndarray, time_up: np.ndarray, contacts_robot: np.ndarray,
                contacts_wall: np.ndarray, outside: np.ndarray, tolerance: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A step's bookkeeping: rewards and paper rewards (R,) added into the returns (K, P) at
        (swarm, slot), in place; returns truncated (R,) (``time_up`` (K,) of the row's swarm), all
        contacts (R,) and inside (R,) (outside ≤ tolerance)."""
        rows = (rewards, paper, swarm, slot, contacts_robot, contacts_wall, outside)  # kernels.ACCOUNT_ROWS
        return kernels.account(rows, returns, paper_returns, time_up, float(tolerance))

    @staticmethod
    def pass_constants(cfg, region: Region, motion: RegionMotion, paper_observation: bool = False
                       ) -> kernels.PassConstants:
        """The scenario's constants of the fused pass (:class:`kernels.PassConstants`); with
        ``paper_observation`` the pass also builds the paper interface's observation."""
        closed = region.closed_form
        theta, s1, s2 = motion.compiled_schedules
        a, b, p, factor = region.parameters
        k = cfg.sensing.k_neighbors
        return kernels.PassConstants(
            start=motion.start, velocity=motion.velocity, theta=theta, s1=s1, s2=s2, a=a, b=b, p=p, factor=factor,
            k_region=float(cfg.k_region), radius=float(cfg.sensing.radius), k=int(k),
            spacing_r=float(cfg.spacing_radius), k_spacing=float(cfg.k_spacing), outside_kind=region.closed_form_kind,
            outside_size=0.0 if closed is None else float(closed[1]), wall_range=float(cfg.sensing.wall_range),
            obs_offsets=layout_offsets(k) if paper_observation else np.empty(0, np.int64),
            obs_size=observation_size(k))

    def fused_pass(self, cfg, region: Region, motion: RegionMotion, paper_observation: bool = False):
        """``pass(time, world) → (states, kernels.PassArrays, whether the spacing pairs came from the
        sensed ones, the paper observation or an empty array)``: the regions' states and the
        observation pass in one compiled call (:func:`kernels.take_pass`) from the world's body records,
        with :meth:`pass_constants` bound once."""
        constants = self.pass_constants(cfg, region, motion, paper_observation)
        kernel, from_block = kernels.take_pass, RegionStates.from_block

        def fused(time, world):
            t = np.asarray(time, dtype=float)
            lo, hi = world.wall_boxes
            res = kernel(t, world.native(), world.row_native, world.offsets, world.swarm, lo, hi, constants)
            return from_block(t, res.block), res.arrays, res.in_sensed, res.observation
        return fused

    def region_states(self, motion: RegionMotion, t: np.ndarray) -> RegionStates:
        """The K regions at times t (K,), s."""
        return motion.states(t)

    def step_metrics(self, snap, forces, dt, r, tolerance, walls, wall_far_side, new_collisions, new_wall_hits,
                     lost, formation_d2=0.0) -> np.ndarray:
        """One step's metrics of K swarms, (K, len(STEP_KEYS)) in :data:`metrics.STEP_KEYS` order."""
        out = np.empty((len(snap.region), len(STEP_KEYS)))
        arrays = (snap.swarm, snap.outside, snap.f, snap.neighbor_distance, snap.spacing_pairs, snap.spacing_d2,
                  snap.wall_distance, snap.x, snap.region.xo, forces, snap.region.t, new_collisions, new_wall_hits,
                  lost, snap.contacts_robot)  # kernels.METRIC_ARRAYS
        constants = (float(dt), float(r), float(tolerance), bool(walls), float(wall_far_side), float(formation_d2),
                     _score_d2(r))  # kernels.METRIC_CONSTANTS
        kernels.step_metrics(arrays, constants, out)
        return out


_NO_TERMS = np.empty((0, 4))  # the paper reward without its terms (writable: numba types a read-only array apart)


@functools.lru_cache(maxsize=8)
def _score_d2(r: float) -> np.ndarray:
    """(S,) the squared region-frame spacings of the score's thresholds for spacing radius ``r`` (m)."""
    out = (np.asarray(SCORE_SPACINGS) * r) ** 2
    out.flags.writeable = False
    return out


BACKENDS["numba"] = Backend


def register_backend(name: str, cls: type[Backend]) -> None:
    """Make ``kernels: <name>`` run the step on ``cls`` (a :class:`Backend` subclass; the tests register
    their numpy references as ``numpy``)."""
    BACKENDS[name] = cls


def make_backend(choice: str = "numba") -> Backend:
    """A backend of :func:`backend_class` (``kernels``).

    Raises:
        ConfigError: a name that is not registered.
    """
    return backend_class(choice)()
