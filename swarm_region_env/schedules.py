"""Piecewise time schedules with analytic first and second derivatives.

A schedule is a list of knots ``(t_k, v_k)``: the value holds before the first and
after the last knot and ramps between consecutive knots. The paper gives only the
end points of each ramp; the default ramp is a C² quintic smoothstep (zero first and
second derivative at both ends), so the controller's reference acceleration stays
continuous. ``"linear"`` is the paper-literal ramp, whose derivative jumps at the knots.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal, get_args

import numpy as np

from swarm_region_env import kernels

RampKind = Literal["quintic", "linear"]
RAMPS: tuple[str, ...] = get_args(RampKind)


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
        if self.ramp not in RAMPS:
            raise ValueError(f"ramp must be one of {RAMPS}, got {self.ramp!r}")

    @classmethod
    def from_knots(cls, knots: list[tuple[float, float]], ramp: RampKind = "quintic") -> Schedule:
        times, values = zip(*knots, strict=True) if knots else ((), ())
        return cls(tuple(map(float, times)), tuple(map(float, values)), ramp)

    @cached_property
    def compiled(self) -> tuple[np.ndarray, np.ndarray, bool]:
        """(times, values, linear): the schedule as the compiled kernels take it."""
        return np.asarray(self.times, dtype=float), np.asarray(self.values, dtype=float), self.ramp == "linear"

    def at(self, t: float) -> tuple[float, float, float]:
        """(v, dv/dt, d²v/dt²) at one time t (s): the kernels' schedule (what the regions' states are
        computed with)."""
        return kernels.schedule_at(float(t), self.compiled, 2.0, 3.0)

    def bounds(self) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
        """(lo, hi) of v, dv/dt and d²v/dt² over all times (finite: the observation's Box bounds).

        On a ramp of height J over width w the quintic's dv/dt peaks at 15/8·J/w and d²v/dt² at
        ±10/√3·J/w²; the linear ramp's slope is J/w (its second derivative is 0 between knots)."""
        values = np.asarray(self.values)
        jumps, widths = np.diff(values), np.diff(np.asarray(self.times))
        peak_d, peak_dd = (15.0 / 8.0, 10.0 / np.sqrt(3.0)) if self.ramp == "quintic" else (1.0, 0.0)
        d = np.concatenate([[0.0], peak_d * jumps / widths])
        dd = np.concatenate([[0.0], peak_dd * np.abs(jumps) / widths**2])
        return ((float(values.min()), float(values.max())), (float(d.min()), float(d.max())),
                (float(-dd.max()), float(dd.max())))

