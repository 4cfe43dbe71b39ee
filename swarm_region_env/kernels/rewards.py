"""Rewards (the paper's cost, the learner's bounded reward) and the step's bookkeeping (clocks, returns)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from swarm_region_env.kernels._jit import jit
from swarm_region_env.kernels.metrics import closest_pair_d2, crowded, placed

PAPER_TERMS = ("region", "spacing", "effort", "collision")
LEARNER_TERMS = ("region", "outside", "spacing", "collision", "effort", "formation", "shaping", "lost")


class PaperRewardConstants(NamedTuple):
    """The paper reward's weights (the scenario's ``reward`` section) and the control period ``dt`` (s)."""

    w_region: float
    w_spacing: float
    w_effort: float
    w_collision: float
    dt: float


@jit
def paper_reward(region, spacing, forces, contacts_robot, contacts_wall, c, terms):
    """The paper's reward (tests/oracles.py's ``reward``) row by row, the same operations in the same order;
    ``c`` the :class:`PaperRewardConstants`; with ``terms`` (R, 4) (or (0, 4) for none) each row's signed
    shares of it: region, spacing, effort, collision (PAPER_TERMS)."""
    n = region.shape[0]
    out = np.empty(n)
    named = terms.shape[0] == n
    w_region, w_spacing, w_effort, w_collision, dt = c.w_region, c.w_spacing, c.w_effort, c.w_collision, c.dt
    for i in range(n):
        effort = forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]
        contacts = contacts_robot[i] + contacts_wall[i]
        cost = w_region * region[i] + w_spacing * spacing[i] + w_effort * effort + w_collision * contacts
        out[i] = -dt * cost
        if named:
            terms[i, 0] = -dt * (w_region * region[i])
            terms[i, 1] = -dt * (w_spacing * spacing[i])
            terms[i, 2] = -dt * (w_effort * effort)
            terms[i, 3] = -dt * (w_collision * contacts)
    return out


@jit
def tick(steps, done, t0, dt, max_steps):
    """:meth:`backend.Backend.tick` in one pass (t0 + steps·dt as numpy computes it)."""
    K = steps.shape[0]
    new_steps, time, ending = np.empty(K, np.int64), np.empty(K), np.empty(K, np.bool_)
    any_ending = False
    for k in range(K):
        live = not done[k]
        new_steps[k] = steps[k] + 1 if live else steps[k]
        time[k] = t0[k] + float(new_steps[k]) * dt
        ending[k] = live and new_steps[k] >= max_steps
        any_ending |= ending[k]
    return new_steps, time, ending, any_ending


# What account reads of the step's rows, by name: one plain tuple read by compile-time index (the constants
# generated here from the names and held to them in tests/test_layout.py), as step_metrics reads its arrays.
ACCOUNT_ROWS = ("rewards", "paper", "swarm", "slot", "contacts_robot", "contacts_wall", "outside")
W_REWARDS, W_PAPER, W_SWARM, W_SLOT, W_ROBOT, W_WALL, W_OUTSIDE = range(len(ACCOUNT_ROWS))


@jit
def account(rows, returns, paper_returns, time_up, tolerance):
    """:meth:`backend.Backend.account` in one pass; ``rows`` the step's (R,) arrays in :data:`ACCOUNT_ROWS`
    order."""
    rewards, paper, swarm, slot = rows[W_REWARDS], rows[W_PAPER], rows[W_SWARM], rows[W_SLOT]
    contacts_robot, contacts_wall, outside = rows[W_ROBOT], rows[W_WALL], rows[W_OUTSIDE]
    n = rewards.shape[0]
    truncated, inside = np.empty(n, np.bool_), np.empty(n, np.bool_)
    contacts = np.empty(n, np.int64)
    for i in range(n):
        k, j = swarm[i], slot[i]
        returns[k, j] += rewards[i]
        paper_returns[k, j] += paper[i]
        truncated[i] = time_up[k]
        contacts[i] = contacts_robot[i] + contacts_wall[i]
        inside[i] = outside[i] <= tolerance
    return truncated, contacts, inside


@jit
def saturated(z):
    """z / (1 + z) for z ≥ 0: 0 at 0, ½ at 1, below 1 always (the learner reward's bounded terms)."""
    return z / (1.0 + z)


@jit
def region_potential(outside, region_scale):
    """Φ (R,) = −sat(d / d0) of the outside distances d (R,), m, and the region scale d0 (m): the learner's
    shaping potential, the same term the reward kernel pays as its region term."""
    out = np.empty(outside.shape[0])
    for i in range(outside.shape[0]):
        out[i] = -saturated(outside[i] / region_scale)
    return out


class LearnerRewardConstants(NamedTuple):
    """The learner reward's per-scenario constants (:class:`~swarm_region_env.interfaces.learner.LearnerInterface`
    builds them once): the inside tolerance (m), the terms' scales, the weights, the shaping and its γ, the
    squared region-frame spacing below which a robot is crowded, and whether ``w_formation`` pays for being out
    of formation (not only crowded); ``formation_levels`` (S,): the squared region-frame spacings at which the
    crowded indicator is averaged instead (``formation_spacings``), empty for ``formation_d2`` alone."""

    tolerance: float
    region_scale: float
    spacing_denominator: float
    spacing_scale: float
    u_max2: float
    w_region: float
    w_outside: float
    w_spacing: float
    w_collision: float
    w_effort: float
    shaping: float
    gamma: float
    formation_d2: float
    w_formation: float
    formation_any: bool
    formation_levels: np.ndarray


@jit
def learner_reward(outside, spacing_penalty, forces, contacts, prev_potential, spacing_pairs, c, terms):
    """:meth:`interfaces.learner.LearnerInterface.reward` in one pass, term by term in the same order;
    ``contacts`` = (robot, wall) contact counts (R,); ``prev_potential`` (R,) or empty for no shaping this
    step; ``spacing_pairs`` = (pairs (Q, 2), d2 (Q,)), a robot in a pair closer than √c.formation_d2 is
    crowded (with ``c.formation_levels``, crowded by the fraction of those levels its closest pair is below); ``c`` the
    :class:`LearnerRewardConstants`. ``terms`` (R, 8) receives each row's signed terms (LEARNER_TERMS: region,
    outside, spacing, collision, effort, formation, shaping, and 0 for lost, which the engine pays)."""
    contacts_robot, contacts_wall = contacts
    pairs, d2 = spacing_pairs
    n = outside.shape[0]
    out = np.empty(n)
    levels = c.formation_levels
    graded = c.w_formation != 0.0 and levels.shape[0] > 0
    near = crowded(pairs, d2, c.formation_d2 if c.w_formation != 0.0 and not graded else -np.inf, n)
    crowding = np.zeros(n)  # the fraction of the levels at which each robot is crowded (graded only)
    if graded:
        nearest = closest_pair_d2(pairs, d2, n)
        for i in range(n):
            below = 0
            for level in levels:
                below += 1 if nearest[i] < level else 0
            crowding[i] = below / levels.shape[0]
    shaped = c.shaping != 0.0 and prev_potential.shape[0] == n
    for i in range(n):
        z = outside[i] / c.region_scale
        t_region = saturated(z)
        t_outside = 1.0 if outside[i] > c.tolerance else 0.0
        zs = (spacing_penalty[i] / c.spacing_denominator) / c.spacing_scale
        t_spacing = saturated(zs)
        t_collision = 1.0 if contacts_robot[i] + contacts_wall[i] > 0 else 0.0
        t_effort = min((forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]) / c.u_max2, 1.0)
        r = -(c.w_region * t_region + c.w_outside * t_outside + c.w_spacing * t_spacing + c.w_collision * t_collision
              + c.w_effort * t_effort)
        terms[i, 0], terms[i, 1] = -(c.w_region * t_region), -(c.w_outside * t_outside)
        terms[i, 2], terms[i, 3] = -(c.w_spacing * t_spacing), -(c.w_collision * t_collision)
        terms[i, 4], terms[i, 5], terms[i, 6], terms[i, 7] = -(c.w_effort * t_effort), 0.0, 0.0, 0.0
        if c.w_formation != 0.0:
            unplaced = c.formation_any and not placed(outside[i], contacts_robot[i], c.tolerance)
            t_formation = 1.0 if near[i] or unplaced else crowding[i]
            r -= c.w_formation * t_formation
            terms[i, 5] = -(c.w_formation * t_formation)
        if shaped:
            shaping = c.shaping * (c.gamma * -t_region - prev_potential[i])
            r += shaping
            terms[i, 6] = shaping
        out[i] = r
    return out
