"""Actions: their space, their checks, and what they command (a force, or a velocity a P loop tracks).

Every API hands the engine its actions through here, and an action outside the box is clipped to it per
component (as VMAS clamps to its ``u_range``), so no caller gets a faster robot than the task allows;
NaN and inf are errors.

One mapping each way: :func:`forces` and :func:`to_command` turn actions (R, 2) into the forces or the
velocity command the world applies, :func:`force_to_action` turns a force into the action that commands
it (for a controller that computes forces). Units: N, m/s; see :class:`config.ActionConfig`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import gymnasium
import numpy as np

from swarm_region_env import kernels
from swarm_region_env.config import ActionConfig
from swarm_region_env.physics import VelocityCommand

if TYPE_CHECKING:  # the snapshot's module imports the backend, which imports this one
    from swarm_region_env.snapshot import Snapshot


def bound(action: ActionConfig) -> float:
    """The Box bound of each action component: 1 when normalized, else u_max (N) or v_max (m/s)."""
    if action.scale == "normalized":
        return 1.0
    return action.u_max if action.kind == "force" else action.v_max


def physical_bound(action: ActionConfig) -> float:
    """What an action component of 1 (normalized) stands for: u_max (N) or v_max (m/s)."""
    return action.u_max if action.kind == "force" else action.v_max


def space(action: ActionConfig) -> gymnasium.spaces.Box:
    """The per-agent action space, Box([−b, b]², float32)."""
    b = bound(action)
    return gymnasium.spaces.Box(-b, b, (2,), np.float32)


def check_shape(actions: np.ndarray, n: int) -> np.ndarray:
    """Actions (n, 2) as float64 (not yet checked for NaN/inf).

    Raises:
        ValueError: naming ``actions``, for a non-numeric array or a wrong shape.
    """
    a = np.asarray(actions)
    if a.dtype.kind not in "fiu":
        raise ValueError(f"actions: expected a numeric array of shape ({n}, 2), got dtype {a.dtype}")
    if a.shape != (n, 2):
        raise ValueError(f"actions: expected shape ({n}, 2) (one 2-D action per live agent), got {a.shape}")
    return a.astype(float, copy=False)


def agent_action_error(names: list[str], rows: list) -> ValueError:
    """The error for the first of ``rows`` (one action per agent of ``names``) that is not a numeric
    array of shape (2,), naming that agent and what it got."""
    for agent, row in zip(names, rows, strict=True):
        try:
            a = np.asarray(row)
        except (TypeError, ValueError) as err:
            return ValueError(f"actions[{agent!r}]: expected a numeric array of shape (2,), got {row!r} ({err})")
        if a.dtype.kind not in "fiu" or a.shape != (2,):
            return ValueError(f"actions[{agent!r}]: expected a numeric array of shape (2,), got shape {a.shape} "
                              f"of dtype {a.dtype}")
    return ValueError("actions: expected a numeric array of shape (2,) for each live agent")


def non_finite(row: int, name: Callable[[int], str]) -> ValueError:
    return ValueError(f"actions: non-finite value (NaN or inf) for {name(row)}; actions must be finite")


def first_non_finite(a: np.ndarray) -> int:
    """The first row of a (n, 2) holding NaN or inf, −1 if none."""
    bad = ~np.isfinite(a).all(axis=1)
    return int(np.flatnonzero(bad)[0]) if bad.any() else -1


def check(actions: np.ndarray, n: int, name: Callable[[int], str], box: float | None = None) -> np.ndarray:
    """Actions (n, 2) as float64, one row per live agent, clipped to [−box, box] per component when ``box``
    is given; ``name(row)`` labels a row in messages.

    Raises:
        ValueError: naming ``actions``, for a non-numeric array, a wrong shape or a NaN/inf value.
    """
    a = check_shape(actions, n)
    bad = first_non_finite(a)
    if bad >= 0:
        raise non_finite(bad, name)
    return a if box is None else np.clip(a, -box, box)


def forces(actions: np.ndarray, action: ActionConfig, n: int, name: Callable[[int], str], force_command
           ) -> np.ndarray:
    """Force actions (n, 2), checked and clipped to the action box, → forces (n, 2), N, saturated to
    ‖u‖ ≤ u_max, in one pass of the backend's ``force_command(a, box, factor, u_max) → (u, first
    non-finite row or −1)``."""
    factor = physical_bound(action) if action.scale == "normalized" else 1.0
    u, bad = force_command(check_shape(actions, n), float(bound(action)), float(factor), float(action.u_max))
    if bad >= 0:
        raise non_finite(bad, name)
    return u


def flow_velocity(snap: Snapshot) -> np.ndarray:
    """(R, 2): the velocity of the region point each robot sits on, ẋ_o − C⁻¹ Ċ (x − x_o), m/s: the
    kernel of the flow-relative command (:func:`kernels.flow_velocity_targets`) with no command on top."""
    st = snap.region
    th = st.theta[snap.swarm]
    return kernels.flow_velocity_targets(np.zeros((snap.num_rows, 2)), st.xo_dot, st.C_inv, st.C_dot, snap.rel,
                                         snap.swarm, np.cos(th), np.sin(th))


def region_axes(snap: Snapshot) -> np.ndarray:
    """(R, 2, 2): Rᵀ of each robot's region, whose columns are the region's axes in the world frame."""
    th = snap.region.theta[snap.swarm]
    c, s = np.cos(th), np.sin(th)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], 1)


def to_command(actions: np.ndarray, action: ActionConfig, snap: Snapshot, flow_velocity_targets=None
               ) -> VelocityCommand:
    """What checked velocity actions (R, 2) command: a velocity command (the flow-relative target by the
    backend's ``flow_velocity_targets``, default the kernel's). Force actions go through :func:`forces`."""
    if action.kind == "force":
        raise ValueError("to_command: force actions command forces; use actions.forces (the force kernel)")
    a = actions * physical_bound(action) if action.scale == "normalized" else actions.copy()
    if action.kind == "flow_velocity":
        st = snap.region
        th = st.theta[snap.swarm]
        a = (flow_velocity_targets or kernels.flow_velocity_targets)(a, st.xo_dot, st.C_inv, st.C_dot, snap.rel,
                                                                     snap.swarm, np.cos(th), np.sin(th))
    return VelocityCommand(a, action.gain, action.u_max)


def force_to_action(forces: np.ndarray, action: ActionConfig) -> np.ndarray:
    """The force actions (R, 2) that command ``forces`` (R, 2), N (the inverse of :func:`to_command`)."""
    if action.kind != "force":
        raise ValueError(f"action.kind: a force maps to an action only for kind 'force', not {action.kind!r}")
    return forces / action.u_max if action.scale == "normalized" else np.array(forces, dtype=float)
