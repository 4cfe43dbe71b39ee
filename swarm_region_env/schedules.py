"""Piecewise time schedules with analytic first and second derivatives.

A schedule is a list of knots ``(t_k, v_k)``: the value holds before the first and
after the last knot and ramps between consecutive knots. The paper gives only the
end points of each ramp; the default ramp is a C² quintic smoothstep (zero first and
second derivative at both ends), so the controller's reference acceleration stays
continuous. ``"linear"`` is the paper-literal ramp, whose derivative jumps at the knots.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import Literal

import numpy as np

RampKind = Literal["quintic", "linear"]
RAMPS: tuple[str, ...] = ("quintic", "linear")


def _ramp(tau: np.ndarray, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ramp shape p(τ) on τ ∈ [0, 1] with p' and p'' (derivatives in τ)."""
    if kind == "quintic":
        p = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
        dp = 30.0 * tau**2 * (1.0 - tau) ** 2
        ddp = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
        return p, dp, ddp
    if kind == "linear":
        return tau, np.ones_like(tau), np.zeros_like(tau)
    raise ValueError(f"ramp must be one of {RAMPS}, got {kind!r}")


@dataclass(frozen=True)
class Schedule:
    """Scalar schedule v(t) given by knots; evaluates value and its time derivatives.

    Attributes:
        times: knot times in s, strictly increasing, shape (K,).
        values: knot values, shape (K,), in the unit of the scheduled quantity.
        ramp: ``"quintic"`` (C², default) or ``"linear"`` (paper-literal).
    """

    times: tuple[float, ...]
    values: tuple[float, ...]
    ramp: RampKind = "quintic"

    def __post_init__(self) -> None:
        if len(self.times) != len(self.values) or len(self.times) == 0:
            raise ValueError("schedule needs as many times as values, at least one knot")
        if np.any(np.diff(self.times) <= 0):
            raise ValueError(f"schedule knot times must increase strictly, got {self.times}")
        _ramp(np.zeros(1), self.ramp)

    @classmethod
    def constant(cls, value: float) -> Schedule:
        return cls((0.0,), (float(value),))

    @classmethod
    def from_knots(cls, knots: list[tuple[float, float]], ramp: RampKind = "quintic") -> Schedule:
        times, values = zip(*knots, strict=True) if knots else ((), ())
        return cls(tuple(map(float, times)), tuple(map(float, values)), ramp)

    def at(self, t: float) -> tuple[float, float, float]:
        """(v, dv/dt, d²v/dt²) at one time t (s): the per-step path, in plain floats."""
        times, values = self.times, self.values
        if len(times) == 1 or t < times[0]:
            return values[0], 0.0, 0.0
        if t >= times[-1]:
            return values[-1], 0.0, 0.0
        k = bisect.bisect_right(times, t) - 1
        width = times[k + 1] - times[k]
        jump = values[k + 1] - values[k]
        tau = (t - times[k]) / width
        if self.ramp == "quintic":
            p = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
            dp = 30.0 * tau**2 * (1.0 - tau) ** 2
            ddp = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
        else:
            p, dp, ddp = tau, 1.0, 0.0
        return values[k] + jump * p, jump * dp / width, jump * ddp / width**2

    def __call__(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (v, dv/dt, d²v/dt²) at time(s) t (s); shapes follow ``t``."""
        t = np.asarray(t, dtype=float)
        times = np.asarray(self.times)
        values = np.asarray(self.values)
        v = np.full(t.shape, values[-1])
        dv = np.zeros(t.shape)
        ddv = np.zeros(t.shape)
        v = np.where(t < times[0], values[0], v)
        if len(times) == 1:
            return v, dv, ddv
        seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
        # Segments are [t_k, t_{k+1}); a linear ramp's slope therefore holds at its start.
        inside = (t >= times[0]) & (t < times[-1])
        t0, t1 = times[seg], times[seg + 1]
        width = t1 - t0
        tau = np.clip((t - t0) / width, 0.0, 1.0)
        p, dp, ddp = _ramp(tau, self.ramp)
        jump = values[seg + 1] - values[seg]
        v = np.where(inside, values[seg] + jump * p, v)
        dv = np.where(inside, jump * dp / width, dv)
        ddv = np.where(inside, jump * ddp / width**2, ddv)
        return v, dv, ddv
