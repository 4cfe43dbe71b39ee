"""The interface every policy implements (a leaf module: the policies and the rollout import it)."""

from __future__ import annotations

from typing import Any

import numpy as np


class Policy:
    """Interface shared by the analytic controller, the reference policies and learned ones."""

    name = "policy"

    def reset(self, env, seed: int | None = None) -> None:
        """Prepare for an episode of ``env`` (called after ``env.reset``)."""

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        """Actions (N, 2) in the env's action units for observations (N, D) of robots ``agent_indices`` (N,)."""
        raise TypeError(f"{type(self).__name__} must define act()")

    def diagnostics(self, env) -> dict[str, Any]:
        """Per-step values to record, computed by the last :meth:`act` (scalars, or arrays for θ̂)."""
        return {}
