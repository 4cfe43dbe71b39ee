"""The regions: constraint terms, outside distances, the schedules and the regions' states (the block)."""

from __future__ import annotations

import math

import numpy as np

from swarm_region_env.kernels._jit import jit


@jit
def _axis_power(v, scale, p):
    """(v/scale)^p; 0 for an infinite scale (a slab's missing axis)."""
    return (v / scale) ** p if math.isfinite(scale) else 0.0


@jit
def _axis_derivatives(v, scale, p):
    """The first two derivatives of (v/scale)^p in v; zeros for an infinite scale."""
    if not math.isfinite(scale):
        return 0.0, 0.0
    sp = scale**p
    return p * v ** (p - 1) / sp, p * (p - 1) * v ** (p - 2) / sp


@jit
def constraint_value(y0, y1, a, b, p, factor):
    """One constraint f_l = factor · (−1 + (y1/a)^p + (y2/b)^p) at the region-frame point (y0, y1): the
    package's one implementation of f_l (the step's region terms, :meth:`regions.Region.values` and, through
    :func:`constraint`, the controller's pass); an infinite scale drops its axis (a slab)."""
    return factor * (-1.0 + _axis_power(y0, a, p) + _axis_power(y1, b, p))


@jit
def constraint(y0, y1, a, b, p, factor):
    """f_l (:func:`constraint_value`) with its gradient (g0, g1) and its Hessian's diagonal (h0, h1) (the
    off-diagonal is 0)."""
    g0, h0 = _axis_derivatives(y0, a, p)
    g1, h1 = _axis_derivatives(y1, b, p)
    return constraint_value(y0, y1, a, b, p, factor), factor * g0, factor * g1, factor * h0, factor * h1


@jit
def _region_terms(y, a, b, p, factor, k_region, f, penalty):
    n, m = f.shape
    for i in range(n):
        total = 0.0
        for c in range(m):
            v = constraint_value(y[i, 0], y[i, 1], a[c], b[c], p[c], factor[c])
            f[i, c] = v
            fp = max(v, 0.0)
            total += fp * fp
        penalty[i] = k_region * total


@jit
def _constraint_derivatives(y, a, b, p, factor, f, grad, hess):
    for i in range(y.shape[0]):
        for c in range(a.shape[0]):
            f[i, c], grad[i, c, 0], grad[i, c, 1], hess[i, c, 0, 0], hess[i, c, 1, 1] = constraint(
                y[i, 0], y[i, 1], a[c], b[c], p[c], factor[c])


def constraint_derivatives(y: np.ndarray, params: tuple[np.ndarray, ...]
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """f (N, M), ∇f (N, M, 2) and ∇²f (N, M, 2, 2) at region-frame positions y (N, 2); ``params`` = (a, b, p,
    factor), each (M,), from :meth:`regions.Region.parameters`."""
    n, m = y.shape[0], params[0].shape[0]
    f, grad, hess = np.empty((n, m)), np.empty((n, m, 2)), np.zeros((n, m, 2, 2))
    _constraint_derivatives(np.ascontiguousarray(y, dtype=float), *params, f, grad, hess)
    return f, grad, hess


def region_terms(y: np.ndarray, params: tuple[np.ndarray, ...], k_region: float) -> tuple[np.ndarray, np.ndarray]:
    """Constraint values f (N, M) and Σ_l k_l f_l⁺² (N,) at y (N, 2); ``params`` = (a, b, p, factor),
    each (M,), from :meth:`regions.Region.parameters`. As ``Region.values`` and tests/oracles.py's
    ``region_terms``."""
    n, m = y.shape[0], params[0].shape[0]
    f = np.empty((n, m))
    penalty = np.empty(n)
    _region_terms(np.ascontiguousarray(y, dtype=float), *params, float(k_region), f, penalty)
    return f, penalty


# The shapes whose nearest boundary point has a closed form, and their codes here (every other shape takes
# the polyline path of regions.Region, code -1).
CLOSED_FORMS = {"circle": 0, "square": 1}


@jit
def _nearest_point(y0, y1, kind, size):
    """The nearest boundary point of the region-frame point (y0, y1), inside or outside, of a shape of
    :data:`CLOSED_FORMS` (``kind``): a circle of radius ``size``, a square of half side ``size``."""
    if kind == 0:  # along the ray from the centre; from the centre itself every boundary point is nearest
        norm = math.sqrt(y0 * y0 + y1 * y1)
        if norm > 0.0:
            return y0 * (size / norm), y1 * (size / norm)
        return size, 0.0
    if kind == 1:
        if abs(y0) < size and abs(y1) < size:  # inside: the coordinate with the smaller gap to its side
            if abs(y1) > abs(y0):
                return y0, (size if y1 >= 0.0 else -size)
            return (size if y0 >= 0.0 else -size), y1
        return min(max(y0, -size), size), min(max(y1, -size), size)  # outside (or on it): clamp into it
    return math.nan, math.nan  # a code of no closed form: never a point


@jit
def _nearest_points(y, kind, size, out):
    for i in range(y.shape[0]):
        out[i, 0], out[i, 1] = _nearest_point(y[i, 0], y[i, 1], kind, size)


def nearest_points(y: np.ndarray, shape: str, size: float) -> np.ndarray:
    """The nearest boundary point (N, 2) to each region-frame point y (N, 2), inside or outside, of a
    circle (``size`` its radius) or a square (``size`` its half side), m: the package's one closed form of
    it (:meth:`regions.Region.nearest_boundary_points`, and the outside distance below)."""
    out = np.empty((y.shape[0], 2))
    _nearest_points(np.ascontiguousarray(y, dtype=float), _closed_form(shape), float(size), out)
    return out


def _closed_form(shape: str) -> int:
    if shape not in CLOSED_FORMS:
        raise ValueError(f"shape: {shape!r} has no closed-form nearest point; one of {sorted(CLOSED_FORMS)}")
    return CLOSED_FORMS[shape]


@jit
def _outside_distances(y, f, B, swarm, kind, size, out):
    for i in range(y.shape[0]):
        worst = f[i, 0]
        for c in range(1, f.shape[1]):
            worst = max(worst, f[i, c])
        if worst <= 0.0:
            out[i] = 0.0
            continue
        q0, q1 = _nearest_point(y[i, 0], y[i, 1], kind, size)
        g0, g1 = y[i, 0] - q0, y[i, 1] - q1
        sw = swarm[i]
        w0, w1 = B[sw, 0, 0] * g0 + B[sw, 0, 1] * g1, B[sw, 1, 0] * g0 + B[sw, 1, 1] * g1
        out[i] = math.sqrt(w0 * w0 + w1 * w1)


def outside_distances(y: np.ndarray, f: np.ndarray, C_inv: np.ndarray, swarm: np.ndarray, shape: str,
                      size: float) -> np.ndarray:
    """As :func:`metrics.outside_distances` for a circle (``size`` its radius) or a square
    (``size`` its half side), whose nearest boundary points have a closed form; C_inv (K, 2, 2)."""
    kind = _closed_form(shape)
    out = np.empty(y.shape[0])
    _outside_distances(np.ascontiguousarray(y), np.ascontiguousarray(f), np.ascontiguousarray(C_inv),
                       np.ascontiguousarray(swarm, dtype=np.int64), kind, float(size), out)
    return out


@jit
def schedule_at(t, schedule, two, three):
    """(v, dv/dt, d²v/dt²) at time t of a knot schedule (times, values, linear), the package's one schedule evaluation
    (:meth:`schedules.Schedule.at` calls it): powers through pow, as Python's ``**`` and numpy's
    ``float_power`` round (tests/oracles.py's reference agrees bit for bit). The exponents come in as
    arguments: compiled as constants, LLVM turns pow(x, 2) into x·x, which rounds differently from
    pow in about one case in a thousand."""
    times, values, linear = schedule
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
def _frame(angle, scale, out, two, three):
    """C = R S with S = diag(1/s), Ċ and C̈ of one region (``out`` = (C, Ċ, C̈), each (2, 2), written) from
    ``angle`` = (θ, θ̇, θ̈) and ``scale`` = (s, ṡ, s̈) (each (2,)): C_kj = R_kj σ_j with σ = 1/s;
    dR/dθ = [[−sin, cos], [−cos, −sin]], d²R/dθ² = −R."""
    th, wd, wdd = angle
    s, s_dot, s_ddot = scale
    C, C_dot, C_ddot = out
    c, sn = math.cos(th), math.sin(th)
    for j in range(2):
        sj, sdj, sddj = s[j], s_dot[j], s_ddot[j]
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
            C[k, j] = r * sigma
            C_dot[k, j] = r_dot * sigma + r * sigma_dot
            C_ddot[k, j] = r_ddot * sigma + 2.0 * r_dot * sigma_dot + r * sigma_ddot


@jit
def frame(theta, theta_dot, theta_ddot, s, s_dot, s_ddot, two, three):
    """C, Ċ, C̈ (each (2, 2)) of one region: :func:`_frame`, what :func:`_region_states` computes per region
    (``two``, ``three``: 2.0 and 3.0, passed so that LLVM keeps the powers as the other kernels do)."""
    C, C_dot, C_ddot = np.empty((2, 2)), np.empty((2, 2)), np.empty((2, 2))
    _frame((theta, theta_dot, theta_ddot), (s, s_dot, s_ddot), (C, C_dot, C_ddot), two, three)
    return C, C_dot, C_ddot


# _region_states' outputs, one tuple read by compile-time indices (as kernels/metrics.py explains)
STATE_ARRAYS = ("xo", "xo_dot", "angle", "s", "s_dot", "s_ddot", "C", "C_dot", "C_ddot", "C_inv")
R_XO, R_XO_DOT, R_ANGLE, R_S, R_S_DOT, R_S_DDOT, R_C, R_C_DOT, R_C_DDOT, R_C_INV = range(len(STATE_ARRAYS))


@jit
def _region_states(t, path, schedules, states, two, three):
    """The K regions at times t (K,) into ``states`` (:data:`STATE_ARRAYS`); ``path`` = (start, velocity) of
    x_o, ``schedules`` = ((times, values, linear) of θ, s1, s2); two and three are 2.0 and 3.0 (the ramps')."""
    start, velocity = path[0], path[1]
    theta, s1, s2 = schedules[0], schedules[1], schedules[2]
    xo, xo_dot, ang, s, s_dot = states[R_XO], states[R_XO_DOT], states[R_ANGLE], states[R_S], states[R_S_DOT]
    s_ddot, C, C_dot, C_ddot, C_inv = (states[R_S_DDOT], states[R_C], states[R_C_DOT], states[R_C_DDOT],
                                       states[R_C_INV])
    for i in range(t.shape[0]):
        ti = t[i]
        for d in range(2):
            xo[i, d] = start[d] + velocity[d] * ti
            xo_dot[i, d] = velocity[d]
        th, wd, wdd = schedule_at(ti, theta, two, three)
        ang[i, 0], ang[i, 1], ang[i, 2] = th, wd, wdd
        a = schedule_at(ti, s1, two, three)
        b = schedule_at(ti, s2, two, three)
        s[i, 0], s_dot[i, 0], s_ddot[i, 0] = a[0], a[1], a[2]
        s[i, 1], s_dot[i, 1], s_ddot[i, 1] = b[0], b[1], b[2]
        _frame((th, wd, wdd), (s[i], s_dot[i], s_ddot[i]), (C[i], C_dot[i], C_ddot[i]), two, three)
        det = C[i, 0, 0] * C[i, 1, 1] - C[i, 0, 1] * C[i, 1, 0]
        C_inv[i, 0, 0], C_inv[i, 0, 1] = C[i, 1, 1] / det, -C[i, 0, 1] / det
        C_inv[i, 1, 0], C_inv[i, 1, 1] = -C[i, 1, 0] / det, C[i, 0, 0] / det


# Columns of the regions' block (K, 31) the kernels return, see motion.RegionStates.from_block:
# x_o 0:2 | ẋ_o 2:4, ẍ_o 4:6, θ, θ̇, θ̈ 6:9, s 9:11, ṡ 11:13, s̈ 13:15 (the published values, in order)
# | C 15:19 | Ċ 19:23 | C̈ 23:27 | C⁻¹ 27:31 (each 2 × 2 row-major)
REGION_BLOCK = 31
PUBLISHED_FIRST, PUBLISHED_END = 2, 15  # the published values' columns (motion.PUBLISHED_FIELDS)


@jit
def _region_block(t, start, velocity, theta, s1, s2):
    """The K regions at times t in one (K, 31) block (see REGION_BLOCK), and xo, s, C, C⁻¹ on their own;
    ``theta``, ``s1``, ``s2``: (times, values, linear) of each schedule."""
    K = t.shape[0]
    xo, xo_dot, ang = np.empty((K, 2)), np.empty((K, 2)), np.empty((K, 3))
    s, s_dot, s_ddot = np.empty((K, 2)), np.empty((K, 2)), np.empty((K, 2))
    C, C_dot, C_ddot, C_inv = np.empty((K, 2, 2)), np.empty((K, 2, 2)), np.empty((K, 2, 2)), np.empty((K, 2, 2))
    _region_states(t, (start, velocity), (theta, s1, s2), (xo, xo_dot, ang, s, s_dot, s_ddot, C, C_dot, C_ddot, C_inv),
                   2.0, 3.0)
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
    return _region_block(t, start, velocity, *schedules)[0]
