"""Where the step's hot loops run, chosen once: the numba kernels or the numpy reference.

    backend = make_backend("auto")      # numba when it is installed, else numpy
    pairs, index, distance = backend.sense(x, radius, k, swarm, num_swarms)

:class:`NumpyBackend` is the readable reference (:mod:`neighbors`, :mod:`rewards`,
:mod:`metrics`, :mod:`observations`, :mod:`physics`); :class:`NumbaBackend` runs the compiled
kernels of :mod:`kernels`, which the tests hold to it (same neighbours and ties, values equal
to rounding). Shapes: N robots (rows), K swarms; ``swarm`` (N,) gives each row's swarm.
"""

from __future__ import annotations

import numpy as np

from swarm_region_env import actions as act
from swarm_region_env import kernels, metrics, neighbors, rewards
from swarm_region_env.errors import ConfigError, MissingExtraError
from swarm_region_env.metrics import STEP_KEYS, outside_distances
from swarm_region_env.motion import RegionMotion, RegionStates
from swarm_region_env.observations import build_observations, layout_offsets, observation_size
from swarm_region_env.physics import _track_velocity as physics_track_velocity
from swarm_region_env.physics import _velocity_update as physics_velocity_update
from swarm_region_env.physics import wall_vectors
from swarm_region_env.regions import Region

CHOICES = ("auto", "numba", "numpy")


class NumpyBackend:
    """The numpy reference path."""

    name = "numpy"
    compiled = False

    def sense(self, x: np.ndarray, radius: float, k: int, swarm: np.ndarray, num_swarms: int
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pairs (P, 2) within ``radius`` (≤) in the same swarm; index (N, K), distance (N, K) of the K nearest."""
        return neighbors.sense(x, radius, k, swarm, num_swarms)

    def pairs_within(self, y: np.ndarray, radius: float, swarm: np.ndarray, num_swarms: int) -> np.ndarray:
        """Pairs (P, 2) closer than ``radius`` in the same swarm (the spacing candidates when sensing
        does not hold them all)."""
        return neighbors.pairs_within(y, radius, True, swarm, num_swarms)

    def region_terms(self, region: Region, y: np.ndarray, k_region: float) -> tuple[np.ndarray, np.ndarray]:
        """f (N, M) at region-frame positions y (N, 2) and Σ_l k_l f_l⁺² (N,)."""
        return rewards.region_terms(region, y, k_region)

    def spacing(self, candidates: np.ndarray, y: np.ndarray, r: float, k_spacing: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Spacing pairs (Q, 2) with ‖y_i − y_j‖ < r, their d² (Q,), Σ_j k_ij g_ij⁺² (N,)."""
        return rewards.spacing_terms(candidates, y, r, k_spacing)

    def outside(self, region: Region, C_inv: np.ndarray, swarm: np.ndarray, y: np.ndarray, f: np.ndarray
                ) -> np.ndarray:
        """World-frame distance (N,) of each robot outside the region, m; C_inv (K, 2, 2)."""
        return outside_distances(region, C_inv, swarm, y, f)

    def walls(self, x: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_range: float
              ) -> tuple[np.ndarray, np.ndarray]:
        """Vector (N, 2) to the nearest wall point and its length (N,), m (``max_range`` if none nearer)."""
        return wall_vectors(x, lo, hi, max_range)

    def observations(self, rel: np.ndarray, v: np.ndarray, published: np.ndarray, swarm: np.ndarray,
                     index: np.ndarray, wall_vec: np.ndarray, wall_dist: np.ndarray) -> np.ndarray:
        """The paper observation (N, D) float64; ``published`` (K, 13)."""
        return build_observations(rel, v, published, swarm, index, wall_vec, wall_dist)

    def paper_reward(self, region: np.ndarray, spacing: np.ndarray, forces: np.ndarray, contacts_robot: np.ndarray,
                     contacts_wall: np.ndarray, weights, dt: float) -> np.ndarray:
        """(R,) the paper's reward :func:`rewards.reward` of the penalties, forces (R, 2) and contacts."""
        return rewards.reward(region, spacing, forces, contacts_robot + contacts_wall, weights, dt)

    def account(self, rewards: np.ndarray, paper: np.ndarray, swarm: np.ndarray, slot: np.ndarray,
                returns: np.ndarray, paper_returns: np.ndarray, time_up: np.ndarray, contacts_robot: np.ndarray,
                contacts_wall: np.ndarray, outside: np.ndarray, tolerance: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A step's bookkeeping: rewards and paper rewards (R,) added into the returns (K, P) at
        (swarm, slot), in place; returns truncated (R,) (``time_up`` (K,) of the row's swarm), all
        contacts (R,) and inside (R,) (outside ≤ tolerance)."""
        flat = swarm * returns.shape[1] + slot
        returns.reshape(-1)[flat] += rewards
        paper_returns.reshape(-1)[flat] += paper
        return time_up[swarm], contacts_robot + contacts_wall, outside <= tolerance

    @staticmethod
    def tick(steps: np.ndarray, done: np.ndarray, t0: np.ndarray, dt: float, max_steps: int
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
        """One control period on K swarms' clocks (:class:`~swarm_region_env.clock.Clocks`): returns
        ``steps`` (K,) int64 advanced where not ``done`` (K,) (a new array), the schedule times
        t0 + steps·dt (K,), s, which live swarms reached ``max_steps`` (K,), and whether any did."""
        live = ~done
        steps = steps + live
        ending = (steps >= max_steps) & live
        return steps, t0 + steps * dt, ending, bool(ending.any())

    def region_states(self, motion: RegionMotion, t: np.ndarray) -> RegionStates:
        """The K regions at times t (K,), s."""
        return motion.states(t)

    # actions (R, 2) float64 → (forces saturated to u_max, first non-finite row or −1)
    force_command = staticmethod(act.force_command)
    # out = v + dt/M (u − β v): the semi-implicit velocity step (rows (P, 2); β, dt/M (P, 1))
    velocity_update = staticmethod(physics_velocity_update)
    # the same after a velocity command's P loop u = gain (v_cmd − v), ‖u‖ ≤ u_max
    track_velocity = staticmethod(physics_track_velocity)

    def step_metrics(self, snap, forces, dt, r, tolerance, walls, wall_far_side, new_collisions, new_wall_hits,
                     lost, formation_d2=0.0) -> np.ndarray:
        """One step's metrics of K swarms, (K, len(STEP_KEYS)) (:func:`metrics.step_metrics`)."""
        return metrics.step_metrics(snap, forces, dt, r, tolerance, walls, wall_far_side, new_collisions,
                                    new_wall_hits, lost, formation_d2)


class NumbaBackend(NumpyBackend):
    """The compiled kernels (the ``fast`` extra); the numpy path where a kernel gives way."""

    name = "numba"
    compiled = True

    def sense(self, x, radius, k, swarm, num_swarms):
        found = kernels.sense(x, radius, k, swarm, num_swarms)
        return found if found is not None else super().sense(x, radius, k, swarm, num_swarms)

    def region_terms(self, region, y, k_region):
        return kernels.region_terms(y, region.parameters, k_region)

    def spacing(self, candidates, y, r, k_spacing):
        return kernels.spacing(candidates, y, r, k_spacing)

    def outside(self, region, C_inv, swarm, y, f):
        if region.closed_form is None:
            return super().outside(region, C_inv, swarm, y, f)
        return kernels.outside_distances(y, f, C_inv, swarm, *region.closed_form)

    def walls(self, x, lo, hi, max_range):
        if len(lo) == 0 or len(x) == 0:
            return super().walls(x, lo, hi, max_range)
        return kernels.wall_vectors(x, lo, hi, max_range)

    def observations(self, rel, v, published, swarm, index, wall_vec, wall_dist):
        k = index.shape[1]
        obs = np.empty((index.shape[0], observation_size(k)))
        kernels._observations(rel, v, published, swarm, index, wall_vec, wall_dist, layout_offsets(k), obs)
        return obs

    def paper_reward(self, region, spacing, forces, contacts_robot, contacts_wall, weights, dt):
        return kernels.paper_reward(region, spacing, forces, contacts_robot, contacts_wall, float(weights.w_region),
                                    float(weights.w_spacing), float(weights.w_effort), float(weights.w_collision),
                                    float(dt))

    velocity_update = staticmethod(kernels.semi_implicit_velocity)
    track_velocity = staticmethod(kernels.track_velocity)
    force_command = staticmethod(kernels.force_command)

    def tick(self, steps, done, t0, dt, max_steps):
        return kernels.tick(steps, done, t0, float(dt), int(max_steps))

    def account(self, rewards, paper, swarm, slot, returns, paper_returns, time_up, contacts_robot, contacts_wall,
                outside, tolerance):
        return kernels.account(rewards, paper, swarm, slot, returns, paper_returns, time_up, contacts_robot,
                               contacts_wall, outside, float(tolerance))

    def fused_pass(self, cfg, region, motion, paper_observation=False):
        """``pass(time, world) → (states, kernels.PassArrays, whether the spacing pairs came from the
        sensed ones, the paper observation or an empty array)``: the regions' states and the
        observation pass in one compiled call (:func:`kernels._take`) from the world's body records,
        the scenario's constants (:class:`kernels.PassConstants`) bound once; with ``paper_observation``
        the call also builds the paper interface's observation."""
        closed = region.closed_form
        th, s1, s2 = motion.compiled_schedules
        constants = kernels.PassConstants(
            motion.start, motion.velocity, *th, *s1, *s2, *region.parameters, float(cfg.k_region),
            float(cfg.sensing.radius), int(cfg.sensing.k_neighbors), float(cfg.spacing_radius), float(cfg.k_spacing),
            region.closed_form_kind, 0.0 if closed is None else float(closed[1]), float(cfg.sensing.wall_range),
            layout_offsets(cfg.sensing.k_neighbors) if paper_observation else np.empty(0, np.int64),
            observation_size(cfg.sensing.k_neighbors))
        kernel, from_block = kernels._take, RegionStates.from_block

        def fused(time, world):
            t = np.asarray(time, dtype=float)
            lo, hi = world.wall_boxes
            res = kernel(t, world.native(), world.row_native, world.offsets, world.swarm, lo, hi, constants)
            return from_block(t, res.block), res.arrays, res.in_sensed, res.observation
        return fused

    def region_states(self, motion, t):
        t = np.ascontiguousarray(t, dtype=float)
        return RegionStates.from_block(t, kernels.region_states(t, motion.start, motion.velocity,
                                                                motion.compiled_schedules))

    def step_metrics(self, snap, forces, dt, r, tolerance, walls, wall_far_side, new_collisions, new_wall_hits,
                     lost, formation_d2=0.0):
        out = np.empty((len(snap.region), len(STEP_KEYS)))
        kernels._step_metrics(snap.swarm, snap.outside, snap.f, snap.neighbor_distance, snap.spacing_pairs,
                              snap.spacing_d2, snap.wall_distance, snap.x, snap.region.xo, forces, snap.region.t, dt,
                              r, tolerance, walls, wall_far_side, new_collisions, new_wall_hits, lost,
                              snap.contacts_robot, float(formation_d2), out)
        return out


def make_backend(choice: str = "auto") -> NumpyBackend:
    """The backend for the config's ``kernels`` setting: ``auto`` (numba when installed), ``numba``, ``numpy``.

    Raises:
        ConfigError: an unknown choice. MissingExtraError: ``numba`` asked for but not installed.
    """
    if choice not in CHOICES:
        raise ConfigError(f"kernels: {choice!r} is not one of {CHOICES}")
    if choice == "numba" and not kernels.AVAILABLE:
        raise MissingExtraError('kernels="numba" needs numba: pip install "swarm-region-env[fast]" (or kernels="auto")')
    return NumbaBackend() if kernels.AVAILABLE and choice != "numpy" else NumpyBackend()
