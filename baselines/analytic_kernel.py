"""Eq. 8–16 of the adaptive controller as one compiled (numba) pass over the robots.

Robot by robot: region terms from the constraints' parameters (:func:`kernels.constraint`, the
package's one f_l; their Hessians are diagonal), spacing terms from the K neighbour slots of the
observation. ``tests/oracles.py`` holds the readable numpy reference (``control_terms``) the tests
hold this to.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from swarm_region_env.kernels import constraint, jit
from swarm_region_env.observations import observation_layout


class RegionFrame(NamedTuple):
    """The region's frame at a control step (2×2 each): C = RS, Ċ, A = C⁻¹Ċ, B = C⁻¹, Ȧ, Ḃ; and ẋ_o, ẍ_o (2,)."""

    C: np.ndarray
    C_dot: np.ndarray
    A: np.ndarray
    B: np.ndarray
    A_dot: np.ndarray
    B_dot: np.ndarray
    xo_dot: np.ndarray
    xo_ddot: np.ndarray


class RegionShape(NamedTuple):
    """The region's constraints (Region.parameters): per constraint the axes a, b, the power p and the factor."""

    a: np.ndarray
    b: np.ndarray
    p: np.ndarray
    factor: np.ndarray


class ControlGains(NamedTuple):
    """The controller's published gains (eq. 8–16), the spacing radius r (m), and where the paper observation
    holds its K neighbour slots (``slots``, their relative positions from ``neighbors_at``)."""

    alpha: float
    gamma: float
    K_s: float
    k_p: float
    r: float
    k_region: float
    k_spacing: float
    slots: int
    neighbors_at: int


@jit
def _control(obs, theta_hat, frame, shape, gains, out):
    """Eq. 8–16 for every row of ``obs`` into ``out`` (5, N, 2): u, s, Δε, ẋ_r, ẍ_r; ``frame`` a
    :class:`RegionFrame`, ``shape`` a :class:`RegionShape`, ``gains`` :class:`ControlGains`."""
    C, Cd, A, B, Ad, Bd = frame.C, frame.C_dot, frame.A, frame.B, frame.A_dot, frame.B_dot
    xo_dot, xo_ddot = frame.xo_dot, frame.xo_ddot
    a, b, p, factor = shape.a, shape.b, shape.p, shape.factor
    alpha, gamma, K_s, k_p = gains.alpha, gains.gamma, gains.K_s, gains.k_p
    r, k_region, k_spacing = gains.r, gains.k_region, gains.k_spacing
    k, o_np = gains.slots, gains.neighbors_at
    n = obs.shape[0]
    o_nv, o_mask = o_np + 2 * k, o_np + 4 * k
    for i in range(n):
        dx0, dx1 = obs[i, 0], obs[i, 1]
        xd0, xd1 = obs[i, 2], obs[i, 3]
        dxd0, dxd1 = xd0 - xo_dot[0], xd1 - xo_dot[1]
        y = (C[0, 0] * dx0 + C[0, 1] * dx1, C[1, 0] * dx0 + C[1, 1] * dx1)
        yd = (Cd[0, 0] * dx0 + Cd[0, 1] * dx1 + C[0, 0] * dxd0 + C[0, 1] * dxd1,
              Cd[1, 0] * dx0 + Cd[1, 1] * dx1 + C[1, 0] * dxd0 + C[1, 1] * dxd1)
        xi0 = xi1 = xid0 = xid1 = 0.0
        for c in range(a.shape[0]):
            f, g0, g1, h0, h1 = constraint(y[0], y[1], a[c], b[c], p[c], factor[c])
            fp = max(f, 0.0)
            act = 1.0 if f > 0.0 else 0.0
            g_yd = g0 * yd[0] + g1 * yd[1]
            xi0 += k_region * fp * g0
            xi1 += k_region * fp * g1
            xid0 += k_region * (fp * h0 * yd[0] + g0 * act * g_yd)
            xid1 += k_region * (fp * h1 * yd[1] + g1 * act * g_yd)
        rho0 = rho1 = rhod0 = rhod1 = 0.0
        for s in range(k):
            if obs[i, o_mask + s] <= 0.5:
                continue
            rp0, rp1 = obs[i, o_np + 2 * s], obs[i, o_np + 2 * s + 1]
            rv0, rv1 = obs[i, o_nv + 2 * s], obs[i, o_nv + 2 * s + 1]
            dy0, dy1 = -(C[0, 0] * rp0 + C[0, 1] * rp1), -(C[1, 0] * rp0 + C[1, 1] * rp1)
            dyd0 = -(Cd[0, 0] * rp0 + Cd[0, 1] * rp1 + C[0, 0] * rv0 + C[0, 1] * rv1)
            dyd1 = -(Cd[1, 0] * rp0 + Cd[1, 1] * rp1 + C[1, 0] * rv0 + C[1, 1] * rv1)
            gap = r * r - (dy0 * dy0 + dy1 * dy1)
            if gap <= 0.0:
                continue
            w = 4.0 * (dy0 * dyd0 + dy1 * dyd1)
            rho0 += k_spacing * gap * (-2.0 * dy0)
            rho1 += k_spacing * gap * (-2.0 * dy1)
            rhod0 += k_spacing * (w * dy0 - 2.0 * gap * dyd0)
            rhod1 += k_spacing * (w * dy1 - 2.0 * gap * dyd1)
        de0, de1 = alpha * xi0 + gamma * rho0, alpha * xi1 + gamma * rho1
        ded0, ded1 = alpha * xid0 + gamma * rhod0, alpha * xid1 + gamma * rhod1
        xr0 = xo_dot[0] - (A[0, 0] * dx0 + A[0, 1] * dx1) - (B[0, 0] * de0 + B[0, 1] * de1)
        xr1 = xo_dot[1] - (A[1, 0] * dx0 + A[1, 1] * dx1) - (B[1, 0] * de0 + B[1, 1] * de1)
        xrr0 = (xo_ddot[0] - (Ad[0, 0] * dx0 + Ad[0, 1] * dx1) - (A[0, 0] * dxd0 + A[0, 1] * dxd1)
                - (Bd[0, 0] * de0 + Bd[0, 1] * de1) - (B[0, 0] * ded0 + B[0, 1] * ded1))
        xrr1 = (xo_ddot[1] - (Ad[1, 0] * dx0 + Ad[1, 1] * dx1) - (A[1, 0] * dxd0 + A[1, 1] * dxd1)
                - (Bd[1, 0] * de0 + Bd[1, 1] * de1) - (B[1, 0] * ded0 + B[1, 1] * ded1))
        s0, s1 = xd0 - xr0, xd1 - xr1
        m_hat, b_hat = theta_hat[i, 0], theta_hat[i, 1]
        # the Δε term is Cᵀ Δε (row vector times C, as in the reference)
        out[0, i, 0] = -K_s * s0 - k_p * (de0 * C[0, 0] + de1 * C[1, 0]) + m_hat * xrr0 + b_hat * xr0
        out[0, i, 1] = -K_s * s1 - k_p * (de0 * C[0, 1] + de1 * C[1, 1]) + m_hat * xrr1 + b_hat * xr1
        out[1, i, 0], out[1, i, 1] = s0, s1
        out[2, i, 0], out[2, i, 1] = de0, de1
        out[3, i, 0], out[3, i, 1] = xr0, xr1
        out[4, i, 0], out[4, i, 1] = xrr0, xrr1


def control_arrays(obs: np.ndarray, theta_hat: np.ndarray, frame: RegionFrame, shape: RegionShape,
                   gains: ControlGains) -> np.ndarray:
    """(5, N, 2): u, s, Δε, ẋ_r, ẍ_r of paper observations ``obs`` (N, D) and estimates ``theta_hat`` (N, 2)."""
    out = np.empty((5, obs.shape[0], 2))
    frame = RegionFrame(*(np.ascontiguousarray(m, dtype=np.float64) for m in frame))
    _control(np.ascontiguousarray(obs, dtype=np.float64), np.ascontiguousarray(theta_hat), frame, shape, gains, out)
    return out


def control_gains(gains, r: float, k_region: float, k_spacing: float, k: int) -> ControlGains:
    """The :class:`ControlGains` of a scenario's ``ControllerConfig`` and constants, for K neighbour slots."""
    return ControlGains(float(gains.alpha), float(gains.gamma), float(gains.K_s), float(gains.k_p), float(r),
                        float(k_region), float(k_spacing), int(k),
                        int(observation_layout(k)["neighbor_rel_position"][0].start))
