"""The pymunk world: robots as circle bodies, walls as static boxes, integrated by semi-implicit Euler.

Each robot obeys ``M_i ẍ_i + β_i ẋ_i = u_i`` in free space. pymunk's own step moves a body
with the velocity it has *before* the step and only then adds ``F/M·dt`` to the velocity, which
is explicit Euler for a force set before the step: an undamped oscillator gains energy by
``1 + ω²dt²`` per step, and the paper's stiff region forces make the square chatter. So the
velocity is updated here, before each physics step, from the control force and the model
damping, ``v ← v + dt (u − β v) / M``, and written back through ``pymunk.batch``; the bodies'
pymunk force stays zero and pymunk's global damping off. pymunk then moves the bodies with the
new velocity, ``x ← x + dt v`` (semi-implicit, or symplectic, Euler: first order, bounded energy
error), and resolves robot–robot and robot–wall contacts, which stay hard.

One world holds K independent swarms in one pymunk space, swarm k shifted by ``offsets[k]`` so
that they never meet, with its own copy of the walls; positions in and out are each swarm's own
(local) frame. Robots of swarms k and j collide only if k ≡ j (mod 31) (pymunk's collision
categories), so even a lost robot cannot touch a neighbouring swarm. Rows are robots ordered by
swarm, each swarm a contiguous block in the order its robots were given; all body I/O goes
through ``pymunk.batch``, one call per field set, with buffers made once
(:class:`~swarm_region_env.pymunk_native.Buffer`, which frees its C arrays). Bodies of a swarm
enter pymunk in a label-free order (sorted by start position), so relabelling the robots cannot
change the solver's order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pymunk
import pymunk.batch as pb

from swarm_region_env.backend import Backend, make_backend
from swarm_region_env.pymunk_native import Buffer

ROBOT_TYPE = 1
WALL_TYPE = 2
_CATEGORIES = 31  # pymunk has 32 category bits

_POS_VEL = pb.BodyFields.POSITION | pb.BodyFields.VELOCITY
_VEL = pb.BodyFields.VELOCITY  # enum members cost a lookup per use
_AF = pb.ArbiterFields
_ARB = _AF.BODY_A_ID | _AF.BODY_B_ID | _AF.IS_FIRST_CONTACT | _AF.CONTACT_COUNT


@dataclass
class Contacts:
    """Contacts over one env step (several physics steps).

    Attributes:
        robot: (R,) most robot–robot contacts a robot had at any physics step.
        wall: (R,) most robot–wall contacts a robot had at any physics step.
        new_robot_pairs: (K,) robot–robot contacts that began during the step (collisions), per swarm.
        new_wall_hits: (K,) robot–wall contacts that began during the step, per swarm.
        mean_force: (R, 2) the force applied to each robot, averaged over the physics steps, N.
    """

    robot: np.ndarray
    wall: np.ndarray
    new_robot_pairs: np.ndarray
    new_wall_hits: np.ndarray
    mean_force: np.ndarray


@dataclass(frozen=True)
class VelocityCommand:
    """A commanded velocity (R, 2), m/s, tracked by each robot's P loop at every physics step:
    u = gain (v_cmd − v), saturated to ‖u‖ ≤ u_max (gain in N·s/m, u_max in N)."""

    target: np.ndarray
    gain: float
    u_max: float


class World:
    """A pymunk space with K swarms of robots and their walls; see the module docstring.

    Args:
        radius: body radius, m. walls: rectangles (x_min, x_max, y_min, y_max), m, per swarm.
        dt: physics step, s. iterations, collision_slop, spatial_hash: pymunk settings.
        overlap_correction: fraction of a contact's overlap removed per physics step.
        offsets: (K, 2) where each swarm's frame sits in the space, m (default: one swarm at 0).
        backend: the :class:`~swarm_region_env.backend.Backend` whose kernels the world steps with (the
            velocity update, the P loop of a velocity command, contact counting, body rows); the package's
            by default.
    """

    def __init__(
        self,
        radius: float,
        walls: list[tuple[float, float, float, float]],
        dt: float,
        iterations: int = 10,
        collision_slop: float = 1e-4,
        spatial_hash: bool = False,
        overlap_correction: float = 0.3,
        offsets: np.ndarray | None = None,
        backend: Backend | None = None,
    ) -> None:
        self.dt = float(dt)
        backend = make_backend() if backend is None else backend
        self._update, self._track = backend.velocity_update, backend.track_velocity
        self._count_contacts, self._rows_of = backend.count_contacts, backend.rows_of
        self.radius = float(radius)
        self.offsets = np.zeros((1, 2)) if offsets is None else np.asarray(offsets, dtype=float).reshape(-1, 2)
        self.num_swarms = len(self.offsets)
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
            self.space.use_spatial_hash(4.0 * radius, 1000)
        self.walls = [tuple(map(float, w)) for w in walls]
        boxes = np.array(self.walls, dtype=float).reshape(-1, 4)
        self._box_lo, self._box_hi = np.ascontiguousarray(boxes[:, [0, 2]]), np.ascontiguousarray(boxes[:, [1, 3]])
        for k, (ox, oy) in enumerate(self.offsets):
            for x0, x1, y0, y1 in self.walls:
                verts = [(x0 + ox, y0 + oy), (x1 + ox, y0 + oy), (x1 + ox, y1 + oy), (x0 + ox, y1 + oy)]
                shape = pymunk.Poly(self.space.static_body, verts)
                shape.collision_type = WALL_TYPE
                shape.friction = 0.0
                shape.elasticity = 0.0
                shape.filter = self._filter(k)
                self.space.add(shape)
        self._bodies: list[pymunk.Body] = []
        self._ids = np.empty(0, dtype=np.int64)
        self.swarm = np.empty(0, dtype=np.int64)  # (R,) swarm of each row
        self._masses = np.empty(0)
        self._damping = np.empty(0)
        # Made once: pymunk never frees a Buffer's C arrays (pymunk_native's Buffer does, but a reset,
        # join or leave should not allocate at all). The velocity and placement buffers are repointed at
        # each new array (set_float_buf allocates nothing).
        self._read_buf, self._arb_buf = Buffer(), Buffer()
        self._velocity_buf, self._place_buf = Buffer(), Buffer()
        self._reindex()

    @classmethod
    def of(cls, positions: np.ndarray, masses: np.ndarray, damping: np.ndarray, radius: float,
           walls: list[tuple[float, float, float, float]], dt: float, **settings) -> World:
        """A world of one swarm with these robots: positions (N, 2), m; masses (N,), kg; damping (N,), N·s/m."""
        world = cls(radius, walls, dt, **settings)
        world.add_swarm(0, positions, masses, damping)
        return world

    def _filter(self, k: int) -> pymunk.ShapeFilter:
        bit = 1 << (k % _CATEGORIES)
        return pymunk.ShapeFilter(categories=bit, mask=bit)

    # ----- building -------------------------------------------------------------------

    def add_swarm(self, k: int, positions: np.ndarray, masses: np.ndarray, damping: np.ndarray) -> None:
        """Append robots (n, 2) (swarm k's frame, m) with masses (n,), kg, and damping (n,), N·s/m,
        at the end of swarm k's rows, entering pymunk in the order of their positions."""
        positions = np.asarray(positions, dtype=float).reshape(-1, 2)
        order = np.lexsort((positions[:, 1], positions[:, 0]))
        created = {int(i): self._make_body(k, positions[i], masses[i], damping[i]) for i in order}
        at = int(np.searchsorted(self.swarm, k, side="right"))
        bodies = [created[i] for i in range(len(positions))]
        self._bodies[at:at] = bodies
        self._ids = np.insert(self._ids, at, [b.id for b in bodies])
        self.swarm = np.insert(self.swarm, at, np.full(len(bodies), k, dtype=np.int64))
        self._masses = np.insert(self._masses, at, np.asarray(masses, dtype=float))
        self._damping = np.insert(self._damping, at, np.asarray(damping, dtype=float))
        self._reindex()

    def add(self, k: int, position: np.ndarray, mass: float, damping: float) -> None:
        """Append one robot at rest at ``position`` (2,), m, as the last row of swarm k."""
        self.add_swarm(k, np.asarray(position, dtype=float)[None], np.array([mass]), np.array([damping]))

    def remove(self, rows: np.ndarray) -> None:
        """Remove the robots at ``rows``; the other rows keep their order."""
        gone = np.zeros(self.num_robots, dtype=bool)
        gone[np.atleast_1d(rows).astype(int)] = True
        for r in np.flatnonzero(gone):
            body = self._bodies[r]
            self.space.remove(body, *body.shapes)
        keep = ~gone
        self._bodies = [b for b, k in zip(self._bodies, keep, strict=True) if k]
        self._ids, self.swarm = self._ids[keep], self.swarm[keep]
        self._masses, self._damping = self._masses[keep], self._damping[keep]
        self._reindex()

    def place(self, rows: np.ndarray, positions: np.ndarray, masses: np.ndarray, damping: np.ndarray) -> None:
        """Move existing robots at ``rows`` to ``positions`` (their swarm's frame, m), at rest, with new
        masses and damping (a swarm's reset without new bodies)."""
        rows = np.asarray(rows, dtype=int)
        data = self._records(_POS_VEL, 4)
        x, v = data[:, 0:2].copy(), data[:, 2:4].copy()
        native = self._row_native[rows]
        x[native] = positions + self.offsets[self.swarm[rows]]
        v[native] = 0.0
        self._write_native(x, v)
        masses, damping = np.asarray(masses, dtype=float), np.asarray(damping, dtype=float)
        changed = np.flatnonzero(self._masses[rows] != masses)
        for i in changed:
            self._bodies[rows[i]].mass = float(masses[i])
        self._masses[rows], self._damping[rows] = masses, damping
        self._refresh_parameters()

    def _make_body(self, k: int, position: np.ndarray, mass: float, damping: float) -> pymunk.Body:
        body = pymunk.Body(float(mass), float("inf"))
        body.position = (float(position[0] + self.offsets[k, 0]), float(position[1] + self.offsets[k, 1]))
        shape = pymunk.Circle(body, self.radius)
        shape.collision_type = ROBOT_TYPE
        shape.friction = 0.0
        shape.elasticity = 0.0
        shape.filter = self._filter(k)
        self.space.add(body, shape)
        return body

    def _reindex(self) -> None:
        """Map pymunk's native body order (which changes when bodies come and go) to rows."""
        buf = self._read_buf
        buf.clear()
        pb.get_space_bodies(self.space, pb.BodyFields.BODY_ID, buf)
        native_ids = np.frombuffer(buf.int_buf(), dtype=np.int64).copy()
        self._sorted = np.argsort(self._ids, kind="stable")
        self._sorted_ids = self._ids[self._sorted]
        native_rows = self._rows_of(native_ids, self._sorted_ids, self._sorted)  # −1 for the static body
        self._native_robot = native_rows >= 0
        self._robot_native = native_rows[self._native_robot]  # row of each robot record, in native order
        self._row_native = np.empty(self.num_robots, dtype=np.int64)
        self._row_native[self._robot_native] = np.flatnonzero(self._native_robot)
        # The velocity written back each physics step: a buffer over this array (pymunk reads it in place).
        self._velocity = np.zeros((len(native_ids), 2))
        self._velocity_buf.set_float_buf(self._velocity)
        self._native_u = np.zeros_like(self._velocity)
        self._refresh_parameters()

    def _refresh_parameters(self) -> None:
        n_native = len(self._native_robot)
        rows = self._robot_native
        self._native_beta = np.zeros((n_native, 1))
        self._native_beta[self._native_robot, 0] = self._damping[rows]
        # dt / M per native record; 0 for the static body, which never moves
        self._native_dt_m = np.zeros((n_native, 1))
        self._native_dt_m[self._native_robot, 0] = self.dt / self._masses[rows]

    # ----- reading and stepping ---------------------------------------------------------

    @property
    def num_robots(self) -> int:
        return len(self._bodies)

    @property
    def masses(self) -> np.ndarray:
        """(R,) true masses, kg (evaluation only: the controller is not given them)."""
        return self._masses

    @property
    def damping(self) -> np.ndarray:
        """(R,) true damping coefficients β_i, N·s/m (evaluation only)."""
        return self._damping

    def _records(self, fields, width: int) -> np.ndarray:
        """(B, width) float64: ``fields`` of every body in pymunk's order (a view of the read buffer,
        which the next read rewrites)."""
        buf = self._read_buf
        buf.clear()
        pb.get_space_bodies(self.space, fields, buf)
        return np.frombuffer(buf.float_buf(), dtype=np.float64).reshape(-1, width)

    def _write_native(self, x: np.ndarray, v: np.ndarray) -> None:
        self._placed = data = np.ascontiguousarray(np.hstack([x, v]))  # pymunk reads it through the buffer
        self._place_buf.set_float_buf(data)
        pb.set_space_bodies(self.space, _POS_VEL, self._place_buf)

    def native(self) -> np.ndarray:
        """(B, 4) position and velocity of every body in pymunk's own order (an array the next read
        rewrites: a view of the read buffer); :attr:`row_native` gives each row's record."""
        return self._records(_POS_VEL, 4)

    @property
    def row_native(self) -> np.ndarray:
        """(R,) int64: the record of each row in :meth:`native`."""
        return self._row_native

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities, each (R, 2), m and m/s, in row order and each swarm's frame."""
        data = self._records(_POS_VEL, 4)[self._row_native]
        x = data[:, 0:2].copy()
        if self.num_swarms > 1:
            x -= self.offsets[self.swarm]
        return x, data[:, 2:4].copy()

    def set_velocities(self, velocities: np.ndarray, rows: np.ndarray | None = None) -> None:
        """Set the velocities (n, 2), m/s, of ``rows`` (default: every robot, in row order)."""
        self._velocity[:] = self._records(_VEL, 2)
        native = self._row_native if rows is None else self._row_native[np.asarray(rows, dtype=int)]
        self._velocity[native] = velocities
        pb.set_space_bodies(self.space, _VEL, self._velocity_buf)

    def step(self, command: np.ndarray | VelocityCommand, substeps: int) -> Contacts:
        """Advance ``substeps`` physics steps; return the contacts seen.

        Args:
            command: forces (R, 2), N, held over the steps, or a :class:`VelocityCommand` whose
                P loop is evaluated at every physics step.
        """
        n = self.num_robots
        native_u, beta = self._native_u, self._native_beta
        vel, dt_m = self._velocity, self._native_dt_m
        track = isinstance(command, VelocityCommand)
        if track:
            target = np.zeros_like(native_u)
            target[self._native_robot] = command.target[self._robot_native]
            force_sum = np.zeros_like(native_u)
        else:
            native_u[self._row_native] = command  # the static body's record stays 0
        K = self.num_swarms
        robot, wall, new_pairs, new_walls = (np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64),
                                             np.zeros(K, dtype=np.int64), np.zeros(K, dtype=np.int64))
        scratch = np.empty((2, n), dtype=np.int64)
        counts = (robot, wall, new_pairs, new_walls)
        buf, count, ids, rows, swarm = self._arb_buf, self._count_contacts, self._sorted_ids, self._sorted, self.swarm
        for _ in range(substeps):
            v = self._records(_VEL, 2)
            # v ← v + dt (u − β v) / M (u from the P loop of a velocity command), then pymunk moves x
            # with it and resolves contacts
            if track:
                self._track(v, target, float(command.gain), float(command.u_max), beta, dt_m, vel, force_sum)
            else:
                self._update(v, native_u, beta, dt_m, vel)
            pb.set_space_bodies(self.space, _VEL, self._velocity_buf)
            self.space.step(self.dt)
            buf.clear()
            pb.get_space_arbiters(self.space, _ARB, buf)
            count(np.frombuffer(buf.int_buf(), dtype=np.int64), ids, rows, swarm, counts, scratch)
        if track:
            mean = (force_sum / substeps)[self._row_native]
        else:
            mean = np.asarray(command, dtype=float)
        return Contacts(robot, wall, new_pairs, new_walls, mean)

    # ----- walls --------------------------------------------------------------------------

    @property
    def wall_boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corners (W, 2) of the wall rectangles, m (each swarm's frame)."""
        return self._box_lo, self._box_hi
