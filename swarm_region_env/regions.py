"""Region objective functions f_l(y) ≤ 0 with analytic gradients and Hessians.

Everything here works in the region frame ``y = R S Δx`` (eq. 3, 4 of the paper), in m.
A region is the intersection of its constraints ``f_l(y) ≤ 0``. Evaluation is over
robots: ``y`` has shape (N, 2); values are (N, M), gradients (N, M, 2) and Hessians
(N, M, 2, 2), with M the number of constraints. The formulas (f_l and its derivatives, the
closed-form nearest boundary points) are the compiled kernels' (:mod:`kernels.regions`), the
package's one implementation of each; here are the shapes, their boundaries and the polyline path.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.spatial import cKDTree

from swarm_region_env.kernels import CLOSED_FORMS, constraint_derivatives, nearest_points, region_terms


@dataclass(frozen=True)
class Constraint:
    """One smooth constraint f(y) = σ((y1/a)^p + (y2/b)^p − 1), σ = ±1, p even.

    σ = +1 keeps robots inside the curve (ellipse, superellipse), σ = −1 keeps them
    outside it (the hole of a ring). A slab ``y_k² − c² ≤ 0`` is the limit a or b = ∞,
    written with ``a = inf`` or ``b = inf``.
    """

    a: float
    b: float
    p: int = 2
    sign: float = 1.0

    @property
    def _factor(self) -> float:
        """σ, times c² for a slab, written c²((y_k/c)² − 1) so that k_l keeps the paper's
        meaning for the square (f = y1² − c²)."""
        if np.isfinite(self.a) and np.isfinite(self.b):
            return self.sign
        c = self.b if np.isfinite(self.b) else self.a
        return self.sign * c**2


@dataclass(frozen=True, eq=False)
class Region:
    """A region shape: its constraints and its boundary curves for drawing and distances.

    Attributes:
        shape: the name used in configs (circle, ellipse, square, ring, superellipse).
        constraints: the f_l, l = 1..M.
        boundaries: closed polylines in the y frame, each (P, 2), drawn and used for
            the distance of an outside robot to the region; the first is the outer edge,
            any others are holes.
    """

    shape: str
    constraints: tuple[Constraint, ...]
    boundaries: tuple[np.ndarray, ...] = field(repr=False)

    @cached_property
    def area(self) -> float:
        """Area in the y frame, m²: the first boundary encloses the region, the others are holes."""
        def enclosed(c: np.ndarray) -> float:
            return 0.5 * abs(float(np.dot(c[:, 0], np.roll(c[:, 1], -1)) - np.dot(c[:, 1], np.roll(c[:, 0], -1))))
        return enclosed(self.boundaries[0]) - sum(enclosed(c) for c in self.boundaries[1:])

    def evaluate(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return f (N, M), ∇f (N, M, 2), ∇²f (N, M, 2, 2) at y (N, 2) (:func:`kernels.constraint`)."""
        return constraint_derivatives(y, self.parameters)

    def values(self, y: np.ndarray) -> np.ndarray:
        """Constraint values f (N, M) only."""
        return region_terms(y, self.parameters, 0.0)[0]

    @cached_property
    def parameters(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(a, b, p, factor), each (M,): the constraints as arrays, for the compiled kernels."""
        cs = self.constraints
        return (np.array([c.a for c in cs], dtype=float), np.array([c.b for c in cs], dtype=float),
                np.array([c.p for c in cs], dtype=np.int64), np.array([c._factor for c in cs], dtype=float))

    def contains(self, y: np.ndarray) -> np.ndarray:
        """Boolean (N,): all constraints satisfied (strictly inside or on the boundary)."""
        return np.all(self.values(y) <= 0.0, axis=1)

    def nearest_boundary_points(self, y: np.ndarray) -> np.ndarray:
        """Nearest point (N, 2) on the boundary to each y (N, 2), inside or outside, in the y frame.

        Exact for the circle and the square; the other shapes use their boundary polylines
        (2048 vertices per curve). A kd-tree over vertices is slow for points far outside a
        circle, where every vertex is nearly as close as the nearest."""
        closed = self.closed_form
        if closed is None:
            return self._nearest_on_polylines(y)
        return nearest_points(y, *closed)

    @property
    def closed_form(self) -> tuple[str, float] | None:
        """(shape, size) for the shapes of :data:`CLOSED_FORMS`, whose nearest boundary point has a
        closed form (a circle's radius, a square's half side); None for the others."""
        if self.shape in CLOSED_FORMS:
            return self.shape, self.constraints[0].a
        return None

    @property
    def closed_form_kind(self) -> int:
        """The compiled kernels' code of :attr:`closed_form` (:data:`CLOSED_FORMS`), −1 for none."""
        return -1 if self.closed_form is None else CLOSED_FORMS[self.shape]

    def _nearest_on_polylines(self, y: np.ndarray) -> np.ndarray:
        tree, starts, edges = self._boundary_index
        _, idx = tree.query(y)
        # The nearest vertex's two adjacent segments (incoming, outgoing) hold the nearest point.
        start, edge = starts[idx], edges[idx]  # (N, 2, 2)
        rel = y[:, None, :] - start
        t = np.clip(np.einsum("nsi,nsi->ns", rel, edge) / np.einsum("nsi,nsi->ns", edge, edge), 0.0, 1.0)
        q = start + t[..., None] * edge
        gap = y[:, None, :] - q
        pick = np.argmin(np.einsum("nsi,nsi->ns", gap, gap), axis=1)
        return q[np.arange(len(y)), pick]

    @cached_property
    def _boundary_index(self) -> tuple[cKDTree, np.ndarray, np.ndarray]:
        """Tree of the vertices; per vertex the start (P, 2, 2) and vector of its two segments."""
        vertex = np.concatenate(self.boundaries)
        incoming = np.concatenate([np.roll(c, 1, axis=0) for c in self.boundaries])
        outgoing = np.concatenate([np.roll(c, -1, axis=0) for c in self.boundaries])
        starts = np.stack([incoming, vertex], axis=1)
        edges = np.stack([vertex - incoming, outgoing - vertex], axis=1)
        return cKDTree(vertex), starts, edges


def _ellipse_curve(a: float, b: float, p: int = 2, n: int = 2048) -> np.ndarray:
    phi = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    c, s = np.cos(phi), np.sin(phi)
    e = 2.0 / p
    return np.stack([a * np.sign(c) * np.abs(c) ** e, b * np.sign(s) * np.abs(s) ** e], axis=1)


def _square_curve(c: float, n: int = 2048) -> np.ndarray:
    t = np.linspace(-c, c, n // 4, endpoint=False)
    side = np.full_like(t, c)
    return np.concatenate(
        [np.stack([side, t], 1), np.stack([-t, side], 1), np.stack([-side, -t], 1), np.stack([t, -side], 1)]
    )


def circle(radius: float = 1.5) -> Region:
    return Region("circle", (Constraint(radius, radius),), (_ellipse_curve(radius, radius),))


def ellipse(a: float = 1.0, b: float = 2.25) -> Region:
    return Region("ellipse", (Constraint(a, b),), (_ellipse_curve(a, b),))


def square(half_side: float = 1.4) -> Region:
    """Two slabs f1 = y1² − c², f2 = y2² − c² (the paper's square, side 2c)."""
    inf = float("inf")
    return Region("square", (Constraint(half_side, inf), Constraint(inf, half_side)), (_square_curve(half_side),))


def ring(a: float = 1.0, b: float = 2.25, c: float = 0.5, d: float = 2.0) -> Region:
    """Outer ellipse (a, b) minus inner ellipse (c, d): f1 = y1²/a² + y2²/b² − 1, f2 = 1 − y1²/c² − y2²/d²."""
    if c >= a or d >= b:
        raise ValueError(f"ring: the hole (c={c}, d={d}) must lie inside the outer ellipse (a={a}, b={b})")
    return Region(
        "ring",
        (Constraint(a, b), Constraint(c, d, sign=-1.0)),
        (_ellipse_curve(a, b), _ellipse_curve(c, d)),
    )


def superellipse(a: float = 1.0, b: float = 2.25, p: int = 4) -> Region:
    """f = (y1/a)^p + (y2/b)^p − 1, p even ≥ 2 (p = 2 is the ellipse; large p tends to a rectangle)."""
    if p < 2 or p % 2:
        raise ValueError(f"superellipse exponent p must be an even integer ≥ 2, got {p}")
    return Region("superellipse", (Constraint(a, b, p),), (_ellipse_curve(a, b, p),))


@dataclass(frozen=True)
class Shape:
    """A registered region shape: its constructor and which of its parameters are lengths.

    ``build``'s parameters are the shape's config keys (``region: {shape: <name>, <parameter>: value}``;
    its defaults are theirs, its annotations their types); the parameters in ``lengths`` are in m, must be
    above zero and scale with ``scale_geometry``, the others (an exponent) do not.
    """

    build: Callable[..., Region]
    lengths: tuple[str, ...]

    @cached_property
    def parameters(self) -> dict[str, inspect.Parameter]:
        return dict(inspect.signature(self.build).parameters)


SHAPES: dict[str, Shape] = {}


def register_shape(name: str, build: Callable[..., Region], lengths: tuple[str, ...] = ()) -> None:
    """Make ``region: {shape: <name>, ...}`` build its region with ``build`` (returning a :class:`Region`).

    A shape made of :class:`Constraint` s runs on the compiled kernels (and their numpy references in the
    tests); its nearest boundary points come from its boundary polylines unless its name is in :data:`CLOSED_FORMS`.
    """
    params = inspect.signature(build).parameters
    unknown = [k for k in lengths if k not in params]
    if unknown:
        raise ValueError(f"register_shape({name!r}): lengths {unknown} are not parameters of {build.__name__}")
    SHAPES[name] = Shape(build, tuple(lengths))


register_shape("circle", circle, lengths=("radius",))
register_shape("ellipse", ellipse, lengths=("a", "b"))
register_shape("square", square, lengths=("half_side",))
register_shape("ring", ring, lengths=("a", "b", "c", "d"))
register_shape("superellipse", superellipse, lengths=("a", "b"))
