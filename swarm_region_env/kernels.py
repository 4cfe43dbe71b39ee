"""Compiled (numba) kernels for the step's hot loops; :mod:`backend` chooses them once.

At the paper's 100 robots a step of small numpy calls is dominated by each call's fixed cost,
and a call into a kernel has one too; so a step makes few calls, each over the robots of all
swarms at once (a swarm index per robot): :func:`_take` (the regions' states
and the whole observation pass, from pymunk's body records: region frame, constraint terms,
neighbour table, spacing pairs, outside distances, wall vectors), :func:`force_command`,
the velocity update, :func:`paper_reward` or the learner's :func:`learner_reward`, the
observations (:func:`_observations`, :func:`learner_observations`), :func:`account` and
:func:`_step_metrics`. numba is an optional extra (``pip install "swarm-region-env[fast]"``);
without it the environment runs the numpy versions in :mod:`neighbors`, :mod:`rewards`,
:mod:`physics`, :mod:`metrics`, :mod:`observations`, :mod:`actions` and the interfaces, which
the tests hold these kernels to (same neighbours and ties; values bit for bit, each kernel doing
the reference's operations in its order, sums as numpy's einsum sums them).

Neighbour search here is a uniform cell grid of the sensing radius (counting sort, then the
3×3 cells around each robot), which is what the paper's fixed sensing radius asks for; when
the robots are spread so thinly that the grid would have far more cells than robots, the
caller falls back to scipy's cKDTree.
"""

from __future__ import annotations

import math

import numpy as np

try:
    import numba
except ImportError:  # the numpy path is used instead
    numba = None

AVAILABLE = numba is not None
def jit(fn):
    """``numba.njit`` with this project's settings (cached on disk); the function itself without numba."""
    return numba.njit(cache=True, nogil=True, boundscheck=False)(fn) if AVAILABLE else fn


# A grid with more cells than this many per robot is too sparse to pay; cKDTree takes over.
_MAX_CELLS_PER_ROBOT = 16


@jit
def _grid(x, swarm, num_swarms, cell):
    """Counting sort of the points (N, 2) into square cells of side ``cell``, one grid per swarm
    (``swarm`` (N,) in 0..num_swarms−1), each over that swarm's own bounding box.

    Returns nx, ny, base (each (K,): swarm k's cells are base[k] + ix·ny[k] + iy), start
    (cells + 1) and items (N): the points of cell c are items[start[c]:start[c+1]], in increasing
    index. nx[0] = −1 when the grids would be too sparse or a coordinate is not finite.
    """
    n = x.shape[0]
    K = num_swarms
    lo0, lo1 = np.full(K, np.inf), np.full(K, np.inf)
    hi0, hi1 = np.full(K, -np.inf), np.full(K, -np.inf)
    finite = True
    for i in range(n):
        s = swarm[i]
        finite &= math.isfinite(x[i, 0]) and math.isfinite(x[i, 1])
        lo0[s], hi0[s] = min(lo0[s], x[i, 0]), max(hi0[s], x[i, 0])
        lo1[s], hi1[s] = min(lo1[s], x[i, 1]), max(hi1[s], x[i, 1])
    nx, ny, base = np.zeros(K, np.int64), np.zeros(K, np.int64), np.zeros(K, np.int64)
    cells_f = 0.0
    total = 0
    for s in range(K):
        if hi0[s] < lo0[s]:  # an empty swarm
            continue
        fx, fy = (hi0[s] - lo0[s]) / cell + 1.0, (hi1[s] - lo1[s]) / cell + 1.0
        if not (math.isfinite(fx) and math.isfinite(fy)):
            finite = False
            break
        cells_f += fx * fy
        nx[s], ny[s] = np.int64(fx), np.int64(fy)
        base[s] = total
        total += nx[s] * ny[s]
    # a position that is not finite would index outside the grid; too sparse a grid does not pay:
    # either way the tree takes over
    if not finite or cells_f > _MAX_CELLS_PER_ROBOT * n + 64 * K:
        nx[0] = -1
        return nx, ny, base, np.empty(0, np.int64), np.empty(0, np.int64)
    cells = np.empty(n, np.int64)
    start = np.zeros(total + 1, np.int64)
    for i in range(n):
        s = swarm[i]
        c = base[s] + np.int64((x[i, 0] - lo0[s]) / cell) * ny[s] + np.int64((x[i, 1] - lo1[s]) / cell)
        cells[i] = c
        start[c + 1] += 1
    for c in range(total):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    items = np.empty(n, np.int64)
    for i in range(n):
        items[fill[cells[i]]] = i
        fill[cells[i]] += 1
    return nx, ny, base, start, items


@jit
def _sense(x, swarm, num_swarms, radius, index, distance, pairs):
    """Pairs within ``radius`` (≤) in the same swarm and the K nearest of each robot, in one pass
    over the grids.

    Fills index (N, K) / distance (N, K) (−1 / inf for empty slots; ties broken by the offset
    vector, as :func:`neighbors.nearest_from_pairs`) and the first rows of pairs (cap, 2) with
    (i, j), i < j. Returns the number of pairs (more than cap: call again with room for them),
    or −1 if the grid is too sparse.
    """
    n, k = index.shape
    cap = pairs.shape[0]
    r2 = radius * radius
    nxs, nys, bases, start, items = _grid(x, swarm, num_swarms, radius)
    if nxs[0] < 0:
        return -1
    xs = np.empty((n, 2))
    for q in range(n):
        xs[q, 0], xs[q, 1] = x[items[q], 0], x[items[q], 1]
    cand = np.empty(n, np.int64)
    best_j = np.empty(k, np.int64)
    best_d, best_x, best_y = np.empty(k), np.empty(k), np.empty(k)
    npairs = 0
    for sw in range(num_swarms):
        nx, ny, base = nxs[sw], nys[sw], bases[sw]
        for ix in range(nx):
            for iy in range(ny):
                c0 = base + ix * ny + iy
                for p in range(start[c0], start[c0 + 1]):
                    px, py = xs[p, 0], xs[p, 1]
                    m = 0
                    for a in range(max(ix - 1, 0), min(ix + 2, nx)):
                        lo, hi = start[base + a * ny + max(iy - 1, 0)], start[base + a * ny + min(iy + 2, ny)]
                        for q in range(lo, hi):
                            ox, oy = xs[q, 0] - px, xs[q, 1] - py
                            # branch-free: the within-radius test is a coin flip the CPU cannot predict
                            cand[m] = q
                            m += (ox * ox + oy * oy <= r2) & (q != p)
                    i = items[p]
                    filled = 0
                    for c in range(m):
                        q = cand[c]
                        j = items[q]
                        if q > p:
                            if npairs < cap:
                                pairs[npairs, 0], pairs[npairs, 1] = min(i, j), max(i, j)
                            npairs += 1
                        ox, oy = x[j, 0] - x[i, 0], x[j, 1] - x[i, 1]
                        d = math.sqrt(ox * ox + oy * oy)
                        s = filled
                        while s > 0 and (best_d[s - 1] > d or (best_d[s - 1] == d and (
                                best_x[s - 1] > ox or (best_x[s - 1] == ox and best_y[s - 1] > oy)))):
                            s -= 1
                        if s >= k:
                            continue
                        for t in range(min(filled, k - 1), s, -1):
                            best_j[t], best_d[t] = best_j[t - 1], best_d[t - 1]
                            best_x[t], best_y[t] = best_x[t - 1], best_y[t - 1]
                        best_j[s], best_d[s], best_x[s], best_y[s] = j, d, ox, oy
                        filled = min(filled + 1, k)
                    for t in range(filled):
                        index[i, t], distance[i, t] = best_j[t], best_d[t]
                    for t in range(filled, k):
                        index[i, t], distance[i, t] = -1, np.inf
    return npairs


def sense(points: np.ndarray, radius: float, k: int, swarm: np.ndarray | None = None, num_swarms: int = 1
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Pairs (P, 2) with ‖p_i − p_j‖ ≤ radius in the same swarm, and index (N, K), distance (N, K)
    of the K nearest of each robot among its swarm.

    Same results as ``neighbors.sense`` (pairs in another order); ``None`` when the points are
    too spread out for the grid. ``swarm`` (N,) defaults to one swarm.
    """
    n = points.shape[0]
    index = np.empty((n, k), np.int64)
    distance = np.empty((n, k))
    if n < 2:
        index.fill(-1)
        distance.fill(np.inf)
        return np.empty((0, 2), np.int64), index, distance
    x = np.ascontiguousarray(points, dtype=np.float64)
    sw = np.zeros(n, np.int64) if swarm is None else np.ascontiguousarray(swarm, dtype=np.int64)
    pairs = np.empty((8 * n, 2), np.int64)
    count = _sense(x, sw, int(num_swarms), float(radius), index, distance, pairs)
    if count < 0:
        return None
    if count > pairs.shape[0]:
        pairs = np.empty((count, 2), np.int64)
        _sense(x, sw, int(num_swarms), float(radius), index, distance, pairs)
    return pairs[:count], index, distance


@jit
def _spacing(pairs, y, r, k_spacing, close, d2_out, penalty):
    """Keep the pairs with ‖y_i − y_j‖ < r; their d² and Σ_j k g⁺² per robot. Returns how many."""
    r2 = r * r
    n = y.shape[0]
    first = np.zeros(n)
    second = np.zeros(n)
    m = 0
    for p in range(pairs.shape[0]):
        i, j = pairs[p, 0], pairs[p, 1]
        d0, d1 = y[i, 0] - y[j, 0], y[i, 1] - y[j, 1]
        d2 = d0 * d0 + d1 * d1
        if d2 < r2:
            close[m, 0], close[m, 1] = i, j
            d2_out[m] = d2
            g = max(r2 - d2, 0.0)
            w = k_spacing * g * g
            first[i] += w
            second[j] += w
            m += 1
    for i in range(n):
        penalty[i] = first[i] + second[i]
    return m


def spacing(pairs: np.ndarray, y: np.ndarray, r: float, k_spacing: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The spacing pairs among ``pairs`` (P, 2) in the region frame y (N, 2): pairs (Q, 2) with
    ‖y_i − y_j‖ < r, their squared distances (Q,), and Σ_j k_ij g_ij⁺² per robot (N,).
    As ``rewards.spacing_penalty`` over the filtered pairs."""
    close = np.empty((pairs.shape[0], 2), np.int64)
    d2 = np.empty(pairs.shape[0])
    penalty = np.empty(y.shape[0])
    m = _spacing(np.ascontiguousarray(pairs, dtype=np.int64), np.ascontiguousarray(y), float(r), float(k_spacing),
                 close, d2, penalty)
    return close[:m], d2[:m], penalty


@jit
def _observations(rel, vel, published, swarm, index, wall_vec, wall_dist, offsets, obs):
    """The paper observation in one pass; ``offsets`` = the layout's field starts (rel_position,
    velocity, region, neighbor_rel_position, neighbor_rel_velocity, neighbor_mask, wall_vector,
    wall_distance)."""
    n, k = index.shape
    npub = published.shape[1]
    o_rel, o_vel, o_pub, o_np, o_nv, o_mask, o_wall, o_wd = (offsets[0], offsets[1], offsets[2], offsets[3],
                                                            offsets[4], offsets[5], offsets[6], offsets[7])
    for i in range(n):
        row = obs[i]
        rx, ry, vx, vy = rel[i, 0], rel[i, 1], vel[i, 0], vel[i, 1]
        row[o_rel], row[o_rel + 1] = rx, ry
        row[o_vel], row[o_vel + 1] = vx, vy
        pub = published[swarm[i]]
        for c in range(npub):
            row[o_pub + c] = pub[c]
        for s in range(k):
            j = index[i, s]
            if j < 0:  # an empty slot reads as zeros, as in the numpy path
                row[o_np + 2 * s], row[o_np + 2 * s + 1] = 0.0, 0.0
                row[o_nv + 2 * s], row[o_nv + 2 * s + 1] = 0.0, 0.0
                row[o_mask + s] = 0.0
            else:
                row[o_np + 2 * s], row[o_np + 2 * s + 1] = rel[j, 0] - rx, rel[j, 1] - ry
                row[o_nv + 2 * s], row[o_nv + 2 * s + 1] = vel[j, 0] - vx, vel[j, 1] - vy
                row[o_mask + s] = 1.0
        row[o_wall], row[o_wall + 1] = wall_vec[i, 0], wall_vec[i, 1]
        row[o_wd] = wall_dist[i]


def observations(rel_position: np.ndarray, velocity: np.ndarray, published: np.ndarray, swarm: np.ndarray,
                 neighbor_index: np.ndarray, wall_vector: np.ndarray, wall_distance: np.ndarray,
                 offsets: np.ndarray, size: int) -> np.ndarray:
    """As :func:`observations.build_observations`: (N, ``size``) float64; ``published`` (K, 13)."""
    n = neighbor_index.shape[0]
    obs = np.empty((n, size))
    _observations(np.ascontiguousarray(rel_position), np.ascontiguousarray(velocity),
                  np.ascontiguousarray(published, dtype=np.float64), np.ascontiguousarray(swarm, dtype=np.int64),
                  np.ascontiguousarray(neighbor_index), np.ascontiguousarray(wall_vector),
                  np.ascontiguousarray(wall_distance), offsets, obs)
    return obs


@jit
def _region_terms(y, a, b, p, factor, k_region, f, penalty):
    n, m = f.shape
    for i in range(n):
        total = 0.0
        for c in range(m):
            # f = factor · (−1 + (y1/a)^p + (y2/b)^p); an infinite scale drops its term (a slab)
            v = -1.0
            if math.isfinite(a[c]):
                v = v + (y[i, 0] / a[c]) ** p[c]
            if math.isfinite(b[c]):
                v = v + (y[i, 1] / b[c]) ** p[c]
            v = factor[c] * v
            f[i, c] = v
            fp = max(v, 0.0)
            total += fp * fp
        penalty[i] = k_region * total


def region_terms(y: np.ndarray, params: tuple[np.ndarray, ...], k_region: float) -> tuple[np.ndarray, np.ndarray]:
    """Constraint values f (N, M) and Σ_l k_l f_l⁺² (N,) at y (N, 2); ``params`` = (a, b, p, factor),
    each (M,), from :meth:`regions.Region.parameters`. As ``Region.values`` and ``rewards.region_penalty``."""
    n, m = y.shape[0], params[0].shape[0]
    f = np.empty((n, m))
    penalty = np.empty(n)
    _region_terms(np.ascontiguousarray(y), *params, float(k_region), f, penalty)
    return f, penalty


@jit
def _wall_vectors(x, lo, hi, max_range, vec, dist):
    for i in range(x.shape[0]):
        best, bx, by = np.inf, 0.0, 0.0
        for w in range(lo.shape[0]):
            # the nearest point of a box is the position clamped into it
            dx = min(max(x[i, 0], lo[w, 0]), hi[w, 0]) - x[i, 0]
            dy = min(max(x[i, 1], lo[w, 1]), hi[w, 1]) - x[i, 1]
            d2 = dx * dx + dy * dy
            if d2 < best:
                best, bx, by = d2, dx, dy
        d = math.sqrt(best)
        if d >= max_range:
            vec[i, 0], vec[i, 1], dist[i] = 0.0, 0.0, max_range
        else:
            vec[i, 0], vec[i, 1], dist[i] = bx, by, d


def wall_vectors(x: np.ndarray, lo: np.ndarray, hi: np.ndarray, max_range: float) -> tuple[np.ndarray, np.ndarray]:
    """As :meth:`physics.World.wall_vectors` for boxes with corners lo (W, 2), hi (W, 2), W ≥ 1."""
    n = x.shape[0]
    vec, dist = np.empty((n, 2)), np.empty(n)
    _wall_vectors(np.ascontiguousarray(x), lo, hi, float(max_range), vec, dist)
    return vec, dist


@jit
def _outside_distances(y, f, B, swarm, kind, size, out):
    for i in range(y.shape[0]):
        worst = f[i, 0]
        for c in range(1, f.shape[1]):
            worst = max(worst, f[i, c])
        if worst <= 0.0:
            out[i] = 0.0
            continue
        y0, y1 = y[i, 0], y[i, 1]
        if kind == 0:  # circle of radius ``size``: the nearest point is along the ray from the centre
            norm = math.sqrt(y0 * y0 + y1 * y1)
            q0, q1 = y0 * (size / norm), y1 * (size / norm)
        elif kind == 1:  # square of half side ``size``, from outside: clamp into it
            q0, q1 = min(max(y0, -size), size), min(max(y1, -size), size)
        else:  # a code of no closed form (regions.CLOSED_FORMS): never a distance
            q0, q1 = math.nan, math.nan
        g0, g1 = y0 - q0, y1 - q1
        sw = swarm[i]
        w0, w1 = B[sw, 0, 0] * g0 + B[sw, 0, 1] * g1, B[sw, 1, 0] * g0 + B[sw, 1, 1] * g1
        out[i] = math.sqrt(w0 * w0 + w1 * w1)


def outside_distances(y: np.ndarray, f: np.ndarray, C_inv: np.ndarray, swarm: np.ndarray, shape: str,
                      size: float) -> np.ndarray:
    """As :func:`metrics.outside_distances` for a circle (``size`` its radius) or a square
    (``size`` its half side), whose nearest boundary points have a closed form; C_inv (K, 2, 2)."""
    from swarm_region_env.regions import CLOSED_FORMS

    if shape not in CLOSED_FORMS:
        raise ValueError(f"shape: {shape!r} has no closed-form nearest point; one of {sorted(CLOSED_FORMS)}")
    out = np.empty(y.shape[0])
    _outside_distances(np.ascontiguousarray(y), np.ascontiguousarray(f), np.ascontiguousarray(C_inv),
                       np.ascontiguousarray(swarm, dtype=np.int64), CLOSED_FORMS[shape], float(size), out)
    return out


@jit
def _schedule(t, times, values, linear, two, three):
    """(v, dv/dt, d²v/dt²) of a knot schedule at time t: :meth:`schedules.Schedule.at` (the same
    operations, powers through pow as Python's ``**``, so the values agree bit for bit). The
    exponents come in as arguments: compiled as constants, LLVM turns pow(x, 2) into x·x, which
    rounds differently from Python's pow in about one case in a thousand."""
    n = times.shape[0]
    if n == 1 or t < times[0]:
        return values[0], 0.0, 0.0
    if t >= times[n - 1]:
        return values[n - 1], 0.0, 0.0
    k = 0
    while k + 1 < n and times[k + 1] <= t:
        k += 1
    width = times[k + 1] - times[k]
    jump = values[k + 1] - values[k]
    tau = (t - times[k]) / width
    if linear:
        p, dp, ddp = tau, 1.0, 0.0
    else:
        p = math.pow(tau, three) * (10.0 - 15.0 * tau + 6.0 * math.pow(tau, two))
        dp = 30.0 * math.pow(tau, two) * math.pow(1.0 - tau, two)
        ddp = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return values[k] + jump * p, jump * dp / width, jump * ddp / math.pow(width, two)


@jit
def _region_states(t, start, velocity, th_t, th_v, th_lin, s1_t, s1_v, s1_lin, s2_t, s2_v, s2_lin,
                   xo, xo_dot, ang, s, s_dot, s_ddot, C, C_dot, C_ddot, C_inv, two, three):
    for i in range(t.shape[0]):
        ti = t[i]
        for d in range(2):
            xo[i, d] = start[d] + velocity[d] * ti
            xo_dot[i, d] = velocity[d]
        th, wd, wdd = _schedule(ti, th_t, th_v, th_lin, two, three)
        ang[i, 0], ang[i, 1], ang[i, 2] = th, wd, wdd
        a = _schedule(ti, s1_t, s1_v, s1_lin, two, three)
        b = _schedule(ti, s2_t, s2_v, s2_lin, two, three)
        s[i, 0], s_dot[i, 0], s_ddot[i, 0] = a[0], a[1], a[2]
        s[i, 1], s_dot[i, 1], s_ddot[i, 1] = b[0], b[1], b[2]
        # motion.frame_matrices, operation by operation
        c, sn = math.cos(th), math.sin(th)
        for j in range(2):
            sj, sdj, sddj = s[i, j], s_dot[i, j], s_ddot[i, j]
            sigma = 1.0 / sj
            sigma_dot = -sdj / math.pow(sj, two)
            sigma_ddot = -sddj / math.pow(sj, two) + 2.0 * math.pow(sdj, two) / math.pow(sj, three)
            for k in range(2):
                if k == 0:
                    r, dr = (c, -sn) if j == 0 else (sn, c)
                else:
                    r, dr = (-sn, -c) if j == 0 else (c, -sn)
                r_dot = wd * dr
                r_ddot = wdd * dr - math.pow(wd, two) * r
                C[i, k, j] = r * sigma
                C_dot[i, k, j] = r_dot * sigma + r * sigma_dot
                C_ddot[i, k, j] = r_ddot * sigma + 2.0 * r_dot * sigma_dot + r * sigma_ddot
        det = C[i, 0, 0] * C[i, 1, 1] - C[i, 0, 1] * C[i, 1, 0]
        C_inv[i, 0, 0], C_inv[i, 0, 1] = C[i, 1, 1] / det, -C[i, 0, 1] / det
        C_inv[i, 1, 0], C_inv[i, 1, 1] = -C[i, 1, 0] / det, C[i, 0, 0] / det


# Columns of the regions' block (K, 31) the kernels return, see motion.RegionStates.from_block:
# x_o 0:2 | ẋ_o 2:4, ẍ_o 4:6, θ, θ̇, θ̈ 6:9, s 9:11, ṡ 11:13, s̈ 13:15 (the published values, in order)
# | C 15:19 | Ċ 19:23 | C̈ 23:27 | C⁻¹ 27:31 (each 2 × 2 row-major)
REGION_BLOCK = 31


@jit
def _region_block(t, start, velocity, th_t, th_v, th_lin, s1_t, s1_v, s1_lin, s2_t, s2_v, s2_lin):
    """The K regions at times t in one (K, 31) block (see REGION_BLOCK), and xo, s, C, C⁻¹ on their own."""
    K = t.shape[0]
    xo, xo_dot, ang = np.empty((K, 2)), np.empty((K, 2)), np.empty((K, 3))
    s, s_dot, s_ddot = np.empty((K, 2)), np.empty((K, 2)), np.empty((K, 2))
    C, C_dot, C_ddot, C_inv = np.empty((K, 2, 2)), np.empty((K, 2, 2)), np.empty((K, 2, 2)), np.empty((K, 2, 2))
    _region_states(t, start, velocity, th_t, th_v, th_lin, s1_t, s1_v, s1_lin, s2_t, s2_v, s2_lin, xo, xo_dot, ang,
                   s, s_dot, s_ddot, C, C_dot, C_ddot, C_inv, 2.0, 3.0)
    block = np.empty((K, REGION_BLOCK))
    for i in range(K):
        block[i, 0], block[i, 1], block[i, 2], block[i, 3], block[i, 4], block[i, 5] = (
            xo[i, 0], xo[i, 1], xo_dot[i, 0], xo_dot[i, 1], 0.0, 0.0)
        block[i, 6], block[i, 7], block[i, 8] = ang[i, 0], ang[i, 1], ang[i, 2]
        block[i, 9], block[i, 10], block[i, 11], block[i, 12] = s[i, 0], s[i, 1], s_dot[i, 0], s_dot[i, 1]
        block[i, 13], block[i, 14] = s_ddot[i, 0], s_ddot[i, 1]
        for m in range(4):
            a, b = m // 2, m % 2
            block[i, 15 + m], block[i, 19 + m] = C[i, a, b], C_dot[i, a, b]
            block[i, 23 + m], block[i, 27 + m] = C_ddot[i, a, b], C_inv[i, a, b]
    return block, xo, s, C, C_inv


def region_states(t: np.ndarray, start: np.ndarray, velocity: np.ndarray, schedules: tuple) -> np.ndarray:
    """As :meth:`motion.RegionMotion.states`, in one pass: the (K, 31) block of REGION_BLOCK;
    ``schedules`` = ((times, values, linear) of θ, s1, s2)."""
    (a, b, c), (d, e, f), (g, h, i) = schedules
    return _region_block(t, start, velocity, a, b, c, d, e, f, g, h, i)[0]


@jit
def _step_metrics(swarm, outside, f, neighbor_distance, pairs, d2, wall_dist, x, xo, forces, t, dt, r, tol,
                  walls, far_side, new_pairs, new_walls, lost, contacts, formation_d2, out):
    """:func:`metrics.step_metrics` in one pass (columns in STEP_KEYS order; sums run in row order);
    the nearest neighbour is column 0 of neighbor_distance (R, K_nb), inf without slots."""
    K = out.shape[0]
    bad = np.zeros(swarm.shape[0], np.bool_)  # out of formation (metrics.out_of_formation)
    for p in range(pairs.shape[0]):
        if d2[p] < formation_d2:
            bad[pairs[p, 0]] = True
            bad[pairs[p, 1]] = True
    formed = np.zeros(K)
    robots, inside, strict, sum_x = np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K)
    max_out, min_near, min_d2 = np.zeros(K), np.full(K, np.inf), np.full(K, np.inf)
    in_walls, before, max_f, sum_f, sum_f2 = np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K), np.zeros(K)
    for i in range(swarm.shape[0]):
        k = swarm[i]
        robots[k] += 1.0
        inside[k] += 1.0 if outside[i] <= tol else 0.0
        formed[k] += 1.0 if not (bad[i] or outside[i] > tol or contacts[i] > 0) else 0.0
        fmax = -np.inf
        for c in range(f.shape[1]):
            fmax = max(fmax, f[i, c])
        strict[k] += 1.0 if fmax <= 0.0 else 0.0
        max_out[k] = max(max_out[k], outside[i])
        min_near[k] = min(min_near[k], neighbor_distance[i, 0] if neighbor_distance.shape[1] else np.inf)
        sum_x[k] += x[i, 0]
        if walls:
            in_walls[k] += 1.0 if wall_dist[i] <= 0.0 else 0.0
            before[k] += 1.0 if x[i, 0] < far_side else 0.0
        u2 = forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]
        u = math.sqrt(u2)
        max_f[k] = max(max_f[k], u)
        sum_f[k] += u
        sum_f2[k] += u2
    for p in range(pairs.shape[0]):
        k = swarm[pairs[p, 0]]
        min_d2[k] = min(min_d2[k], d2[p])
    for k in range(K):
        denom = max(robots[k] + lost[k], 1.0)
        n = max(robots[k], 1.0)
        out[k, 0], out[k, 1], out[k, 2] = t[k], robots[k], lost[k]
        out[k, 3], out[k, 4], out[k, 5] = inside[k] / denom, strict[k] / denom, max_out[k]
        out[k, 6], out[k, 7] = min_near[k], min(math.sqrt(min_d2[k]) / r, 1.0)
        out[k, 8] = in_walls[k]
        out[k, 9] = xo[k, 0] - sum_x[k] / n if robots[k] > 0 else 0.0
        out[k, 10], out[k, 11], out[k, 12] = before[k], max_f[k], sum_f[k] / n
        out[k, 13], out[k, 14], out[k, 15] = sum_f2[k] * dt, new_pairs[k], new_walls[k]
        out[k, 16] = formed[k] / denom


@jit
def semi_implicit_velocity(v, u, beta, dt_m, out):
    """out = v + dt/M · (u − β v), row by row (physics.World.step's update, the same operations)."""
    for i in range(v.shape[0]):
        for d in range(2):
            out[i, d] = v[i, d] + (u[i, d] - beta[i, 0] * v[i, d]) * dt_m[i, 0]


@jit
def track_velocity(v, target, gain, u_max, beta, dt_m, out, force_sum):
    """One physics step of velocity commands: u = gain (v_cmd − v) saturated to ‖u‖ ≤ u_max (added to
    force_sum), then out = v + dt/M (u − β v); as physics._track_velocity, operation by operation."""
    for i in range(v.shape[0]):
        u0 = (target[i, 0] - v[i, 0]) * gain
        u1 = (target[i, 1] - v[i, 1]) * gain
        norm = math.hypot(u0, u1)
        if norm > u_max:
            scale = u_max / norm
            u0 *= scale
            u1 *= scale
        force_sum[i, 0] += u0
        force_sum[i, 1] += u1
        out[i, 0] = v[i, 0] + (u0 - beta[i, 0] * v[i, 0]) * dt_m[i, 0]
        out[i, 1] = v[i, 1] + (u1 - beta[i, 0] * v[i, 1]) * dt_m[i, 0]


@jit
def _observe_pass(native, robot_native, offsets, swarm, num_swarms, xo, C, C_inv, a, b, p, factor, k_region,
                  radius, k, spacing_r, k_spacing, spacing_from_sensed, outside_kind, outside_size, lo, hi,
                  wall_range):
    """The whole observation pass of :meth:`snapshot.Observer.take` in one call, from pymunk's body records.

    ``native`` (B, 4): position and velocity of every body in pymunk's order; ``robot_native`` (R,)
    the record of each row; ``offsets`` (K, 2) each swarm's place in the space (subtracted when
    K > 1, as :meth:`physics.World.read`). The pieces are the kernels above, in the same order.
    ``spacing_from_sensed`` False leaves the spacing pairs to the caller (they need a wider
    search than sensing); ``outside_kind`` −1 leaves the outside distances to the caller (a
    region without a closed form). Returns the snapshot's arrays, then a status: −1, or the
    first row whose state is not finite (nothing else is then filled), or −2 when the grid was
    too sparse and the caller must sense (the rest is filled).
    """
    n = robot_native.shape[0]
    x, v = np.empty((n, 2)), np.empty((n, 2))
    rel, y = np.empty((n, 2)), np.empty((n, 2))
    m = a.shape[0]
    f, region_pen = np.empty((n, m)), np.empty(n)
    index, distance = np.empty((n, k), np.int64), np.empty((n, k))
    outside, wall_vec, wall_dist = np.empty(n), np.empty((n, 2)), np.empty(n)
    spacing_pen = np.zeros(n)
    status = -1
    shift = num_swarms > 1
    for i in range(n):
        q = robot_native[i]
        x0, x1 = native[q, 0], native[q, 1]
        if shift:
            x0 -= offsets[swarm[i], 0]
            x1 -= offsets[swarm[i], 1]
        x[i, 0], x[i, 1], v[i, 0], v[i, 1] = x0, x1, native[q, 2], native[q, 3]
        if status < 0 and not (math.isfinite(x0) and math.isfinite(x1) and math.isfinite(native[q, 2])
                               and math.isfinite(native[q, 3])):
            status = i
    pairs = np.empty((8 * n, 2), np.int64)
    if status >= 0:
        return (x, v, rel, y, f, region_pen, index, distance, pairs[:0], np.empty(0), spacing_pen, outside, wall_vec,
                wall_dist, pairs[:0], status)
    for i in range(n):
        sw = swarm[i]
        r0, r1 = x[i, 0] - xo[sw, 0], x[i, 1] - xo[sw, 1]
        rel[i, 0], rel[i, 1] = r0, r1
        # y = C (x − x_o), summed in the order of numpy's einsum (no fused multiply-add)
        y[i, 0] = C[sw, 0, 0] * r0 + C[sw, 0, 1] * r1
        y[i, 1] = C[sw, 1, 0] * r0 + C[sw, 1, 1] * r1
    _region_terms(y, a, b, p, factor, k_region, f, region_pen)
    count = 0
    if n < 2:
        index.fill(-1)
        distance.fill(np.inf)
    else:
        count = _sense(x, swarm, num_swarms, radius, index, distance, pairs)
        if count > pairs.shape[0]:
            pairs = np.empty((count, 2), np.int64)
            _sense(x, swarm, num_swarms, radius, index, distance, pairs)
        if count < 0:
            status, count = -2, 0
    sensed = pairs[:count]
    close, d2 = np.empty((count, 2), np.int64), np.empty(count)
    kept = 0
    if spacing_from_sensed and status == -1:
        kept = _spacing(sensed, y, spacing_r, k_spacing, close, d2, spacing_pen)
    if outside_kind >= 0:
        _outside_distances(y, f, C_inv, swarm, outside_kind, outside_size, outside)
    _wall_vectors(x, lo, hi, wall_range, wall_vec, wall_dist)
    return (x, v, rel, y, f, region_pen, index, distance, close[:kept], d2[:kept], spacing_pen, outside, wall_vec,
            wall_dist, sensed, status)


@jit
def force_command(a, factor, u_max):
    """:func:`actions.force_command` in one pass: forces (n, 2) and the first non-finite row (−1 if none)."""
    n = a.shape[0]
    u = np.empty((n, 2))
    for i in range(n):
        if not (math.isfinite(a[i, 0]) and math.isfinite(a[i, 1])):
            return u, i
    for i in range(n):
        u0, u1 = a[i, 0], a[i, 1]
        if factor != 1.0:
            u0, u1 = u0 * factor, u1 * factor
        norm = math.hypot(u0, u1)
        if norm > u_max:
            scale = u_max / norm
            u0, u1 = u0 * scale, u1 * scale
        u[i, 0], u[i, 1] = u0, u1
    return u, -1


@jit
def paper_reward(region, spacing, forces, contacts_robot, contacts_wall, w_region, w_spacing, w_effort, w_collision,
                 dt):
    """:func:`rewards.reward` row by row, the same operations in the same order."""
    n = region.shape[0]
    out = np.empty(n)
    for i in range(n):
        effort = forces[i, 0] * forces[i, 0] + forces[i, 1] * forces[i, 1]
        contacts = contacts_robot[i] + contacts_wall[i]
        cost = w_region * region[i] + w_spacing * spacing[i] + w_effort * effort + w_collision * contacts
        out[i] = -dt * cost
    return out


@jit
def _take(t, native, robot_native, offsets, swarm, lo, hi, start, velocity, th_t, th_v, th_lin, s1_t, s1_v, s1_lin,
          s2_t, s2_v, s2_lin, a, b, p, factor, k_region, radius, k, spacing_r, k_spacing, outside_kind, outside_size,
          wall_range, obs_offsets, obs_size):
    """The regions' states at times t (K,) (:func:`region_states`) and then the observation pass
    (:func:`_observe_pass`), in one call; returns (the regions' block, the pass, whether the spacing
    pairs are within the sensed ones, the paper observation (R, obs_size) by :func:`_observations`
    with field starts ``obs_offsets``, or (0, 0) when ``obs_offsets`` is empty or the pass did not
    finish its neighbour table)."""
    block, xo, s, C, C_inv = _region_block(t, start, velocity, th_t, th_v, th_lin, s1_t, s1_v, s1_lin, s2_t, s2_v,
                                           s2_lin)
    s_max = -np.inf
    for i in range(s.shape[0]):
        s_max = max(s_max, s[i, 0], s[i, 1])
    # ‖y_i − y_j‖ < r implies ‖x_i − x_j‖ < r·max(s): the sensed pairs then hold every spacing pair
    in_sensed = spacing_r * s_max < radius
    out = _observe_pass(native, robot_native, offsets, swarm, t.shape[0], xo, C, C_inv, a, b, p, factor, k_region,
                        radius, k, spacing_r, k_spacing, in_sensed, outside_kind, outside_size, lo, hi, wall_range)
    if obs_offsets.shape[0] == 0 or out[15] != -1:  # out[15]: the pass's status
        return block, out, in_sensed, np.empty((0, 0))
    obs = np.empty((robot_native.shape[0], obs_size))
    _observations(out[2], out[1], block[:, 2:15], swarm, out[6], out[12], out[13], obs_offsets, obs)
    return block, out, in_sensed, obs


@jit
def tick(steps, done, t0, dt, max_steps):
    """:meth:`backend.NumpyBackend.tick` in one pass (t0 + steps·dt as numpy computes it)."""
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
    """:meth:`backend.NumpyBackend.account` in one pass."""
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
def learner_observations(y, v, rel, xo_dot, C, C_dot, s, s_dot, theta_dot, swarm, outside, neighbors, wall_vec,
                         wall_dist, cos_th, sin_th, extent, velocity_scale, spacing_r, wall_range, offsets, lo, hi):
    """:meth:`interfaces.learner.LearnerInterface.observe` in one pass, the same operations in the
    same order (ẏ summed as numpy's einsum, the clip as numpy's); cos_th, sin_th (R,) of each
    row's region angle; offsets the layout's field starts; lo, hi (D,) the clip bounds."""
    n, k = neighbors.shape
    D = lo.shape[0]
    o_pos, o_vel, o_out, o_phase, o_np, o_nv, o_mask, o_wall, o_wd = (offsets[0], offsets[1], offsets[2], offsets[3],
                                                                      offsets[4], offsets[5], offsets[6], offsets[7],
                                                                      offsets[8])
    yd = np.empty((n, 2))
    for i in range(n):
        sw = swarm[i]
        d0, d1 = v[i, 0] - xo_dot[sw, 0], v[i, 1] - xo_dot[sw, 1]
        r0, r1 = rel[i, 0], rel[i, 1]
        yd[i, 0] = (C_dot[sw, 0, 0] * r0 + C_dot[sw, 0, 1] * r1) + (C[sw, 0, 0] * d0 + C[sw, 0, 1] * d1)
        yd[i, 1] = (C_dot[sw, 1, 0] * r0 + C_dot[sw, 1, 1] * r1) + (C[sw, 1, 0] * d0 + C[sw, 1, 1] * d1)
    obs = np.zeros((n, D))
    for i in range(n):
        sw = swarm[i]
        row = obs[i]
        row[o_pos], row[o_pos + 1] = y[i, 0] / extent, y[i, 1] / extent
        row[o_vel], row[o_vel + 1] = yd[i, 0] / velocity_scale, yd[i, 1] / velocity_scale
        row[o_out] = outside[i] / (spacing_r * ((s[sw, 0] + s[sw, 1]) / 2.0))
        row[o_phase], row[o_phase + 1] = s[sw, 0], s[sw, 1]
        row[o_phase + 2], row[o_phase + 3], row[o_phase + 4] = s_dot[sw, 0], s_dot[sw, 1], theta_dot[sw]
        for q in range(k):
            j = neighbors[i, q]
            if j < 0:
                j = i  # an empty slot reads as zeros (its own offset), as in the numpy path
            row[o_np + 2 * q] = (y[j, 0] - y[i, 0]) / spacing_r
            row[o_np + 2 * q + 1] = (y[j, 1] - y[i, 1]) / spacing_r
            row[o_nv + 2 * q] = (yd[j, 0] - yd[i, 0]) / velocity_scale
            row[o_nv + 2 * q + 1] = (yd[j, 1] - yd[i, 1]) / velocity_scale
            row[o_mask + q] = 1.0 if neighbors[i, q] >= 0 else 0.0
        w0, w1 = wall_vec[i, 0] / wall_range, wall_vec[i, 1] / wall_range
        c, sn = cos_th[i], sin_th[i]
        row[o_wall], row[o_wall + 1] = c * w0 + sn * w1, -sn * w0 + c * w1
        row[o_wd] = wall_dist[i] / wall_range
        for d in range(D):  # numpy's clip: maximum, then minimum
            x = row[d]
            x = x if x >= lo[d] else lo[d]
            row[d] = x if x <= hi[d] else hi[d]
    return obs


@jit
def flow_velocity_targets(a, xo_dot, C_inv, C_dot, rel, swarm, cos_th, sin_th):
    """:func:`actions.to_command` for ``flow_velocity`` in one pass: ẋ_o − C⁻¹Ċ (x − x_o) + Rᵀ a, the
    products summed as numpy's einsum; a (R, 2) already scaled to m/s, cos_th, sin_th (R,)."""
    K, n = xo_dot.shape[0], a.shape[0]
    A = np.empty((K, 2, 2))
    for k in range(K):
        for i in range(2):
            for j in range(2):
                A[k, i, j] = C_inv[k, i, 0] * C_dot[k, 0, j] + C_inv[k, i, 1] * C_dot[k, 1, j]
    out = np.empty((n, 2))
    for i in range(n):
        k = swarm[i]
        r0, r1 = rel[i, 0], rel[i, 1]
        c, s = cos_th[i], sin_th[i]
        out[i, 0] = (xo_dot[k, 0] - (A[k, 0, 0] * r0 + A[k, 0, 1] * r1)) + (c * a[i, 0] + -s * a[i, 1])
        out[i, 1] = (xo_dot[k, 1] - (A[k, 1, 0] * r0 + A[k, 1, 1] * r1)) + (s * a[i, 0] + c * a[i, 1])
    return out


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
