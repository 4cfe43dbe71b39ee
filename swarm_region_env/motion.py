"""Region motion: from the schedules to the frame y = R S Δx and its time derivatives.

``S⁻¹ = diag(s1, s2)`` and ``R = [[cos θ, sin θ], [−sin θ, cos θ]]`` (eq. 3). With
``C = R S``: ``y = C Δx`` and ``ẏ = Ċ Δx + C Δẋ``. Shapes: 2-vectors and 2×2 matrices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_region_env import kernels
from swarm_region_env.config import MotionConfig

# Fields of the published region state, in observation order (13 values).
PUBLISHED_FIELDS: tuple[tuple[str, int], ...] = (
    ("xo_dot", 2),
    ("xo_ddot", 2),
    ("theta", 1),
    ("theta_dot", 1),
    ("theta_ddot", 1),
    ("s", 2),
    ("s_dot", 2),
    ("s_ddot", 2),
)
# name -> its slice of the 13 published values, so that readers name a field rather than count to it
PUBLISHED_SLICES: dict[str, slice] = {
    name: slice(start, start + n)
    for (name, n), start in zip(PUBLISHED_FIELDS, np.cumsum([0, *(n for _, n in PUBLISHED_FIELDS[:-1])]).tolist(),
                                strict=True)
}


@dataclass(frozen=True)
class RegionState:
    """The region's published state at one time: centre, rotation and scaling with two derivatives.

    Units: m, m/s, m/s²; rad, rad/s, rad/s²; s (dimensionless) and its rates in 1/s, 1/s².
    """

    t: float
    xo: np.ndarray
    xo_dot: np.ndarray
    xo_ddot: np.ndarray
    theta: float
    theta_dot: float
    theta_ddot: float
    s: np.ndarray
    s_dot: np.ndarray
    s_ddot: np.ndarray

    def published(self) -> np.ndarray:
        """The 13 published values (float64) in :data:`PUBLISHED_FIELDS` order (x_o itself is not published)."""
        return np.concatenate(
            [self.xo_dot, self.xo_ddot, [self.theta, self.theta_dot, self.theta_ddot], self.s, self.s_dot, self.s_ddot]
        )

    @classmethod
    def from_published(cls, values: np.ndarray, t: float = 0.0) -> RegionState:
        """Inverse of :meth:`published` (x_o unknown, set to zero)."""
        v = np.asarray(values, dtype=float)
        return cls(t, np.zeros(2), v[0:2], v[2:4], v[4], v[5], v[6], v[7:9], v[9:11], v[11:13])

    def frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """C = R S, Ċ and C̈ (each 2×2; computed once per state, do not modify)."""
        cached = self.__dict__.get("_frame")
        if cached is None:
            cached = frame_matrices(self.theta, self.theta_dot, self.theta_ddot, self.s, self.s_dot, self.s_ddot)
            object.__setattr__(self, "_frame", cached)
        return cached


def inverse2(m: np.ndarray) -> np.ndarray:
    """Inverse of a 2×2 matrix in closed form (np.linalg.inv's LAPACK call is mostly overhead at this size)."""
    a, b, c, d = m[0, 0], m[0, 1], m[1, 0], m[1, 1]
    det = a * d - b * c
    return np.array([[d, -b], [-c, a]]) / det


def rotation(theta: float) -> np.ndarray:
    """R(θ) = [[cos θ, sin θ], [−sin θ, cos θ]] (the paper's convention)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, s], [-s, c]])


def frame_matrices(theta: float, theta_dot: float, theta_ddot: float, s: np.ndarray, s_dot: np.ndarray,
                   s_ddot: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C = R S with S = diag(1/s), and its first and second time derivatives (each (2, 2)): the kernels'
    frame (:func:`kernels.frame`), the one the regions' states are computed with."""
    as_array = np.ascontiguousarray
    return kernels.frame(float(theta), float(theta_dot), float(theta_ddot), as_array(s, dtype=float),
                         as_array(s_dot, dtype=float), as_array(s_ddot, dtype=float), 2.0, 3.0)


@dataclass(frozen=True)
class RegionStates:
    """The states of K regions, each at its own time: arrays with a leading swarm axis.

    Shapes: t, theta, theta_dot, theta_ddot (K,); xo, xo_dot, xo_ddot, s, s_dot, s_ddot (K, 2);
    C = R S, Ċ, C̈ and C⁻¹ (K, 2, 2). Units as :class:`RegionState`.
    """

    t: np.ndarray
    xo: np.ndarray
    xo_dot: np.ndarray
    xo_ddot: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    theta_ddot: np.ndarray
    s: np.ndarray
    s_dot: np.ndarray
    s_ddot: np.ndarray
    C: np.ndarray
    C_dot: np.ndarray
    C_ddot: np.ndarray
    C_inv: np.ndarray

    def __len__(self) -> int:
        return len(self.t)

    @classmethod
    def from_block(cls, t: np.ndarray, block: np.ndarray) -> RegionStates:
        """The states the compiled kernels return as one (K, 31) block (``kernels.REGION_BLOCK``'s
        columns), each field a view of it made when first read: a step reads few of them."""
        states = object.__new__(_BlockStates)
        states.__dict__["t"], states.__dict__["_block"] = t, block
        return states

    def published(self) -> np.ndarray:
        """(K, 13): each region's published values in :data:`PUBLISHED_FIELDS` order (computed once)."""
        cached = self.__dict__.get("_published")
        if cached is None:
            cached = np.column_stack([self.xo_dot, self.xo_ddot, self.theta, self.theta_dot, self.theta_ddot,
                                      self.s, self.s_dot, self.s_ddot])
            object.__setattr__(self, "_published", cached)
        return cached

    def state(self, k: int) -> RegionState:
        """Region k as a :class:`RegionState` (its frame matrices already computed)."""
        st = RegionState(float(self.t[k]), self.xo[k], self.xo_dot[k], self.xo_ddot[k], float(self.theta[k]),
                         float(self.theta_dot[k]), float(self.theta_ddot[k]), self.s[k], self.s_dot[k],
                         self.s_ddot[k])
        object.__setattr__(st, "_frame", (self.C[k], self.C_dot[k], self.C_ddot[k]))
        return st


# field → (first column, last column + 1, shape per region) in the kernels' block
_BLOCK_FIELDS = {"xo": (0, 2, (2,)), "xo_dot": (2, 4, (2,)), "xo_ddot": (4, 6, (2,)), "theta": (6, 7, ()),
                 "theta_dot": (7, 8, ()), "theta_ddot": (8, 9, ()), "s": (9, 11, (2,)), "s_dot": (11, 13, (2,)),
                 "s_ddot": (13, 15, (2,)), "C": (15, 19, (2, 2)), "C_dot": (19, 23, (2, 2)),
                 "C_ddot": (23, 27, (2, 2)), "C_inv": (27, 31, (2, 2))}


class _BlockStates(RegionStates):
    """:class:`RegionStates` over one block (see :meth:`RegionStates.from_block`)."""

    def __getattr__(self, name: str):
        # reached only for a field not yet in the instance's dict
        spec = _BLOCK_FIELDS.get(name)
        block = self.__dict__.get("_block")
        if spec is None or block is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        lo, hi, shape = spec
        value = block[:, lo] if not shape else block[:, lo:hi].reshape(len(block), *shape)
        self.__dict__[name] = value
        return value

    def published(self) -> np.ndarray:
        """(K, 13): the published values are the block's columns kernels.PUBLISHED_FIRST:PUBLISHED_END, in
        PUBLISHED_FIELDS order."""
        return self.__dict__["_block"][:, kernels.PUBLISHED_FIRST:kernels.PUBLISHED_END]


class RegionMotion:
    """Evaluates the region's state at any time from a :class:`MotionConfig`."""

    def __init__(self, motion: MotionConfig) -> None:
        self.start = np.asarray(motion.start, dtype=float)
        self.velocity = np.asarray(motion.velocity, dtype=float)
        self.theta = motion.theta.build()
        self.s1 = motion.s1.build()
        self.s2 = motion.s2.build()
        # (times, values, linear) of θ, s1, s2, as the compiled kernel takes them
        self.compiled_schedules = (self.theta.compiled, self.s1.compiled, self.s2.compiled)

    def __call__(self, t: float) -> RegionState:
        """The region at time t, s (:meth:`states` at that one time)."""
        return self.states(np.array([float(t)])).state(0)

    def states(self, t: np.ndarray) -> RegionStates:
        """K regions at times t (K,), s, in one kernel pass."""
        t = np.ascontiguousarray(t, dtype=float)
        return RegionStates.from_block(t, kernels.region_states(t, self.start, self.velocity,
                                                                self.compiled_schedules))


def to_region_frame(state: RegionState, x: np.ndarray) -> np.ndarray:
    """y (N, 2) of world positions x (N, 2)."""
    C, _, _ = state.frame()
    return (x - state.xo) @ C.T


def to_world(state: RegionState, y: np.ndarray) -> np.ndarray:
    """World positions x (N, 2) of region-frame points y (N, 2)."""
    C, _, _ = state.frame()
    return y @ inverse2(C).T + state.xo


def flow_velocity(state: RegionState, x: np.ndarray, targets=None) -> np.ndarray:
    """Velocity (N, 2), m/s, of the world points x (N, 2) that stay at their region-frame y:
    y = C (x − x_o) constant gives ẋ = ẋ_o − C⁻¹ Ċ (x − x_o). The package's one implementation of it is the
    kernel :func:`kernels.flow_velocity_targets` (here with no command on top; ``targets``: a backend's
    ``flow_velocity_targets``, the kernel by default)."""
    C, C_dot, _ = state.frame()
    n = len(x)
    return (targets or kernels.flow_velocity_targets)(
        np.zeros((n, 2)), np.asarray(state.xo_dot, dtype=float)[None], inverse2(C)[None], C_dot[None],
        np.asarray(x - state.xo, dtype=float), np.zeros(n, dtype=np.int64), np.ones(n), np.zeros(n))
