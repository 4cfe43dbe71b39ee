"""Rewards (the paper's cost, the learner's bounded reward) and the step's bookkeeping (clocks, returns)."""

from __future__ import annotations

import numpy as np

from swarm_region_env.kernels._jit import jit


@jit
def paper_reward(region, spacing, forces, contacts_robot, contacts_wall, w_region, w_spacing, w_effort, w_collision,
                 dt):
    """The paper's reward (tests/oracles.py's ``reward``) row by row, the same operations in the same order."""
    n = region.shape[0]
    out = np.empty(n)
    for i in range(n):
        effort = forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]
        contacts = contacts_robot[i] + contacts_wall[i]
        cost = w_region * region[i] + w_spacing * spacing[i] + w_effort * effort + w_collision * contacts
        out[i] = -dt * cost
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


@jit
def account(rewards, paper, swarm, slot, returns, paper_returns, time_up, contacts_robot, contacts_wall, outside,
            tolerance):
    """:meth:`backend.Backend.account` in one pass."""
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
def learner_reward(outside, spacing_penalty, forces, contacts_robot, contacts_wall, prev_potential, tolerance,
                   region_scale, spacing_denominator, spacing_scale, u_max2, w_region, w_outside, w_spacing,
                   w_collision, w_effort, shaping, gamma, pairs, d2, formation_d2, w_formation, formation_any):
    """:meth:`interfaces.learner.LearnerInterface.reward` in one pass, term by term in the same order;
    ``prev_potential`` (R,) or empty for no shaping this step; ``pairs`` (Q, 2) and ``d2`` (Q,) the
    spacing pairs, a robot in one closer than √formation_d2 is crowded."""
    n = outside.shape[0]
    out = np.empty(n)
    crowded = np.zeros(n, np.bool_)
    if w_formation != 0.0:
        for p in range(pairs.shape[0]):
            if d2[p] < formation_d2:
                crowded[pairs[p, 0]] = True
                crowded[pairs[p, 1]] = True
    shaped = shaping != 0.0 and prev_potential.shape[0] == n
    for i in range(n):
        z = outside[i] / region_scale
        t_region = z / (1.0 + z)
        t_outside = 1.0 if outside[i] > tolerance else 0.0
        zs = (spacing_penalty[i] / spacing_denominator) / spacing_scale
        t_spacing = zs / (1.0 + zs)
        t_collision = 1.0 if contacts_robot[i] + contacts_wall[i] > 0 else 0.0
        t_effort = min((forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]) / u_max2, 1.0)
        r = -(w_region * t_region + w_outside * t_outside + w_spacing * t_spacing + w_collision * t_collision
              + w_effort * t_effort)
        if w_formation != 0.0:
            out_of = crowded[i] or (formation_any and (outside[i] > tolerance or contacts_robot[i] > 0))
            r -= w_formation * (1.0 if out_of else 0.0)
        if shaped:
            r += shaping * (gamma * -t_region - prev_potential[i])
        out[i] = r
    return out
