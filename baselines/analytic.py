"""The paper's adaptive region-following controller (Hou, Cheah, Slotine 2009, eq. 8–17).

Vectorised over robots; it uses only each robot's observation (own Δx, ẋ, the region's
published state, neighbours' relative positions and velocities) and the published scenario
(region functions, gains, r, k_l, k_ij). It is not given the true M_i, β_i: each robot
adapts its own estimate θ̂_i = (M̂_i, β̂_i) by eq. 17 at the control rate.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from baselines.analytic_kernel import RegionFrame, RegionShape, control_arrays, control_gains
from baselines.policy import Policy
from swarm_region_env.actions import force_to_action
from swarm_region_env.config import ControllerConfig, SwarmConfig, load_config
from swarm_region_env.errors import ConfigError
from swarm_region_env.metrics import lyapunov
from swarm_region_env.motion import RegionState, inverse2
from swarm_region_env.observations import observation_layout
from swarm_region_env.regions import Region

PAPER_PERIOD = {"physics_dt": 0.002, "substeps": 1}  # the paper's own step, at which its controller runs


def analytic_config(task: SwarmConfig, period: dict[str, Any] | None) -> SwarmConfig:
    """The task for the analytic controller: the paper's interface and force actions, at ``period``
    (physics_dt, substeps) or the task's own."""
    data = task.model_dump()
    data.update(interface="paper", action={**data["action"], "kind": "force"}, **(period or {}))
    return load_config(None, config=data)



@dataclass
class ControlTerms:
    """What one control evaluation computed, per robot (rows as the observations)."""

    u: np.ndarray  # (N, 2) control force, N, before the env's saturation
    s: np.ndarray  # (N, 2) sliding vector ẋ − ẋ_r, m/s
    delta_eps: np.ndarray  # (N, 2) Δε = α Δξ + γ Δρ
    xr_dot: np.ndarray  # (N, 2) reference velocity, m/s
    xr_ddot: np.ndarray  # (N, 2) reference acceleration, m/s²


def region_frame(published: np.ndarray) -> RegionFrame:
    """The region's frame at a control step from one row of published region state (13,): C = RS, Ċ,
    A = C⁻¹Ċ, B = C⁻¹, Ȧ, Ḃ, ẋ_o, ẍ_o (:class:`RegionFrame`)."""
    st = RegionState.from_published(published)
    C, Cd, Cdd = st.frame()
    B = inverse2(C)  # S⁻¹ Rᵀ
    A = B @ Cd  # S⁻¹ Rᵀ (Ṙ S + R Ṡ)
    Bd = -B @ Cd @ B
    Ad = Bd @ Cd + B @ Cdd
    return RegionFrame(C, Cd, A, B, Ad, Bd, st.xo_dot, st.xo_ddot)


def compiled_terms(obs: np.ndarray, theta_hat: np.ndarray, frame: RegionFrame, region: Region,
                   gains: ControllerConfig, r: float, k_region: float, k_spacing: float, k_neighbors: int
                   ) -> ControlTerms:
    """Eq. 8–16 of rows that share one region state, by the compiled pass (:mod:`baselines.analytic_kernel`)."""
    out = control_arrays(obs, theta_hat, frame, RegionShape(*region.parameters),
                         control_gains(gains, r, k_region, k_spacing, k_neighbors))
    return ControlTerms(*out)


# How the controller evaluates one region state's rows, by the environment's ``kernels`` setting: the
# compiled pass; the tests register their numpy reference of it as ``numpy`` (tests/oracles.py), beside the
# environment's numpy references.
TERMS: dict[str, Callable[..., ControlTerms]] = {"numba": compiled_terms}


def register_terms(kernels: str, terms: Callable[..., ControlTerms]) -> None:
    """Make the controller evaluate eq. 8–16 with ``terms`` (as :func:`compiled_terms`) under ``kernels: <name>``."""
    TERMS[kernels] = terms


def terms_for(kernels: str) -> Callable[..., ControlTerms]:
    """The controller's eq. 8–16 under the environment's ``kernels`` setting: the one registered under that
    name, else the compiled pass (a backend of the user's own runs the controller compiled, as ``numba``)."""
    return TERMS.get(kernels, compiled_terms)


def control_terms(
    obs: np.ndarray,
    theta_hat: np.ndarray,
    region: Region,
    gains: ControllerConfig,
    r: float,
    k_region: float,
    k_spacing: float,
    k_neighbors: int,
    kernels: str = "numba",
) -> ControlTerms:
    """Eq. 8–16 for all robots at once.

    Args:
        obs: (N, D) paper observations (float64 for full precision); rows of several swarms are
            grouped by their published region state.
        theta_hat: (N, 2) current (M̂, β̂).
        kernels: which implementation (:func:`terms_for`): the compiled pass, or a registered reference.
    """
    if len(obs) == 0:
        empty = np.zeros((0, 2))
        return ControlTerms(empty, empty, empty, empty, empty)
    region_slice = observation_layout(k_neighbors)["region"][0]
    blocks = obs[:, region_slice]
    if not np.all(blocks == blocks[0]):  # several swarms: one evaluation per region state
        unique, group = np.unique(blocks, axis=0, return_inverse=True)
        out = [np.empty((len(obs), 2)) for _ in range(5)]
        for g in range(len(unique)):
            rows = np.flatnonzero(group.ravel() == g)
            part = control_terms(obs[rows], theta_hat[rows], region, gains, r, k_region, k_spacing, k_neighbors,
                                 kernels)
            for o_, p_ in zip(out, (part.u, part.s, part.delta_eps, part.xr_dot, part.xr_ddot), strict=True):
                o_[rows] = p_
        return ControlTerms(*out)
    frame = region_frame(blocks[0])
    return terms_for(kernels)(obs, theta_hat, frame, region, gains, r, k_region, k_spacing, k_neighbors)


def residual_action(controller: AnalyticController, obs: np.ndarray, agent_indices: np.ndarray,
                    learned: np.ndarray, scale: float, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Residual mode: the controller's action plus ``scale`` × the learned one, clipped to [low, high].

    Used by the SB3 adapter while training and by saved models when acting, so both agree.
    """
    return np.clip(controller.act(obs, agent_indices) + scale * learned, low, high)


class AnalyticController(Policy):
    """The adaptive controller as a policy over the array path; keeps θ̂ per robot.

    Args:
        gains: override the scenario's published gains (defaults: the paper's).
        track: how many robots' θ̂ the diagnostics report (for the figures).
    """

    name = "analytic"

    def __init__(self, gains: ControllerConfig | None = None, track: int = 5) -> None:
        self._gains_override = gains
        self.track = track
        self.last: ControlTerms | None = None

    def reset(self, env, seed: int | None = None) -> None:
        if env.config.interface.name != "paper":
            raise ConfigError("the analytic controller reads the paper interface's observation: run it on "
                              "baselines.evaluate.analytic_config(config) (paper interface, force actions, 2 ms), as "
                              "`swarm-region run` and evaluate's analytic row do (got interface "
                              f"{env.config.interface.name!r}), or feed it env.core.paper_observations() yourself")
        self.configure(env.config, len(env.possible_agents))

    def configure(self, cfg: SwarmConfig, num_agents: int) -> None:
        """Set up from a published scenario for ``num_agents`` possible robots (slots)."""
        if cfg.action.kind != "force":
            raise ConfigError(f"the analytic controller commands forces: action.kind must be 'force', "
                              f"got {cfg.action.kind!r}")
        self.cfg = cfg
        self.gains = self._gains_override or cfg.controller
        self.region = cfg.region.build()
        self.dt = cfg.control_dt
        self.theta_hat = np.tile(np.asarray(self.gains.theta_hat0, dtype=float), (num_agents, 1))
        self.kernels = cfg.kernels
        self.last = None

    def terms(self, obs: np.ndarray, agent_indices: np.ndarray) -> ControlTerms:
        cfg = self.cfg
        return control_terms(obs, self.theta_hat[agent_indices], self.region, self.gains, cfg.spacing_radius,
                             cfg.k_region, cfg.k_spacing, cfg.sensing.k_neighbors, self.kernels)

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        """Forces from eq. 16 in the env's action units; then θ̂ advances one control period by eq. 17."""
        terms = self.terms(obs, agent_indices)
        self.last = terms
        self.last_theta_hat = self.theta_hat[agent_indices].copy()
        # dθ̂/dt = −L Yᵀ s with Y = [ẍ_r, ẋ_r]
        y_s = np.stack([np.einsum("ni,ni->n", terms.xr_ddot, terms.s), np.einsum("ni,ni->n", terms.xr_dot, terms.s)], 1)
        self.theta_hat[agent_indices] -= self.dt * np.asarray(self.gains.L) * y_s
        return force_to_action(terms.u, self.cfg.action)

    def diagnostics(self, env) -> dict:
        """Of the last :meth:`act` (before its θ̂ update): ‖s‖, ‖Δε‖ (max and mean), V of eq. 19 with the
        true masses and damping (evaluation only), the control time, θ̂ of the first ``track`` robots."""
        terms, g = self.last, self.gains
        s_norm = np.linalg.norm(terms.s, axis=1)
        de_norm = np.linalg.norm(terms.delta_eps, axis=1)
        region, spacing = env.current_penalties()
        V = lyapunov(terms.s, self.last_theta_hat, env.world.masses, env.world.damping, region, spacing, g.alpha,
                     g.gamma, g.k_p, np.asarray(g.L))
        return {"max_s": s_norm.max(initial=0.0), "mean_s": s_norm.mean() if s_norm.size else 0.0,
                "max_delta_eps": de_norm.max(initial=0.0), "mean_delta_eps": de_norm.mean() if de_norm.size else 0.0,
                "V": V, "control_time": env.time, "theta_hat": self.theta_hat[: self.track].copy()}


def velocity_gain(controller: AnalyticController, action) -> float:
    """κ = k_p / gain: the force law's Δε gain (eq. 16's k_p, N per unit of Δε) over the P loop's velocity
    gain (N·s/m), the factor that turns the force law's pull on Δε into a commanded velocity (5 by default)."""
    return float(controller.gains.k_p / action.gain)


def reference_velocity_actions(controller: AnalyticController, core, gain: float | None = None) -> np.ndarray:
    """(R, 2) ``flow_velocity`` actions that command the controller's velocity field for every robot of
    ``core`` (a :class:`~swarm_region_env.core.SwarmBatch`), clipped to the action box.

    ẋ_r − flow = −S⁻¹RᵀΔε (eq. 11): the controller's own velocity field, pulling a robot into the region
    (α Δξ) and away from neighbours closer than r (γ Δρ), read from the paper's observation of the
    current state; θ̂ plays no part in it. The command is flow + κ (ẋ_r − flow), κ = ``gain`` or
    :func:`velocity_gain` (5): the reference velocity alone (κ = 1) leaves out the force law's own pull
    k_p SᵀRᵀΔε, which the P loop can only give through the commanded velocity. (``scripts/velocity_gain.py``:
    on level 3 at N = 100, training seeds 0–3, κ = 1 keeps 0.61 of the robot-steps in formation, κ = 5
    0.94, the best of κ ∈ {1, 2, 3, 4, 5, 6, 10}; docs/results/velocity_gain_level3_n100.md.) In the
    region's axes, over the speed bound.
    """
    from swarm_region_env import actions as act

    snap = core.snapshot
    paper = core.paper_observations()
    terms = control_terms(paper, np.zeros((len(paper), 2)), controller.region, controller.gains,
                          controller.cfg.spacing_radius, controller.cfg.k_region, controller.cfg.k_spacing,
                          controller.cfg.sensing.k_neighbors, controller.kernels)
    kappa = velocity_gain(controller, core.config.action) if gain is None else float(gain)
    relative = kappa * (terms.xr_dot - act.flow_velocity(snap))
    action = np.einsum("nji,nj->ni", act.region_axes(snap), relative)
    cfg = core.config.action
    if cfg.scale == "normalized":
        action = action / cfg.v_max
    bound = act.bound(cfg)
    return np.clip(action, -bound, bound)


class ReferenceVelocityPolicy(Policy):
    """The analytic controller's velocity field as the level's own action: flow + κ (ẋ_r − flow), ẋ_r of
    eq. 11, a ``flow_velocity`` command every control period, tracked by each robot's P loop (no force law,
    no adaptation; :func:`reference_velocity_actions`). The expert that imitation learns from, and a
    reference row of what the level's actuation allows the paper's controller to do.

    Args:
        gain: κ (default :func:`velocity_gain`, k_p / the P loop's gain = 5).
    """

    name = "analytic-velocity"

    def __init__(self, gain: float | None = None) -> None:
        self.gain = gain

    def reset(self, env, seed: int | None = None) -> None:
        if env.config.action.kind != "flow_velocity":
            raise ConfigError(f"the reference-velocity policy commands flow_velocity actions: action.kind must be "
                              f"'flow_velocity', got {env.config.action.kind!r}")
        self._core = env.core
        self.controller = AnalyticController()
        self.controller.configure(analytic_config(env.config, None), len(env.possible_agents))

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        return reference_velocity_actions(self.controller, self._core, self.gain)
