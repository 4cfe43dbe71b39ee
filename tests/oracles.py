"""The numpy references of the package's compiled kernels: what the tests hold every kernel to.

The package runs one implementation of each hot loop, the numba kernels of
``swarm_region_env.kernels``. These are the same computations written plainly in numpy, each
doing its operations in the order the kernel does (so that they agree bit for bit, or to rounding
where the test says so), and :class:`NumpyBackend`, the backend made of them, registered as
``kernels: numpy`` so that a whole environment can run on them (``scripts/trajectory_hash.py``'s
``door_square_numpy`` case and the end-to-end comparisons of ``tests/test_kernels.py``).
"""

from __future__ import annotations

import numpy as np

from baselines.analytic import ControlTerms, register_terms
from swarm_region_env import neighbors
from swarm_region_env.actions import first_non_finite
from swarm_region_env.backend import Backend, register_backend
from swarm_region_env.config import RewardConfig
from swarm_region_env.interfaces.learner import LearnerInterface
from swarm_region_env.kernels import PassArrays
from swarm_region_env.metrics import _COL, SCORE_KEYS, SCORE_SPACINGS, STEP_KEYS, outside_distances
from swarm_region_env.motion import RegionMotion, RegionStates
from swarm_region_env.observations import observation_layout, observation_size, split
from swarm_region_env.regions import Region
from swarm_region_env.schedules import RAMPS, Schedule
from swarm_region_env.snapshot import Snapshot

# ----- rewards: region and spacing violations, the paper's reward ----------------------------

def region_penalty(f: np.ndarray, k_region: float) -> np.ndarray:
    """Σ_l k_l max(0, f_l)² per robot; f is (N, M). Returns (N,)."""
    fp = np.maximum(f, 0.0)
    return k_region * np.einsum("nm,nm->n", fp, fp)


def spacing_penalty(pairs: np.ndarray, d2: np.ndarray, n: int, r: float, k_spacing: float) -> np.ndarray:
    """Σ_j k_ij max(0, g_ij)² per robot (N,) with g_ij = r² − d2.

    Args:
        pairs: (P, 2) unordered pairs within r in the region frame; d2: (P,) their ‖y_i − y_j‖²;
        n: number of robots.
    """
    if pairs.size == 0:
        return np.zeros(n)
    w = k_spacing * np.maximum(r * r - d2, 0.0) ** 2
    return np.bincount(pairs[:, 0], w, minlength=n) + np.bincount(pairs[:, 1], w, minlength=n)


def region_terms(region: Region, y: np.ndarray, k_region: float) -> tuple[np.ndarray, np.ndarray]:
    """Constraint values f (N, M) at region-frame positions y (N, 2) and Σ_l k_l f_l⁺² (N,)."""
    f = constraint_terms(region, y)[0]
    return f, region_penalty(f, k_region)


def spacing_terms(candidates: np.ndarray, y: np.ndarray, r: float, k_spacing: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The spacing pairs among ``candidates`` (P, 2) at region-frame positions y (N, 2).

    Returns the pairs (Q, 2) with ‖y_i − y_j‖ < r, their ‖y_i − y_j‖² (Q,) and the penalty
    Σ_j k_ij g_ij⁺² per robot (N,).
    """
    d = y[candidates[:, 0]] - y[candidates[:, 1]]
    d2 = np.einsum("pi,pi->p", d, d)
    close = d2 < r * r
    pairs, d2 = candidates[close], d2[close]
    return pairs, d2, spacing_penalty(pairs, d2, y.shape[0], r, k_spacing)


def reward(
    region: np.ndarray, spacing: np.ndarray, forces: np.ndarray, contacts: np.ndarray, weights: RewardConfig, dt: float
) -> np.ndarray:
    """r_i = −dt (w_region·region_i + w_spacing·spacing_i + w_effort ‖u_i‖² + w_collision·contacts_i), (N,).

    Args:
        region, spacing: per-robot penalties (N,). forces: applied u (N, 2), N.
        contacts: robot–robot plus robot–wall contacts per robot (N,). dt: control period, s.
    """
    effort = np.einsum("ni,ni->n", forces, forces)
    cost = (
        weights.w_region * region
        + weights.w_spacing * spacing
        + weights.w_effort * effort
        + weights.w_collision * contacts
    )
    return -dt * cost


# ----- observations ---------------------------------------------------------------------------

def build_observations(
    rel_position: np.ndarray,
    velocity: np.ndarray,
    published: np.ndarray,
    swarm: np.ndarray,
    neighbor_index: np.ndarray,
    wall_vector: np.ndarray,
    wall_distance: np.ndarray,
) -> np.ndarray:
    """Observations (N, D) float64 from the state; ``published`` (K, 13) per swarm, ``swarm`` (N,)
    each robot's swarm, ``neighbor_index`` (N, K) with −1 for empty."""
    n, k = neighbor_index.shape
    layout = observation_layout(k)
    obs = np.empty((n, observation_size(k)))
    obs[:, layout["rel_position"][0]] = rel_position
    obs[:, layout["velocity"][0]] = velocity
    obs[:, layout["region"][0]] = published[swarm]
    valid = neighbor_index >= 0
    j = np.where(valid, neighbor_index, np.arange(n)[:, None])  # empty slots point at the robot itself: 0
    # write the neighbour blocks in place, through (N, K, 2) views of the flat rows
    rel_p = obs[:, layout["neighbor_rel_position"][0]].reshape(n, k, 2)
    rel_v = obs[:, layout["neighbor_rel_velocity"][0]].reshape(n, k, 2)
    np.subtract(rel_position[j], rel_position[:, None, :], out=rel_p)
    np.subtract(velocity[j], velocity[:, None, :], out=rel_v)
    obs[:, layout["neighbor_mask"][0]] = valid
    obs[:, layout["wall_vector"][0]] = wall_vector
    obs[:, layout["wall_distance"][0]] = wall_distance[:, None]
    return obs


# ----- metrics --------------------------------------------------------------------------------

def _sum(values: np.ndarray, swarm: np.ndarray, K: int) -> np.ndarray:
    if K == 1:
        return np.array([float(np.sum(values))])
    return np.bincount(swarm, weights=values, minlength=K)


def _extreme(values: np.ndarray, swarm: np.ndarray, K: int, op, initial: float) -> np.ndarray:
    if K == 1:
        return np.array([float(op.reduce(values, initial=initial))])
    out = np.full(K, initial)
    op.at(out, swarm, values)
    return out


def out_of_formation(snap, tolerance: float, formation_d2: float) -> np.ndarray:
    """(R,) bool: robots not in formation: farther than ``tolerance`` (m) outside, touching a robot, or
    with a neighbour closer than √formation_d2 in the region frame (a spacing pair, ‖y_i − y_j‖ < r)."""
    bad = (snap.outside > tolerance) | (snap.contacts_robot > 0)
    if len(snap.spacing_pairs):
        close = snap.spacing_pairs[snap.spacing_d2 < formation_d2]
        bad[close[:, 0]] = True
        bad[close[:, 1]] = True
    return bad


def step_metrics(snap, forces: np.ndarray, dt: float, r: float, tolerance: float, walls: bool,
                 wall_far_side: float, new_collisions: np.ndarray, new_wall_hits: np.ndarray,
                 lost: np.ndarray, formation_d2: float = 0.0) -> np.ndarray:
    """One step's metrics of K swarms, (K, len(STEP_KEYS)) in :data:`STEP_KEYS` order.

    Args:
        snap: the :class:`~swarm_region_env.snapshot.Snapshot` after the step.
        forces: (R, 2) applied over the step, N. dt: the control period, s.
        r: spacing radius. tolerance: the inside tolerance, m.
        walls: whether the scenario has walls; wall_far_side: their largest x1, m.
        new_collisions, new_wall_hits: (K,) contacts that began. lost: (K,) robots lost so far.
        formation_d2: (formation_spacing · r)², the squared region-frame distance a robot's neighbours
            must keep for it to be in formation.
    """
    K = len(snap.region)
    sw = snap.swarm
    out = np.zeros((K, len(STEP_KEYS)))
    robots = np.bincount(sw, minlength=K).astype(float) if K > 1 else np.array([float(len(sw))])
    denom = np.maximum(robots + lost, 1.0)
    c = _COL
    out[:, c["time"]] = snap.region.t
    out[:, c["robots"]] = robots
    out[:, c["lost"]] = lost
    out[:, c["fraction_inside"]] = _sum((snap.outside <= tolerance).astype(float), sw, K) / denom
    out[:, c["fraction_strictly_inside"]] = _sum((snap.f.max(axis=1, initial=-np.inf) <= 0.0).astype(float), sw,
                                                 K) / denom
    out[:, c["max_outside_distance"]] = _extreme(snap.outside, sw, K, np.maximum, 0.0)
    out[:, c["min_pair_distance"]] = _extreme(snap.neighbor_distance[:, 0], sw, K, np.minimum, np.inf) \
        if snap.neighbor_distance.shape[1] else np.inf
    pair_swarm = sw[snap.spacing_pairs[:, 0]] if len(snap.spacing_pairs) else np.empty(0, dtype=int)
    min_d2 = _extreme(snap.spacing_d2, pair_swarm, K, np.minimum, np.inf)
    out[:, c["min_pair_distance_over_rs"]] = np.minimum(np.sqrt(min_d2) / r, 1.0)
    if walls:
        out[:, c["robots_inside_walls"]] = _sum((snap.wall_distance <= 0.0).astype(float), sw, K)
        out[:, c["robots_before_obstacle"]] = _sum((snap.x[:, 0] < wall_far_side).astype(float), sw, K)
    mean_x = _sum(snap.x[:, 0], sw, K) / np.maximum(robots, 1.0)
    out[:, c["centroid_lag"]] = np.where(robots > 0, snap.region.xo[:, 0] - mean_x, 0.0)
    norms = np.sqrt(np.einsum("ni,ni->n", forces, forces)) if forces.size else np.zeros(0)
    out[:, c["max_force"]] = _extreme(norms, sw, K, np.maximum, 0.0)
    out[:, c["mean_force"]] = _sum(norms, sw, K) / np.maximum(robots, 1.0)
    out[:, c["effort"]] = _sum(norms**2, sw, K) * dt
    out[:, c["collisions_began"]] = new_collisions
    out[:, c["wall_hits_began"]] = new_wall_hits
    good = (~out_of_formation(snap, tolerance, formation_d2)).astype(float)
    out[:, c["fraction_in_formation"]] = _sum(good, sw, K) / denom
    for key, spacing in zip(SCORE_KEYS, SCORE_SPACINGS, strict=True):
        good = (~out_of_formation(snap, tolerance, (spacing * r) ** 2)).astype(float)
        out[:, c[key]] = _sum(good, sw, K) / denom
    return out


# ----- physics and actions --------------------------------------------------------------------

def wall_vectors(positions: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_range: float
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Vector (N, 2) from each position to its nearest point of the boxes [lo, hi] (W, 2) and its length (N,), m.

    Walls farther than ``max_range`` (or none) read as a zero vector at distance ``max_range``.
    """
    n = positions.shape[0]
    if len(lo) == 0 or n == 0:
        return np.zeros((n, 2)), np.full(n, float(max_range))
    # clamp every position into every box at once: (N, W, 2)
    d_vec = np.clip(positions[:, None, :], lo, hi) - positions[:, None, :]
    d2 = np.einsum("nwi,nwi->nw", d_vec, d_vec)
    k = np.argmin(d2, axis=1)
    rows = np.arange(n)
    vec, dist = d_vec[rows, k], np.sqrt(d2[rows, k])
    far = dist >= max_range
    vec[far], dist[far] = 0.0, max_range
    return vec, dist


def _velocity_update(v: np.ndarray, u: np.ndarray, beta: np.ndarray, dt_m: np.ndarray, out: np.ndarray) -> None:
    """out = v + dt/M (u − β v), in numpy (the same operations as the backend's compiled one)."""
    np.multiply(beta, v, out=out)
    np.subtract(u, out, out=out)
    np.multiply(out, dt_m, out=out)
    np.add(v, out, out=out)


def _track_velocity(v: np.ndarray, target: np.ndarray, gain: float, u_max: float, beta: np.ndarray,
                    dt_m: np.ndarray, out: np.ndarray, force_sum: np.ndarray) -> None:
    """A velocity command's physics step in numpy: u = gain (v_cmd − v), ‖u‖ ≤ u_max, into force_sum;
    then out = v + dt/M (u − β v)."""
    u = (target - v) * gain
    norm = np.hypot(u[:, 0], u[:, 1])
    over = norm > u_max
    if np.any(over):
        u[over] *= (u_max / norm[over])[:, None]
    force_sum += u
    _velocity_update(v, u, beta, dt_m, out)


def contact_counts(records: list[np.ndarray], rows_of, swarm: np.ndarray, n: int, num_swarms: int
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The numpy reference of ``kernels.count_contacts`` over an env step: ``records`` per physics step
    (A, 4) arbiter ints (body ids a, b, first contact, contact count), ``rows_of`` body ids → rows
    (−1 not a robot). Per robot the most robot–robot and robot–wall contacts at any step (R,), per
    swarm the contacts that began (K,)."""
    records = [r[r[:, 3] > 0] for r in records]
    robot, wall = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
    new_pairs, new_walls = np.zeros(num_swarms, dtype=np.int64), np.zeros(num_swarms, dtype=np.int64)
    sizes = [len(r) for r in records]
    if sum(sizes) == 0:
        return robot, wall, new_pairs, new_walls
    ints = np.concatenate(records)
    step = np.repeat(np.arange(len(records)), sizes)
    a, b, first = rows_of(ints[:, 0]), rows_of(ints[:, 1]), ints[:, 2].astype(bool)
    pair = (a >= 0) & (b >= 0)
    walled = (a >= 0) ^ (b >= 0)
    per_step = np.zeros((len(records), n), dtype=np.int64)
    np.add.at(per_step, (np.concatenate([step[pair], step[pair]]), np.concatenate([a[pair], b[pair]])), 1)
    robot = per_step.max(axis=0)
    wall_rows = np.where(a >= 0, a, b)[walled]
    per_step[:] = 0
    np.add.at(per_step, (step[walled], wall_rows), 1)
    wall = per_step.max(axis=0)
    new_pairs += np.bincount(swarm[a[first & pair]], minlength=num_swarms)
    new_walls += np.bincount(swarm[wall_rows[first[walled]]], minlength=num_swarms)
    return robot, wall, new_pairs, new_walls



def saturate_unit(z: np.ndarray) -> np.ndarray:
    """z / (1 + z) (kernels.saturated)."""
    return z / (1.0 + z)

def saturate(u: np.ndarray, u_max: float) -> np.ndarray:
    """Forces (N, 2) scaled down, in place, to ‖u‖ ≤ u_max."""
    norm = np.hypot(u[:, 0], u[:, 1])
    over = norm > u_max
    if np.any(over):
        u[over] *= (u_max / norm[over])[:, None]
    return u


def force_command(a: np.ndarray, box: float, factor: float, u_max: float) -> tuple[np.ndarray, int]:
    """The numpy reference of the force pass: a clipped to [−box, box], times factor, saturated to
    u_max, and the first row holding NaN/inf (−1 if none; the forces are then not computed)."""
    bad = first_non_finite(a)
    if bad >= 0:
        return a, bad
    a = np.clip(a, -box, box)
    return saturate(a * factor if factor != 1.0 else a, u_max), -1


def flow_velocity_targets(a, xo_dot, C_inv, C_dot, rel, swarm, cos_th, sin_th):
    """:func:`actions.to_command`'s flow-relative target: ẋ_o − C⁻¹Ċ (x − x_o) + Rᵀ a (R, 2)."""
    A = np.einsum("kij,kjl->kil", C_inv, C_dot)[swarm]
    axes = np.stack([np.stack([cos_th, -sin_th], -1), np.stack([sin_th, cos_th], -1)], 1)
    return xo_dot[swarm] - np.einsum("nij,nj->ni", A, rel) + np.einsum("nij,nj->ni", axes, a)


# ----- motion: K regions' states --------------------------------------------------------------

def _ramp(tau, kind: str):
    """The numpy reference of the kernels' ramp: shape p(τ) on τ ∈ [0, 1] with p' and p'' (derivatives
    in τ), for floats or arrays. Powers go through ``float_power``, which rounds as Python's ``**`` and
    the kernels' pow do (numpy's ``power`` does not), so that they agree bit for bit."""
    if kind == "quintic":
        pw = np.float_power if isinstance(tau, np.ndarray) else pow
        p = pw(tau, 3) * (10.0 - 15.0 * tau + 6.0 * pw(tau, 2))
        dp = 30.0 * pw(tau, 2) * pw(1.0 - tau, 2)
        ddp = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
        return p, dp, ddp
    if kind == "linear":
        return tau, (np.ones_like(tau) if isinstance(tau, np.ndarray) else 1.0), \
            (np.zeros_like(tau) if isinstance(tau, np.ndarray) else 0.0)
    raise ValueError(f"ramp must be one of {RAMPS}, got {kind!r}")


def schedule_at_times(self: Schedule, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(v, dv/dt, d²v/dt²) at times t (K,), s, each (K,): :meth:`Schedule.at` for many times at once,
    equal to it bit for bit."""
    t = np.asarray(t, dtype=float)
    times, values = np.asarray(self.times), np.asarray(self.values)
    v, dv, ddv = np.full(t.shape, values[0]), np.zeros(t.shape), np.zeros(t.shape)
    if len(times) == 1:
        return v, dv, ddv
    v[t >= times[-1]] = values[-1]
    ramping = (t >= times[0]) & (t < times[-1])
    if np.any(ramping):
        tr = t[ramping]
        k = np.searchsorted(times, tr, side="right") - 1
        width = times[k + 1] - times[k]
        jump = values[k + 1] - values[k]
        p, dp, ddp = _ramp((tr - times[k]) / width, self.ramp)
        v[ramping] = values[k] + jump * p
        dv[ramping] = jump * dp / width
        ddv[ramping] = jump * ddp / np.float_power(width, 2)
    return v, dv, ddv


def frame_batch(theta: np.ndarray, theta_dot: np.ndarray, theta_ddot: np.ndarray, s: np.ndarray,
                s_dot: np.ndarray, s_ddot: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """C, Ċ, C̈ and C⁻¹ (K, 2, 2) of K regions: :func:`frame_matrices` element by element, and
    equal to it bit for bit (the same operations in the same order)."""
    c, sn = np.cos(theta), np.sin(theta)
    R = ((c, sn), (-sn, c))
    dR = ((-sn, c), (-c, -sn))
    K = len(theta)
    C, C_dot, C_ddot = np.empty((K, 2, 2)), np.empty((K, 2, 2)), np.empty((K, 2, 2))
    pw = np.float_power
    for j in range(2):
        sj, sdj, sddj = s[:, j], s_dot[:, j], s_ddot[:, j]
        sigma = 1.0 / sj
        sigma_dot = -sdj / pw(sj, 2)
        sigma_ddot = -sddj / pw(sj, 2) + 2.0 * pw(sdj, 2) / pw(sj, 3)
        for k in range(2):
            r, dr = R[k][j], dR[k][j]
            r_dot = theta_dot * dr
            r_ddot = theta_ddot * dr - pw(theta_dot, 2) * r
            C[:, k, j] = r * sigma
            C_dot[:, k, j] = r_dot * sigma + r * sigma_dot
            C_ddot[:, k, j] = r_ddot * sigma + 2.0 * r_dot * sigma_dot + r * sigma_ddot
    det = C[:, 0, 0] * C[:, 1, 1] - C[:, 0, 1] * C[:, 1, 0]
    C_inv = np.empty((K, 2, 2))
    C_inv[:, 0, 0], C_inv[:, 0, 1] = C[:, 1, 1] / det, -C[:, 0, 1] / det
    C_inv[:, 1, 0], C_inv[:, 1, 1] = -C[:, 1, 0] / det, C[:, 0, 0] / det
    return C, C_dot, C_ddot, C_inv


def region_states(motion: RegionMotion, t: np.ndarray) -> RegionStates:
    """K regions at times t (K,), s (:meth:`RegionMotion.states`), in numpy."""
    t = np.asarray(t, dtype=float)
    th, dth, ddth = schedule_at_times(motion.theta, t)
    s1, s2 = schedule_at_times(motion.s1, t), schedule_at_times(motion.s2, t)
    s, s_dot, s_ddot = (np.column_stack([s1[i], s2[i]]) for i in range(3))
    C, C_dot, C_ddot, C_inv = frame_batch(th, dth, ddth, s, s_dot, s_ddot)
    K = len(t)
    return RegionStates(t, motion.start + motion.velocity * t[:, None], np.tile(motion.velocity, (K, 1)),
                        np.zeros((K, 2)), th, dth, ddth, s, s_dot, s_ddot, C, C_dot, C_ddot, C_inv)


# ----- the learner's interface ----------------------------------------------------------------

def frame_velocity(iface: LearnerInterface, snap: Snapshot) -> np.ndarray:
    """ẏ (R, 2) = Ċ Δx + C Δẋ, the region-frame velocity."""
    st = snap.region
    dxd = snap.v - st.xo_dot[snap.swarm]
    C, Cd = st.C[snap.swarm], st.C_dot[snap.swarm]
    return np.einsum("nij,nj->ni", Cd, snap.rel) + np.einsum("nij,nj->ni", C, dxd)


def learner_terms(iface: LearnerInterface, snap: Snapshot, forces: np.ndarray) -> dict[str, np.ndarray]:
    """Each reward term (R,) in [0, 1], before its weight."""
    cfg, w = iface.cfg, iface.settings.reward
    spacing = snap.spacing_penalty / iface._spacing_unit
    effort = np.einsum("ni,ni->n", forces, forces) / iface._effort_unit
    return {
        "region": saturate_unit(snap.outside / w.region_scale),
        "outside": (snap.outside > cfg.inside_tolerance).astype(float),
        "spacing": saturate_unit(spacing / w.spacing_scale),
        "collision": ((snap.contacts_robot + snap.contacts_wall) > 0).astype(float),
        "effort": np.minimum(effort, 1.0),
        "formation": np.where(((snap.outside > cfg.inside_tolerance) | (snap.contacts_robot > 0))
                              & (w.formation == "out_of_formation"), 1.0, crowding(iface, snap)),
    }


def crowding(iface: LearnerInterface, snap: Snapshot) -> np.ndarray:
    """(R,) the formation term's crowded part: 1.0 or 0.0 (:func:`crowded`), or with ``formation_spacings``
    the fraction of those spacings × r at which the robot's closest pair (region frame) is closer."""
    spacings = iface.settings.reward.formation_spacings
    if spacings is None:
        return crowded(iface, snap).astype(float)
    nearest = np.full(len(snap.outside), np.inf)
    if len(snap.spacing_pairs):
        for side in (0, 1):
            np.minimum.at(nearest, snap.spacing_pairs[:, side], snap.spacing_d2)
    levels = (np.asarray(spacings) * iface.cfg.spacing_radius) ** 2
    return (nearest[:, None] < levels[None, :]).mean(axis=1)


def crowded(iface: LearnerInterface, snap: Snapshot) -> np.ndarray:
    """(R,) bool: a neighbour closer than formation_spacing · r (region frame), which puts the robot out
    of formation (:func:`metrics.out_of_formation`)."""
    out = np.zeros(len(snap.outside), dtype=bool)
    if len(snap.spacing_pairs):
        close = snap.spacing_pairs[snap.spacing_d2 < iface._formation_d2]
        out[close[:, 0]] = True
        out[close[:, 1]] = True
    return out


def learner_observations(iface: LearnerInterface, snap: Snapshot) -> np.ndarray:
    """:meth:`LearnerInterface.observe` (R, D) in numpy."""
    cfg, s = iface.cfg, iface.settings
    n, k = snap.neighbors.shape
    L = iface.layout
    obs = np.zeros((n, iface.size))
    st = snap.region
    yd = frame_velocity(iface, snap)
    obs[:, L["position"][0]] = snap.y / iface.extent
    obs[:, L["velocity"][0]] = yd / s.velocity_scale
    s_mean = st.s.mean(axis=1)[snap.swarm]
    obs[:, L["outside"][0]] = (snap.outside / (cfg.spacing_radius * s_mean))[:, None]
    obs[:, L["phase"][0]] = np.column_stack([st.s, st.s_dot, st.theta_dot])[snap.swarm]
    valid = snap.neighbors >= 0
    j = np.where(valid, snap.neighbors, np.arange(n)[:, None])
    obs[:, L["neighbor_position"][0]] = ((snap.y[j] - snap.y[:, None, :]) / cfg.spacing_radius).reshape(n, 2 * k)
    obs[:, L["neighbor_velocity"][0]] = ((yd[j] - yd[:, None, :]) / s.velocity_scale).reshape(n, 2 * k)
    obs[:, L["neighbor_mask"][0]] = valid
    th = st.theta[snap.swarm]
    c, sn = np.cos(th), np.sin(th)
    w = snap.wall_vector / cfg.sensing.wall_range
    obs[:, L["wall_vector"][0]] = np.column_stack([c * w[:, 0] + sn * w[:, 1], -sn * w[:, 0] + c * w[:, 1]])
    obs[:, L["wall_distance"][0]] = (snap.wall_distance / cfg.sensing.wall_range)[:, None]
    if "speed" in L:
        obs[:, L["speed"][0]] = iface.speed
    return np.clip(obs, *iface.observation_space_bounds)


def learner_reward(iface: LearnerInterface, snap: Snapshot, prev_potential: np.ndarray | None, forces: np.ndarray
                   ) -> np.ndarray:
    """:meth:`LearnerInterface.reward` (R,) in numpy."""
    w = iface.settings.reward
    t = learner_terms(iface, snap, forces)
    r = -(w.w_region * t["region"] + w.w_outside * t["outside"] + w.w_spacing * t["spacing"]
          + w.w_collision * t["collision"] + w.w_effort * t["effort"])
    if w.w_formation != 0.0:
        r -= w.w_formation * t["formation"]
    if w.shaping and prev_potential is not None:
        r += w.shaping * (w.gamma * -saturate_unit(snap.outside / w.region_scale) - prev_potential)
    return r


# ----- the analytic controller (baselines.analytic, eq. 8-16) ---------------------------------


def constraint_terms(region: Region, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """f (N, M), ∇f (N, M, 2), ∇²f (N, M, 2, 2) at y (N, 2), constraint by constraint
    (:func:`kernels.constraint`)."""
    n, parts = y.shape[0], []
    for c in region.constraints:
        f, grad, hess = np.full(n, -1.0), np.zeros((n, 2)), np.zeros((n, 2, 2))
        for k, scale in enumerate((c.a, c.b)):
            if not np.isfinite(scale):
                continue
            yk = y[:, k]
            f = f + (yk / scale) ** c.p
            grad[:, k] = c.p * yk ** (c.p - 1) / scale**c.p
            hess[:, k, k] = c.p * (c.p - 1) * yk ** (c.p - 2) / scale**c.p
        parts.append((c._factor * f, c._factor * grad, c._factor * hess))
    return tuple(np.stack([p[i] for p in parts], axis=1) for i in range(3))


def control_terms(obs, theta_hat, frame, region, gains, r, k_region, k_spacing, k_neighbors) -> ControlTerms:
    """Eq. 8–16 of rows that share one region state, in numpy (:func:`baselines.analytic.compiled_terms`)."""
    o = split(obs, k_neighbors)
    dx, xd = o["rel_position"], o["velocity"]
    C, Cd, A, B, Ad, Bd = frame.C, frame.C_dot, frame.A, frame.B, frame.A_dot, frame.B_dot
    dxd = xd - frame.xo_dot
    y = dx @ C.T
    yd = dx @ Cd.T + dxd @ C.T

    f, grad, hess = constraint_terms(region, y)
    fp = np.maximum(f, 0.0)
    active = (f > 0.0).astype(float)
    d_xi = k_region * np.einsum("nm,nmi->ni", fp, grad)
    grad_yd = np.einsum("nmi,ni->nm", grad, yd)
    d_xi_dot = k_region * (
        np.einsum("nm,nmij,nj->ni", fp, hess, yd) + np.einsum("nmi,nm->ni", grad, active * grad_yd)
    )

    mask = o["neighbor_mask"] > 0.5
    dy = -(o["neighbor_rel_position"] @ C.T)  # y_i − y_j, (N, K, 2)
    dyd = -(o["neighbor_rel_position"] @ Cd.T + o["neighbor_rel_velocity"] @ C.T)
    g = r * r - np.einsum("nki,nki->nk", dy, dy)
    on = mask & (g > 0.0)
    gp = np.where(on, g, 0.0)
    d_rho = k_spacing * np.einsum("nk,nki->ni", gp, -2.0 * dy)
    dy_dyd = np.einsum("nki,nki->nk", dy, dyd)
    d_rho_dot = k_spacing * (
        np.einsum("nk,nki->ni", np.where(on, 4.0 * dy_dyd, 0.0), dy) - 2.0 * np.einsum("nk,nki->ni", gp, dyd)
    )

    de = gains.alpha * d_xi + gains.gamma * d_rho
    de_dot = gains.alpha * d_xi_dot + gains.gamma * d_rho_dot
    xr_dot = frame.xo_dot - dx @ A.T - de @ B.T
    xr_ddot = frame.xo_ddot - dx @ Ad.T - dxd @ A.T - de @ Bd.T - de_dot @ B.T
    s = xd - xr_dot
    u = -gains.K_s * s - gains.k_p * de @ C + theta_hat[:, :1] * xr_ddot + theta_hat[:, 1:] * xr_dot
    return ControlTerms(u, s, de, xr_dot, xr_ddot)


# ----- the regions' closed-form nearest boundary points (kernels.nearest_points) ----------------


def _nearest_on_circle(y: np.ndarray, radius: float) -> np.ndarray:
    norm = np.sqrt(y[:, 0] * y[:, 0] + y[:, 1] * y[:, 1])
    q = np.empty_like(y)
    q[:, 0], q[:, 1] = radius, 0.0  # the centre: every boundary point is nearest
    off = norm > 0
    q[off] = y[off] * (radius / norm[off])[:, None]
    return q


def _nearest_on_square(y: np.ndarray, half_side: float) -> np.ndarray:
    # outside: clamp into the square; inside: push the coordinate with the smaller gap to its side
    q = np.clip(y, -half_side, half_side)
    inside = np.all(np.abs(y) < half_side, axis=1)
    if np.any(inside):
        yi = y[inside]
        k = np.argmax(np.abs(yi), axis=1)
        rows = np.arange(len(yi))
        qi = yi.copy()
        qi[rows, k] = np.where(yi[rows, k] >= 0, half_side, -half_side)
        q[inside] = qi
    return q


def nearest_boundary_points(region: Region, y: np.ndarray) -> np.ndarray:
    """As :meth:`Region.nearest_boundary_points`, the closed forms in numpy."""
    if region.closed_form is None:
        return region.nearest_boundary_points(y)
    shape, size = region.closed_form
    return {"circle": _nearest_on_circle, "square": _nearest_on_square}[shape](y, size)


# ----- the backend of these references --------------------------------------------------------


class NumpyBackend(Backend):
    """The engine's backend on the numpy references above (``kernels: numpy``)."""

    name = "numpy"

    def sense(self, x, radius, k, swarm, num_swarms):
        return neighbors.sense(x, radius, k, swarm, num_swarms)

    def region_terms(self, region, y, k_region):
        return region_terms(region, y, k_region)

    def spacing(self, candidates, y, r, k_spacing):
        return spacing_terms(candidates, y, r, k_spacing)

    def outside(self, region, C_inv, swarm, y, f):
        return outside_distances(region, C_inv, swarm, y, f, nearest=lambda q: nearest_boundary_points(region, q))

    def walls(self, x, lo, hi, max_range):
        return wall_vectors(x, lo, hi, max_range)

    def observations(self, rel, v, published, swarm, index, wall_vec, wall_dist):
        return build_observations(rel, v, published, swarm, index, wall_vec, wall_dist)

    def paper_reward(self, region, spacing, forces, contacts_robot, contacts_wall, weights, dt, terms=None):
        if terms is not None:
            effort = np.einsum("ni,ni->n", forces, forces)
            terms[:] = -dt * np.column_stack([weights.w_region * region, weights.w_spacing * spacing,
                                              weights.w_effort * effort,
                                              weights.w_collision * (contacts_robot + contacts_wall)])
        return reward(region, spacing, forces, contacts_robot + contacts_wall, weights, dt)

    def account(self, rewards, paper, swarm, slot, returns, paper_returns, time_up, contacts_robot, contacts_wall,
                outside, tolerance):
        flat = swarm * returns.shape[1] + slot
        returns.reshape(-1)[flat] += rewards
        paper_returns.reshape(-1)[flat] += paper
        return time_up[swarm], contacts_robot + contacts_wall, outside <= tolerance

    @staticmethod
    def tick(steps, done, t0, dt, max_steps):
        live = ~done
        steps = steps + live
        ending = (steps >= max_steps) & live
        return steps, t0 + steps * dt, ending, bool(ending.any())

    def region_states(self, motion, t):
        return region_states(motion, t)

    force_command = staticmethod(force_command)
    velocity_update = staticmethod(_velocity_update)
    track_velocity = staticmethod(_track_velocity)
    flow_velocity_targets = staticmethod(flow_velocity_targets)

    def step_metrics(self, snap, forces, dt, r, tolerance, walls, wall_far_side, new_collisions, new_wall_hits,
                     lost, formation_d2=0.0):
        return step_metrics(snap, forces, dt, r, tolerance, walls, wall_far_side, new_collisions, new_wall_hits,
                            lost, formation_d2)

    def fused_pass(self, cfg, region, motion, paper_observation=False):
        """The observation pass piece by piece, as the kernel's :class:`FusedPass` pieces: ``pass(time,
        world) → (states, PassArrays, whether the sensed pairs hold every spacing pair, the paper
        observation or (0, 0))``."""
        backend = self

        def fused(time, world):
            states = backend.region_states(motion, time)
            swarm = world.swarm
            x, v = world.read()
            ok = np.isfinite(x).all(axis=1) & np.isfinite(v).all(axis=1)
            status = -1 if ok.all() else int(np.flatnonzero(~ok)[0])
            K = len(states)
            rel = x - states.xo[swarm]
            # y = C (x − x_o) by einsum for every K (a BLAS matmul could fuse multiply and add, and differ by CPU)
            y = np.einsum("nji,ni->nj", states.C[swarm], rel)
            empty = np.empty((0, 2), np.int64)
            if status >= 0:
                n, k = len(x), cfg.sensing.k_neighbors
                return states, PassArrays(x, v, rel, y, np.empty((n, 0)), np.empty(n), np.empty((n, k), np.int64),
                                          np.empty((n, k)), empty, np.empty(0), np.zeros(n), np.empty(n),
                                          np.empty((n, 2)), np.empty(n), empty, status), False, np.empty((0, 0))
            f, region_pen = backend.region_terms(region, y, cfg.k_region)
            sensed, idx, dist = backend.sense(x, cfg.sensing.radius, cfg.sensing.k_neighbors, swarm, K)
            # ‖y_i − y_j‖ < r implies ‖x_i − x_j‖ < r·max(s): the sensed pairs then hold every spacing pair.
            in_sensed = cfg.spacing_radius * float(np.max(states.s)) < cfg.sensing.radius
            candidates = sensed if in_sensed else backend.pairs_within(y, cfg.spacing_radius, swarm, K)
            pairs, d2, spacing_pen = backend.spacing(candidates, y, cfg.spacing_radius, cfg.k_spacing)
            outside = backend.outside(region, states.C_inv, swarm, y, f)
            wall_vec, wall_dist = backend.walls(x, *world.wall_boxes, cfg.sensing.wall_range)
            obs = (backend.observations(rel, v, states.published(), swarm, idx, wall_vec, wall_dist)
                   if paper_observation else np.empty((0, 0)))
            return states, PassArrays(x, v, rel, y, f, region_pen, idx, dist, pairs, d2, spacing_pen, outside,
                                      wall_vec, wall_dist, sensed, status), in_sensed, obs
        return fused


register_backend("numpy", NumpyBackend)
register_terms("numpy", control_terms)  # the analytic controller's numpy reference, under kernels: numpy
