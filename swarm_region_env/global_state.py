"""The global state for centralised critics: one layout, read by ``env.state()`` and TorchRL's ``"state"``.

Per swarm, with P robot slots (robot_k is slot k), S = 5 P + 24 values:

    rel (P, 2)   each slot's position relative to the region's centre, x − x_o, m (zeros when empty)
    v (P, 2)     each slot's velocity, m/s (zeros when empty)
    mask (P,)    1 where the slot holds a robot
    x_o (2,)     the region's centre, m
    region (13,) the published region values (:data:`~swarm_region_env.motion.PUBLISHED_FIELDS`)
    C (4,), Ċ (4,)  the frame C = R S and its rate, row-major
    t (1,)       the schedule time, s

Positions are relative to the region so that a critic sees the formation, not where the path has
taken it; x_o is there for what depends on the place (the walls).
"""

from __future__ import annotations

import numpy as np

from swarm_region_env.config import SwarmConfig
from swarm_region_env.motion import PUBLISHED_SLICES
from swarm_region_env.snapshot import Snapshot


def state_size(slots: int) -> int:
    """S, the length of one swarm's state for ``slots`` robot slots."""
    return 5 * slots + 24


def global_state(snap: Snapshot, slots: int, bounds: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """(K, S) float64: every swarm's state in the module's layout.

    Args:
        snap: the current snapshot (K swarms, rows with their ``swarm`` and ``slot``).
        slots: P, slots per swarm.
        bounds: (low, high) (S,) from :func:`state_bounds`: positions and velocities are clipped into
            them (a no-op where they are infinite, without ``observation_clip``), so that the state lies
            in them.
    """
    K = len(snap.region.t)
    rel, vel, mask = np.zeros((K, slots, 2)), np.zeros((K, slots, 2)), np.zeros((K, slots))
    rel[snap.swarm, snap.slot] = snap.rel
    vel[snap.swarm, snap.slot] = snap.v
    mask[snap.swarm, snap.slot] = 1.0
    st = snap.region
    out = np.concatenate([rel.reshape(K, -1), vel.reshape(K, -1), mask, st.xo, st.published(),
                          st.C.reshape(K, 4), st.C_dot.reshape(K, 4), st.t[:, None]], axis=1)
    if bounds is not None:
        n = 4 * slots
        np.clip(out[:, :n], bounds[0][:n], bounds[1][:n], out=out[:, :n])
    return out


def state_bounds(cfg: SwarmConfig, slots: int, view: tuple[float, float, float, float]
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Low and high (S,) of :func:`global_state`: finite wherever the scenario bounds a value (the mask,
    the path, the schedules, the frame; positions and velocities only with ``observation_clip``).
    ``view``: (x_min, x_max, y_min, y_max), m, a box holding the region and walls over the episode."""
    from swarm_region_env.interfaces.paper import region_bounds

    p = slots
    x0, x1, y0, y1 = view
    clip = cfg.observation_clip
    t_end = (cfg.start_time if isinstance(cfg.start_time, float) else cfg.start_time[1]) + cfg.duration
    path = np.array([cfg.motion.start, np.add(cfg.motion.start, np.multiply(cfg.motion.velocity, t_end))])
    if clip:
        # a robot clipped to the view ± clip, the centre anywhere on its path
        rel_lo = np.array([x0 - clip, y0 - clip]) - path.max(axis=0)
        rel_hi = np.array([x1 + clip, y1 + clip]) - path.min(axis=0)
        pos_lo, pos_hi, vel = np.tile(rel_lo, p), np.tile(rel_hi, p), np.full(2 * p, clip)
    else:
        pos_lo, pos_hi, vel = np.full(2 * p, -np.inf), np.full(2 * p, np.inf), np.full(2 * p, np.inf)
    rl, rh = region_bounds(cfg)
    scale, rates = PUBLISHED_SLICES["s"], (PUBLISHED_SLICES["theta_dot"], PUBLISHED_SLICES["s_dot"])
    s_lo = rl[scale].min()
    c_max = 1.0 / s_lo
    # |Ċ| ≤ |θ̇| / s + |ṡ| / s² for C = R(θ) diag(1/s)
    theta_rate, scale_rate = (max(np.abs(rl[r]).max(), np.abs(rh[r]).max()) for r in rates)
    cd_max = theta_rate / s_lo + scale_rate / s_lo**2
    lo = np.concatenate([pos_lo, -vel, np.zeros(p), path.min(axis=0), rl, np.full(4, -c_max), np.full(4, -cd_max),
                         [0.0]])
    hi = np.concatenate([pos_hi, vel, np.ones(p), path.max(axis=0), rh, np.full(4, c_max), np.full(4, cd_max),
                         [t_end]])
    fixed = lo == hi  # as the observation: normalising wrappers divide by high − low
    lo[fixed] -= 1.0
    hi[fixed] += 1.0
    return lo, hi
