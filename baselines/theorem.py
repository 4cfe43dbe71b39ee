"""The paper's theorem, measured: V of eq. 19 along a controlled episode against eq. 20's rate.

    gap = ΔV / ∫ dV/dt dt − 1      (0 for exact integration of the closed loop)

The setup is free space (no walls, no contact), 40 robots, the region shrinking 1 → 0.6 on a
quintic ramp over [0.5, 2.5] s, measured over [0.2, 2.5] s. The gap is the integration error of
the physics step and of holding the force over the control period.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baselines.analytic import AnalyticController
from swarm_region_env import make
from swarm_region_env.metrics import lyapunov, lyapunov_rate


@dataclass(frozen=True)
class LyapunovSeries:
    """V (T,) and eq. 20's dV/dt (T,) at the control times (T,), s; the peak force, N; contacts seen."""

    times: np.ndarray
    V: np.ndarray
    rate: np.ndarray
    peak_force: float
    contacts: int

    @property
    def gap(self) -> float:
        """Measured ΔV over ∫ eq. 20 (trapezoid at the control times), minus 1."""
        predicted = float(np.sum(0.5 * (self.rate[1:] + self.rate[:-1]) * np.diff(self.times)))
        return float((self.V[-1] - self.V[0]) / predicted - 1.0)

    @property
    def monotone(self) -> bool:
        """V never increased from one control step to the next."""
        return bool(np.all(np.diff(self.V) <= 0))


def lyapunov_series(physics_dt: float = 1e-3, substeps: int = 1, t0: float = 0.2, t1: float = 2.5,
                    seed: int = 1, num_robots: int = 40) -> LyapunovSeries:
    """Run the analytic controller in the setup above and record V and eq. 20 from t0 to t1 (s)."""
    ramp = {"knots": [[0.5, 1.0], [2.5, 0.6]]}
    env = make(num_robots=num_robots, obstacle={"kind": "none"}, physics_dt=physics_dt, substeps=substeps,
               motion={"s1": ramp, "s2": ramp})
    obs = env.reset_arrays(seed=seed)
    ctrl = AnalyticController()
    ctrl.reset(env)
    g = ctrl.gains
    times, V, rate, peak, contacts = [], [], [], 0.0, 0
    while env.time < t1 - 1e-9:
        action = ctrl.act(obs, env.agent_indices)
        if env.time >= t0 - 1e-9:
            region, spacing = env.current_penalties()
            t = ctrl.last
            times.append(env.time)
            V.append(lyapunov(t.s, ctrl.last_theta_hat, env.world.masses, env.world.damping, region, spacing,
                              g.alpha, g.gamma, g.k_p, np.asarray(g.L)))
            rate.append(lyapunov_rate(t.s, t.delta_eps, env.world.damping, g.K_s, g.k_p))
            peak = max(peak, float(np.linalg.norm(t.u, axis=1).max()))
        res = env.step_arrays(action)
        contacts += int(res.infos["contacts"].sum())
        obs = res.observations
    return LyapunovSeries(np.array(times), np.array(V), np.array(rate), peak, contacts)
