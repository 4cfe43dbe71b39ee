"""The pymunk world: robots as circle bodies, walls as static boxes, integrated by semi-implicit Euler.

Each robot obeys ``M_i ẍ_i + β_i ẋ_i = u_i`` in free space. pymunk's own step moves a body
with the velocity it has *before* the step and only then adds ``F/M·dt`` to the velocity, which
is explicit Euler for a force set before the step: an undamped oscillator gains energy by
``1 + ω²dt²`` per step, and the paper's stiff region forces make the square chatter. So the
velocity is updated here, before each physics step, from the held control force and the
model damping, ``v ← v + dt (u − β v) / M``, and written back through ``pymunk.batch``; the
bodies' pymunk force stays zero and pymunk's global damping off. pymunk then moves the bodies
with the new velocity, ``x ← x + dt v`` (semi-implicit, or symplectic, Euler: first order,
bounded energy error), and resolves robot–robot and robot–wall contacts, which stay hard.
All body I/O goes through ``pymunk.batch`` in one call per field set; rows are robots in the
order they were given.
Bodies are inserted in a label-free order (sorted by start position) so that relabelling
the robots cannot change the solver's order, and so the trajectories.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pymunk
import pymunk.batch as pb

from swarm_region_env import kernels

ROBOT_TYPE = 1
WALL_TYPE = 2

_READ = pb.BodyFields.POSITION | pb.BodyFields.VELOCITY
_IDS = pb.BodyFields.BODY_ID
_AF = pb.ArbiterFields
_ARB = _AF.BODY_A_ID | _AF.BODY_B_ID | _AF.IS_FIRST_CONTACT | _AF.CONTACT_COUNT


@dataclass
class Contacts:
    """Contacts over one env step (several physics steps).

    Attributes:
        robot: (N,) most robot–robot contacts a robot had at any physics step.
        wall: (N,) most robot–wall contacts a robot had at any physics step.
        new_robot_pairs: robot–robot contacts that began during the step (collisions).
        new_wall_hits: robot–wall contacts that began during the step.
    """

    robot: np.ndarray
    wall: np.ndarray
    new_robot_pairs: int = 0
    new_wall_hits: int = 0


class World:
    """A pymunk space with N robots and static walls; rebuilt from scratch for every episode.

    Args:
        positions: (N, 2) start positions, m.
        masses: (N,) kg. damping: (N,) N·s/m. radius: body radius, m.
        walls: rectangles (x_min, x_max, y_min, y_max), m.
        dt: physics step, s. iterations, collision_slop, spatial_hash: pymunk settings.
        overlap_correction: fraction of a contact's overlap removed per physics step.
    """

    def __init__(
        self,
        positions: np.ndarray,
        masses: np.ndarray,
        damping: np.ndarray,
        radius: float,
        walls: list[tuple[float, float, float, float]],
        dt: float,
        iterations: int = 10,
        collision_slop: float = 1e-4,
        spatial_hash: bool = False,
        overlap_correction: float = 0.3,
    ) -> None:
        self.dt = float(dt)
        self.radius = float(radius)
        self.space = pymunk.Space()
        self.space.iterations = iterations
        self.space.collision_slop = collision_slop
        # pymunk's collision_bias is the overlap left after one second: remove this fraction per step.
        # A robot pressed on a wall by u then rests u·dt²/(M·c) + slop deep (0.8 mm at 200 N, 1 ms).
        self.space.collision_bias = (1.0 - overlap_correction) ** (1.0 / self.dt)
        self.space.damping = 1.0
        # pymunk creates the static body on first access; do it now so that the native body
        # records (which then include it) have one length for the life of the world
        self._static_id = self.space.static_body.id
        if spatial_hash:
            self.space.use_spatial_hash(4.0 * radius, max(1000, 4 * len(positions)))
        self.walls = [tuple(map(float, w)) for w in walls]
        boxes = np.array(self.walls, dtype=float).reshape(-1, 4)
        self._box_lo, self._box_hi = np.ascontiguousarray(boxes[:, [0, 2]]), np.ascontiguousarray(boxes[:, [1, 3]])
        for x0, x1, y0, y1 in self.walls:
            verts = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
            shape = pymunk.Poly(self.space.static_body, verts)
            shape.collision_type = WALL_TYPE
            shape.friction = 0.0
            shape.elasticity = 0.0
            self.space.add(shape)
        self._bodies: list[pymunk.Body] = []
        self._masses = np.empty(0)
        self._damping = np.empty(0)
        self._read_buf = pb.Buffer()
        self._arb_buf = pb.Buffer()
        order = np.lexsort((positions[:, 1], positions[:, 0]))
        rows = np.empty(len(positions), dtype=int)
        for k, i in enumerate(order):
            rows[i] = k
        # Bodies go in sorted by start position; rows keep the caller's order.
        created = [self._make_body(positions[i], masses[i], damping[i]) for i in order]
        self._bodies = [created[rows[i]] for i in range(len(positions))]
        self._masses = np.asarray(masses, dtype=float).copy()
        self._damping = np.asarray(damping, dtype=float).copy()
        self._reindex()

    def _make_body(self, position: np.ndarray, mass: float, damping: float) -> pymunk.Body:
        body = pymunk.Body(float(mass), float("inf"))
        body.position = (float(position[0]), float(position[1]))
        shape = pymunk.Circle(body, self.radius)
        shape.collision_type = ROBOT_TYPE
        shape.friction = 0.0
        shape.elasticity = 0.0
        self.space.add(body, shape)
        return body

    def _reindex(self) -> None:
        """Recompute the native iteration order of bodies (changes when bodies leave)."""
        buf = pb.Buffer()
        pb.get_space_bodies(self.space, _IDS, buf)
        native_ids = np.frombuffer(buf.int_buf(), dtype=np.int64).copy()
        row_of_id = {b.id: i for i, b in enumerate(self._bodies)}
        # native position k holds robot row native_rows[k]; static records (walls) map to -1.
        self._native_rows = np.array([row_of_id.get(int(i), -1) for i in native_ids], dtype=int)
        self._native_robot = self._native_rows >= 0
        self._row_native = np.empty(len(self._bodies), dtype=int)
        self._row_native[self._native_rows[self._native_robot]] = np.flatnonzero(self._native_robot)
        self._sorted_ids = np.array(sorted(row_of_id), dtype=np.int64)
        self._sorted_rows = np.array([row_of_id[i] for i in self._sorted_ids], dtype=int)
        # The velocity written back each physics step: a buffer over this array (pymunk reads it in place).
        self._velocity = np.zeros((len(native_ids), 2))
        self._velocity_buf = pb.Buffer()
        self._velocity_buf.set_float_buf(self._velocity)
        self._native_u = np.zeros_like(self._velocity)
        self._accel = np.zeros_like(self._velocity)
        robot_rows = self._native_rows[self._native_robot]
        self._native_beta = np.zeros((len(native_ids), 1))
        self._native_beta[self._native_robot, 0] = self._damping[robot_rows]
        # dt / M per native record; 0 for the static body, which never moves
        self._native_dt_m = np.zeros((len(native_ids), 1))
        self._native_dt_m[self._native_robot, 0] = self.dt / self._masses[robot_rows]
        self._robot_native = robot_rows

    @property
    def num_robots(self) -> int:
        return len(self._bodies)

    @property
    def masses(self) -> np.ndarray:
        """(N,) true masses, kg (evaluation only: the controller is not given them)."""
        return self._masses

    @property
    def damping(self) -> np.ndarray:
        """(N,) true damping coefficients β_i, N·s/m (evaluation only)."""
        return self._damping

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities, each (N, 2), m and m/s, in row order."""
        buf = self._read_buf
        buf.clear()
        pb.get_space_bodies(self.space, _READ, buf)
        data = np.frombuffer(buf.float_buf(), dtype=np.float64).reshape(-1, 4)[self._row_native]
        return data[:, 0:2].copy(), data[:, 2:4].copy()

    def set_velocities(self, velocities: np.ndarray) -> None:
        """Set every robot's velocity (N, 2), m/s, rows in row order (one batched write)."""
        self._velocity[:] = 0.0
        self._velocity[self._native_robot] = velocities[self._robot_native]
        pb.set_space_bodies(self.space, pb.BodyFields.VELOCITY, self._velocity_buf)

    def _velocities(self) -> np.ndarray:
        buf = self._read_buf
        buf.clear()
        pb.get_space_bodies(self.space, pb.BodyFields.VELOCITY, buf)
        return np.frombuffer(buf.float_buf(), dtype=np.float64).reshape(-1, 2)

    def step(self, forces: np.ndarray, substeps: int) -> Contacts:
        """Hold ``forces`` (N, 2), N, for ``substeps`` physics steps; return the contacts seen."""
        n = self.num_robots
        native_u, beta = self._native_u, self._native_beta
        native_u[self._native_robot] = forces[self._robot_native]
        contacts = Contacts(np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64))
        accel, vel, dt_m = self._accel, self._velocity, self._native_dt_m
        for _ in range(substeps):
            v = self._velocities()
            # v ← v + dt (u − β v) / M, then pymunk moves x with it and resolves contacts
            np.multiply(beta, v, out=accel)
            np.subtract(native_u, accel, out=accel)
            np.multiply(accel, dt_m, out=accel)
            np.add(v, accel, out=vel)
            pb.set_space_bodies(self.space, pb.BodyFields.VELOCITY, self._velocity_buf)
            self.space.step(self.dt)
            self._collect_contacts(contacts)
        return contacts

    def _collect_contacts(self, out: Contacts) -> None:
        buf = self._arb_buf
        buf.clear()
        pb.get_space_arbiters(self.space, _ARB, buf)
        ints = np.frombuffer(buf.int_buf(), dtype=np.int64)
        if ints.size == 0:
            return
        ints = ints.reshape(-1, 4)
        ints = ints[ints[:, 3] > 0]
        a, b, first = self._rows_of(ints[:, 0]), self._rows_of(ints[:, 1]), ints[:, 2].astype(bool)
        pair = (a >= 0) & (b >= 0)
        wall = (a >= 0) ^ (b >= 0)
        robot_count = np.bincount(np.concatenate([a[pair], b[pair]]), minlength=self.num_robots)
        wall_rows = np.where(a >= 0, a, b)[wall]
        wall_count = np.bincount(wall_rows, minlength=self.num_robots)
        np.maximum(out.robot, robot_count, out=out.robot)
        np.maximum(out.wall, wall_count, out=out.wall)
        out.new_robot_pairs += int(np.count_nonzero(first & pair))
        out.new_wall_hits += int(np.count_nonzero(first & wall))

    def _rows_of(self, ids: np.ndarray) -> np.ndarray:
        pos = np.searchsorted(self._sorted_ids, ids)
        pos = np.clip(pos, 0, len(self._sorted_ids) - 1)
        found = self._sorted_ids[pos] == ids
        return np.where(found, self._sorted_rows[pos], -1)

    def remove(self, rows: np.ndarray) -> None:
        """Remove the robots at ``rows``; later rows shift down, order otherwise kept."""
        rows = set(int(r) for r in np.atleast_1d(rows))
        for r in sorted(rows):
            body = self._bodies[r]
            self.space.remove(body, *body.shapes)
        keep = [i for i in range(self.num_robots) if i not in rows]
        self._bodies = [self._bodies[i] for i in keep]
        self._masses, self._damping = self._masses[keep], self._damping[keep]
        self._reindex()

    def add(self, position: np.ndarray, mass: float, damping: float) -> None:
        """Append a robot at rest at ``position`` (2,), m, as the last row."""
        self._bodies.append(self._make_body(np.asarray(position, dtype=float), mass, damping))
        self._masses = np.append(self._masses, float(mass))
        self._damping = np.append(self._damping, float(damping))
        self._reindex()

    def wall_vectors(self, positions: np.ndarray, max_range: float, compiled: bool = False
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Vector (N, 2) from each position to its nearest wall point and its length (N,), m.

        Walls farther than ``max_range`` (or none) read as a zero vector at distance ``max_range``.
        ``compiled`` runs the numba kernel (same values).
        """
        n = positions.shape[0]
        if not self.walls or n == 0:
            return np.zeros((n, 2)), np.full(n, float(max_range))
        if compiled:
            return kernels.wall_vectors(positions, self._box_lo, self._box_hi, max_range)
        # clamp every position into every box at once: (N, W, 2)
        d_vec = np.clip(positions[:, None, :], self._box_lo, self._box_hi) - positions[:, None, :]
        d2 = np.einsum("nwi,nwi->nw", d_vec, d_vec)
        k = np.argmin(d2, axis=1)
        rows = np.arange(n)
        vec, dist = d_vec[rows, k], np.sqrt(d2[rows, k])
        far = dist >= max_range
        vec[far], dist[far] = 0.0, max_range
        return vec, dist

    def inside_walls(self, positions: np.ndarray) -> np.ndarray:
        """Boolean (N,): robot centre strictly inside a wall rectangle."""
        inside = np.zeros(positions.shape[0], dtype=bool)
        for x0, x1, y0, y1 in self.walls:
            inside |= (positions[:, 0] > x0) & (positions[:, 0] < x1) & (positions[:, 1] > y0) & (positions[:, 1] < y1)
        return inside
