"""Scenario configuration: one documented default, validated with pydantic.

A config is built in layers, later ones overriding earlier ones key by key:
the defaults below (they are the paper's door_circle scenario), the scenario's
YAML file in ``configs/``, an optional user YAML path or dict, then keyword
overrides (``num_robots=300``, ``substeps=2``, ``robot={"radius": 0.04}`` or the
dotted form ``"robot.radius"``). Values marked *(chosen)* are not in the paper.
Units: m, s, kg, N, rad.
"""

from __future__ import annotations

import copy
import inspect
import itertools
import math
import os
import re
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from swarm_region_env import packing, regions
from swarm_region_env.errors import ConfigError
from swarm_region_env.schedules import RAMPS, RampKind, Schedule


def _value_or_range(v: float | tuple[float, float], strict: bool) -> float | tuple[float, float]:
    """A value, or a range [lo, hi] drawn from per episode, above zero (``strict``) or at least zero."""
    values = v if isinstance(v, tuple) else (v,)
    positive = all(x > 0 if strict else x >= 0 for x in values)
    if not positive or (isinstance(v, tuple) and v[0] > v[1]):
        sign = ">" if strict else "≥"
        raise ValueError(f"must be {sign} 0, or a range [lo, hi] with 0 {'<' if strict else '≤'} lo ≤ hi")
    return v


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class RobotConfig(_Strict):
    """Robot body and its (hidden from the controller) dynamics M ẍ + β ẋ = u."""

    radius: float = Field(0.05, gt=0, description="body radius, m (chosen)")
    mass: float | tuple[float, float] = Field(
        1.0, description="M_i in kg, or [lo, hi] drawn per robot by the seed (chosen)"
    )
    damping: float | tuple[float, float] = Field(
        0.5, description="β_i in N·s/m, or [lo, hi] drawn per robot by the seed (chosen)"
    )

    @field_validator("mass")
    @classmethod
    def _mass_positive_or_range(cls, v: float | tuple[float, float]) -> float | tuple[float, float]:
        return _value_or_range(v, strict=True)

    @field_validator("damping")
    @classmethod
    def _damping_nonnegative_or_range(cls, v: float | tuple[float, float]) -> float | tuple[float, float]:
        return _value_or_range(v, strict=False)


class RegionConfig(_Strict):
    """Region shape in its own frame y; sizes in m. Which sizes apply depends on ``shape``: the
    parameters of its constructor in :data:`regions.SHAPES` (``regions.register_shape`` adds one)."""

    shape: str = Field("circle", description="a shape of regions.SHAPES: circle, ellipse, square, ring, "
                       "superellipse, or one registered with regions.register_shape")
    radius: float = Field(1.5, gt=0, description="circle radius")
    a: float = Field(1.0, gt=0, description="ellipse/ring/superellipse semi-axis along y1")
    b: float = Field(2.25, gt=0, description="ellipse/ring/superellipse semi-axis along y2")
    c: float = Field(0.5, gt=0, description="ring hole semi-axis along y1")
    d: float = Field(2.0, gt=0, description="ring hole semi-axis along y2")
    half_side: float = Field(1.4, gt=0, description="square half side (side 2.8 m)")
    p: int = Field(4, ge=2, description="superellipse exponent, even")
    # (name, value) pairs, sorted, so that the config stays hashable; written as a mapping in YAML
    params: tuple[tuple[str, float], ...] = Field(
        (), description="a registered shape's parameters that are not fields above: {name: value}")

    @field_validator("params", mode="before")
    @classmethod
    def _params_from_mapping(cls, v: Any) -> Any:
        return tuple(sorted(v.items())) if isinstance(v, dict) else v

    @property
    def shape_params(self) -> dict[str, float]:
        """``params`` as a dict."""
        return dict(self.params)

    def _arguments(self) -> dict[str, Any]:
        shape = regions.SHAPES[self.shape]
        fields = type(self).model_fields
        args, missing = {}, []
        for name, param in shape.parameters.items():
            if name in fields and name != "params":
                args[name] = getattr(self, name)
            elif name in self.shape_params:
                args[name] = self.shape_params[name]
            elif param.default is inspect.Parameter.empty:
                missing.append(name)
        if missing:
            raise ValueError(f"shape {self.shape!r} needs params: {', '.join(missing)}")
        unused = sorted(set(self.shape_params) - set(shape.parameters))
        if unused:
            raise ValueError(f"params {unused} are not parameters of shape {self.shape!r}; "
                             f"its parameters: {', '.join(shape.parameters)}")
        return args

    def build(self) -> regions.Region:
        """The region objects with analytic gradients and Hessians."""
        return regions.SHAPES[self.shape].build(**self._arguments())

    @field_validator("shape")
    @classmethod
    def _known_shape(cls, v: str) -> str:
        if v not in regions.SHAPES:
            raise ValueError(f"unknown shape {v!r}; allowed: {', '.join(regions.SHAPES)}")
        return v

    @model_validator(mode="after")
    def _check_shape(self) -> RegionConfig:
        try:
            self.build()
        except ValueError as err:
            raise ValueError(str(err)) from None
        return self

    def scaled(self, c: float) -> dict[str, Any]:
        """This region's config data with every length (m) times c."""
        data = self.model_dump()
        for key in ("radius", "a", "b", "c", "d", "half_side"):
            data[key] *= c
        lengths = regions.SHAPES[self.shape].lengths
        data["params"] = {k: v * c if k in lengths else v for k, v in self.params}
        return data


class ScheduleConfig(_Strict):
    """Knots [[t, value], ...] (t in s, strictly increasing); held outside, ramped between."""

    knots: tuple[tuple[float, float], ...] = Field(min_length=1)
    ramp: RampKind = "quintic"

    def build(self) -> Schedule:
        return Schedule.from_knots(list(self.knots), self.ramp)

    @model_validator(mode="after")
    def _check(self) -> ScheduleConfig:
        times = [k[0] for k in self.knots]
        if any(t1 <= t0 for t0, t1 in itertools.pairwise(times)):
            raise ValueError(f"knot times must increase strictly, got {times}")
        return self


def _hold(value: float) -> ScheduleConfig:
    return ScheduleConfig(knots=((0.0, value),))


_DOOR_SCALE = ScheduleConfig(knots=((4.0, 1.0), (8.0, 0.5), (10.0, 0.5), (14.0, 1.0)))


class MotionConfig(_Strict):
    """Region motion: centre x_o(t) = start + velocity·t, rotation θ(t), scalings s1(t), s2(t)."""

    start: tuple[float, float] = (0.0, 0.0)
    velocity: tuple[float, float] = (1.0, 0.0)
    theta: ScheduleConfig = Field(default_factory=lambda: _hold(0.0))
    s1: ScheduleConfig = _DOOR_SCALE
    s2: ScheduleConfig = _DOOR_SCALE

    @model_validator(mode="after")
    def _positive_scale(self) -> MotionConfig:
        for name in ("s1", "s2"):
            if any(v <= 0 for _, v in getattr(self, name).knots):
                raise ValueError(f"{name}: scaling values must be > 0")
        return self


class ObstacleConfig(_Strict):
    """A wall slab x1 ∈ [x_min, x_max] across |x2| ≤ extent with an opening |x2| < opening.

    ``door`` and ``tunnel`` are the same geometry with the paper's two sizes.
    """

    kind: Literal["none", "door", "tunnel"] = "door"
    x_min: float = 8.0
    x_max: float = 9.0
    opening: float = Field(1.0, gt=0, description="half width of the gap, m (chosen)")
    extent: float = Field(5.0, gt=0, description="walls reach |x2| = extent, m (chosen)")

    @model_validator(mode="after")
    def _check(self) -> ObstacleConfig:
        if self.x_max <= self.x_min:
            raise ValueError(f"x_max ({self.x_max}) must exceed x_min ({self.x_min})")
        if self.extent <= self.opening:
            raise ValueError(f"extent ({self.extent}) must exceed opening ({self.opening})")
        return self

    def boxes(self) -> list[tuple[float, float, float, float]]:
        """Wall rectangles (x_min, x_max, y_min, y_max) in m."""
        if self.kind == "none":
            return []
        return [
            (self.x_min, self.x_max, self.opening, self.extent),
            (self.x_min, self.x_max, -self.extent, -self.opening),
        ]


class StartConfig(_Strict):
    """Start placement at t = 0: a jittered hexagonal packing inside the region, or a grid.

    ``hex``: the densest lattice spacing at which ``num_robots`` points fit inside the
    region at t = 0 with ``margin`` (m, region frame) from the boundary, randomly
    rotated and offset by the seed, jittered by ``jitter`` × spacing. ``grid``: the
    paper-literal 10×10 grid of pitch ``grid_spacing`` at ``grid_center``; far outside
    thin regions it makes the controller stiff (see the README). ``velocity``: ``rest`` (the
    paper's robots), or ``flow``, each robot moving as the region point it starts on.
    """

    kind: Literal["hex", "grid", "scatter"] = "hex"
    enlarge: float = Field(1.5, ge=1.0, description="scatter: draw in the region enlarged this many times, "
                           "so 1 − 1/enlarge² of the robots start outside (56 % at 1.5)")
    velocity: Literal["rest", "flow"] = Field(
        "rest", description="robots start at rest, or moving with the region (its velocity field at each robot)")
    jitter: float = Field(0.1, ge=0, le=0.3)
    margin: float = Field(0.0, ge=0)
    grid_spacing: float = Field(0.35, gt=0)
    grid_center: tuple[float, float] = (-0.5, 0.0)


class SensingConfig(_Strict):
    """What a robot observes of the others: K nearest within ``radius`` (m), walls within ``wall_range``."""

    radius: float = Field(0.45, gt=0, description="neighbour sensing radius, m (chosen, ≥ r·s at s ≤ 1.5)")
    k_neighbors: int = Field(12, ge=1, description="K, neighbour slots in the observation (chosen)")
    wall_range: float = Field(5.0, gt=0, description="walls farther than this read as absent, m (chosen)")


class ActionConfig(_Strict):
    """What a robot's action (2 values) commands, and its bounds.

    ``force``: the force u (the paper's); ``velocity``: a commanded world-frame velocity, tracked at
    every physics step by the robot's own P loop u = gain (v_cmd − v); ``flow_velocity``: a velocity
    relative to the region's flow at the robot (the velocity of the region point it sits on), along
    the region's rotated axes. Every force is saturated to ‖u‖ ≤ u_max. ``scale``: ``normalized``
    actions are Box([−1, 1]²) times the bound (u_max or v_max), ``physical`` ones are in N or m/s.
    """

    kind: Literal["force", "velocity", "flow_velocity"] = "force"
    scale: Literal["normalized", "physical"] = "normalized"
    u_max: float = Field(200.0, gt=0, description="force limit on ‖u_i‖, N (chosen)")
    v_max: float = Field(1.0, gt=0, description="bound of each velocity action component, m/s (chosen)")
    gain: float = Field(20.0, gt=0, description="P-loop gain of velocity actions, N·s/m (chosen: 50 ms on 1 kg)")


class RewardConfig(_Strict):
    """Weights of r_i = −Δt (w_region Σ k_l f⁺² + w_spacing Σ k_ij g⁺² + w_effort ‖u‖² + w_collision·contacts)."""

    w_region: float = Field(10.0, ge=0)
    w_spacing: float = Field(10.0, ge=0)
    w_effort: float = Field(1e-4, ge=0)
    w_collision: float = Field(1.0, ge=0)


class LearnerRewardConfig(_Strict):
    """Weights and scales of the learner's bounded reward (see :mod:`interfaces.learner`); each term is
    in [0, 1], so one step's reward is in [−(w_region + w_outside + w_spacing + w_collision + w_effort +
    w_formation), 0]."""

    w_region: float = Field(1.0, ge=0, description="saturating distance outside, sat(d / region_scale)")
    region_scale: float = Field(0.1, gt=0, description="d0: the distance outside (m) at which that term is ½")
    w_outside: float = Field(1.0, ge=0, description="1 while the robot is beyond inside_tolerance")
    w_spacing: float = Field(0.5, ge=0, description="saturating spacing violation, sat(Σ_j (g⁺/r²)² / spacing_scale)")
    spacing_scale: float = Field(0.1, gt=0, description="g0 of the spacing term")
    w_collision: float = Field(0.4, ge=0, description="1 while the robot touches a robot or a wall")
    w_effort: float = Field(0.1, ge=0, description="‖u‖² / u_max²")
    w_formation: float = Field(1.0, ge=0, description="weight of the formation indicator (see formation)")
    formation: Literal["crowded", "out_of_formation"] = Field(
        "crowded", description="what w_formation's indicator is 1 for: a neighbour closer than formation_spacing·r·s "
        "(crowded; w_outside covers the other half of the score), or the score's own test (out_of_formation: "
        "beyond inside_tolerance, touching a robot, or crowded)")
    shaping: float = Field(0.0, ge=0, description="weight of potential-based shaping γΦ(s') − Φ(s), Φ = −sat(d/d0)")
    gamma: float = Field(0.99, gt=0, lt=1, description="the learner's discount: the shaping's γ, and the default "
                         "lost penalty is the per-step bound / (1 − γ); train with a discount ≤ this")


class LearnerConfig(_Strict):
    """The learner interface (``interface: learner``): observation scales, the reward, lost robots."""

    velocity_scale: float = Field(1.0, gt=0, description="velocities in the observation are divided by this, m/s")
    clip: float = Field(5.0, gt=0, description="every observation value is clipped to ±clip")
    lost_distance: float = Field(1.0, gt=0, description="a robot farther outside than this (m) is lost: terminated")
    lost_penalty: float | None = Field(
        None, ge=0, description="paid once by a lost robot; None: the per-step bound / (1 − reward.gamma), the "
        "most a robot can lose by staying for a learner discounting by reward.gamma or less")
    reward: LearnerRewardConfig = LearnerRewardConfig()


class ControllerConfig(_Strict):
    """Gains of the paper's adaptive controller (baselines/), published with the scenario."""

    K_s: float = Field(1.0, gt=0, description="sliding gain K_s (times identity)")
    k_p: float = Field(100.0, gt=0)
    gamma: float = Field(15.0, ge=0, description="spacing weight γ")
    alpha: float = Field(5.0, ge=0, description="region weight α_i")
    L: tuple[float, float] = Field((0.05, 0.05), description="adaptation gains diag(L) for (M, β) (chosen)")
    theta_hat0: tuple[float, float] = Field((0.5, 0.0), description="initial estimate (M̂, β̂) (chosen)")


class PhysicsConfig(_Strict):
    """pymunk solver settings; the collision slop is in m (pymunk's default 0.1 is a robot diameter)."""

    iterations: int = Field(10, ge=1)
    collision_slop: float = Field(1e-4, ge=0)
    overlap_correction: float = Field(
        0.3, gt=0, lt=1, description="fraction of a contact's overlap pymunk removes per physics step (chosen; "
        "pymunk's default removes 10 % per step at 60 Hz, 0.6 % at 1 ms)")
    spatial_hash: bool = Field(False, description="pymunk spatial hash instead of the BB tree (large N)")


class EventConfig(_Strict):
    """A robot leaving (``leave``, by index) or joining (``join``, at ``position``) at ``time`` s."""

    time: float = Field(ge=0)
    kind: Literal["leave", "join"]
    robot: int | None = Field(None, ge=0)
    position: tuple[float, float] | None = None

    @model_validator(mode="after")
    def _check(self) -> EventConfig:
        if self.kind == "leave" and self.robot is None:
            raise ValueError("a 'leave' event needs 'robot' (the index of the robot that leaves)")
        if self.kind == "join" and self.position is None:
            raise ValueError("a 'join' event needs 'position' [x1, x2] in m")
        return self


class SwarmConfig(_Strict):
    """The whole scenario. Defaults reproduce the paper's door_circle scenario."""

    name: str = "door_circle"
    description: str = "circle region shrinks to pass a door (paper, section III)"
    kind: Literal["paper", "level", "custom"] = Field(
        "custom", description="what the scenario is: one of the paper's four simulations, a learning level, or "
        "anything else (a YAML or config that does not say; nothing is inferred from its interface)")
    num_robots: int = Field(100, ge=1)
    duration: float = Field(16.0, gt=0, description="episode length, s; all agents truncate then")
    max_cycles: int | None = Field(None, ge=1, description="if set, truncate after this many env steps instead")
    physics_dt: float = Field(0.002, gt=0, le=0.05, description="physics step, s (chosen: the longest step "
                              "whose ΔV matches eq. 20 within 1 %; see the README's control-period table)")
    substeps: int = Field(1, ge=1, description="physics steps per env.step; the action is held across them")
    start_time: float | tuple[float, float] = Field(
        0.0, description="the episode starts at this schedule time, s, or at one drawn from [lo, hi] by the "
        "seed each episode; it then lasts `duration`")
    interface: str = Field(
        "paper", description="what agents observe and are rewarded with: the paper's world-frame state and cost, "
        "the learner's region-frame observation and bounded reward, or any name registered with "
        "interfaces.register_interface")
    observation_clip: float | None = Field(
        None, gt=0, description="paper interface: clip positions and velocities in the observation and state to "
        "±this (m, m/s) so that every Box bound is finite; None leaves them unbounded")
    spacing_radius: float = Field(0.3, gt=0, description="r in g_ij = r² − ‖y_i − y_j‖², m")
    k_region: float = Field(1.0, ge=0, description="k_l, weight of each region constraint")
    k_spacing: float = Field(1.0, ge=0, description="k_ij, weight of each spacing pair")
    inside_tolerance: float = Field(0.02, ge=0, description="'inside' counts robots within this distance, m")
    formation_spacing: float = Field(
        0.9, gt=0, le=1, description="a robot is in formation (the benchmark's primary score) when within "
        "inside_tolerance of the region, touching no robot, and no neighbour closer than this × r·s (region "
        "frame: × r). Chosen: the paper's rule (≥ r·s) is soft and the controller's own rest state at capacity "
        "holds pairs at 0.87–0.98 r·s; 0.9 is the spacing every scenario is guaranteed room for (capacity_spacing)")
    capacity_spacing: float = Field(
        0.9, gt=0, le=1, description="the capacity counts robots kept at least this × r·s apart (chosen: the "
        "spacing is soft, and the paper's full regions settle at 0.88–0.98 r·s)")
    scale_geometry: bool = Field(
        False, description="scale region, walls and openings, start and path by √(num_robots / reference_robots), "
        "the paper's density for any N; applied when the config is loaded")
    reference_robots: int = Field(100, ge=1, description="the number of robots the scenario's geometry is for")
    geometry_scale: float = Field(1.0, gt=0, description="the factor scale_geometry applied (1: none); set by it")
    learner_reference_robots: int | None = Field(
        None, ge=1, description="with scale_geometry, the swarm size the learner's speeds and lengths are given "
        "for (action.v_max, learner.velocity_scale, learner.lost_distance, learner.reward.region_scale): they "
        "scale by √(num_robots / this), as the region's size and speed do, so that the task is the same at every "
        "N in the region's units; None: they stay as given")
    kernels: Literal["auto", "numba", "numpy"] = Field(
        "auto", description="compiled numba kernels for the step's hot loops; auto: when numba is installed"
    )
    action: ActionConfig = ActionConfig()
    robot: RobotConfig = RobotConfig()
    region: RegionConfig = RegionConfig()
    motion: MotionConfig = MotionConfig()
    obstacle: ObstacleConfig = ObstacleConfig()
    start: StartConfig = StartConfig()
    sensing: SensingConfig = SensingConfig()
    reward: RewardConfig = RewardConfig()
    learner: LearnerConfig = LearnerConfig()
    controller: ControllerConfig = ControllerConfig()
    physics: PhysicsConfig = PhysicsConfig()
    events: tuple[EventConfig, ...] = ()
    snapshots: tuple[float, ...] = Field((0.0, 4.0, 8.0, 10.0, 14.0, 16.0), description="paper's figure times, s")

    @property
    def control_dt(self) -> float:
        """Time between two env.step calls, s."""
        return self.physics_dt * self.substeps

    @property
    def num_steps(self) -> int:
        """Env steps per episode."""
        if self.max_cycles is not None:
            return self.max_cycles
        return max(1, round(self.duration / self.control_dt))

    @field_validator("interface")
    @classmethod
    def _known_interface(cls, v: str) -> str:
        from swarm_region_env.interfaces import INTERFACES  # the registry imports this module

        if v not in INTERFACES:
            raise ValueError(f"unknown interface {v!r}; allowed: {', '.join(sorted(INTERFACES))}")
        return v

    @field_validator("start_time")
    @classmethod
    def _start_range(cls, v: float | tuple[float, float]) -> float | tuple[float, float]:
        return _value_or_range(v, strict=False)

    @property
    def smallest_scale(self) -> float:
        """min over time and both axes of s1(t), s2(t) (ramps are monotone, so the least knot value)."""
        return min(v for sched in (self.motion.s1, self.motion.s2) for _, v in sched.knots)

    @property
    def capacity(self) -> int:
        """How many robots the region holds at its smallest scale with every pair at least
        ``capacity_spacing`` · r·s apart, and never closer than the bodies' diameter."""
        spacing = max(self.capacity_spacing * self.spacing_radius,
                      2.0 * self.robot.radius * 1.02 / self.smallest_scale)
        return _region_capacity(self.region, spacing)

    @model_validator(mode="after")
    def _check_events(self) -> SwarmConfig:
        for i, ev in enumerate(self.events):
            if ev.kind == "leave" and ev.robot >= self.num_robots + sum(e.kind == "join" for e in self.events):
                raise ValueError(f"events[{i}].robot = {ev.robot} does not exist (num_robots = {self.num_robots})")
        return self

    @model_validator(mode="after")
    def _check_capacity(self) -> SwarmConfig:
        if self.scale_geometry:  # checked on the scaled geometry, once load_config has applied it
            return self
        total = self.num_robots + sum(e.kind == "join" for e in self.events)
        cap = self.capacity
        if total > cap:
            joining = f" (num_robots = {self.num_robots} and {total - self.num_robots} joining)" if \
                total > self.num_robots else ""
            raise ValueError(
                f"num_robots: {total} robots{joining} exceed the capacity of the {self.region.shape} region: "
                f"it holds {cap} robots {self.capacity_spacing:g}·r·s apart at its smallest scale "
                f"s = {self.smallest_scale:g}. "
                f"Use num_robots ≤ {cap}, a bigger region, or scale_geometry: true (region, walls, start and "
                f"path scaled for {total} robots at the paper's density)")
        return self

    def with_scaled_geometry(self) -> SwarmConfig:
        """The config with ``scale_geometry`` applied: lengths of the region, the walls and their
        openings, the start, the path and joining positions times c = √(num_robots / reference_robots).
        Times, the spacing r, the robots and their sensing stay as they are, so the region reaches the
        walls at the same times, c times faster, holding the same density of robots. With
        ``learner_reference_robots`` set, the learner's speed bound, velocity scale, lost distance and
        reward length scale too, by √(num_robots / learner_reference_robots)."""
        if not self.scale_geometry:
            return self
        c = math.sqrt(self.num_robots / self.reference_robots)
        data = self.model_dump()
        data["region"] = self.region.scaled(c)
        for key in ("x_min", "x_max", "opening", "extent"):
            data["obstacle"][key] *= c
        for key in ("start", "velocity"):
            data["motion"][key] = [c * v for v in data["motion"][key]]
        data["start"]["grid_center"] = [c * v for v in data["start"]["grid_center"]]
        for ev in data["events"]:
            if ev["position"] is not None:
                ev["position"] = [c * v for v in ev["position"]]
        if self.learner_reference_robots is not None:
            # the learner's actuation and scales, given at learner_reference_robots (a factor of exactly 1 there)
            q = math.sqrt(self.num_robots / self.learner_reference_robots)
            data["action"]["v_max"] *= q
            for key in ("velocity_scale", "lost_distance"):
                data["learner"][key] *= q
            data["learner"]["reward"]["region_scale"] *= q
        data.update(scale_geometry=False, geometry_scale=self.geometry_scale * c)
        return SwarmConfig.model_validate(data)


class YamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader, reading numbers as YAML 1.2 does: ``1e-4`` is a float (YAML 1.1, PyYAML's
    default, reads it as the string '1e-4' and wants ``1.0e-4``)."""


YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?|[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)"
               r"|\.[0-9_]+(?:[eE][-+][0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))


def load_yaml(text: str) -> Any:
    """YAML text → Python values with :class:`YamlLoader` (safe; ``1e-4`` a float)."""
    return yaml.load(text, Loader=YamlLoader)  # a SafeLoader: no arbitrary objects


@lru_cache(maxsize=512)
def _region_capacity(region: RegionConfig, spacing: float) -> int:
    return packing.capacity(region.build(), spacing)


def configs_dir() -> Path:
    """Folder holding the scenario YAML files (inside the wheel, or the repository's ``configs/``)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "configs", here.parent / "configs"):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("scenario folder 'configs/' not found beside the package")


SCENARIO_KINDS = ("paper", "level", "custom")

# Folders searched for scenario YAMLs after the shipped ones: add_scenario_dir's, then those of the
# environment variable SWARM_REGION_SCENARIOS (os.pathsep-separated, so that the command line and
# worker processes see them too); a name found in an earlier folder wins.
_EXTRA_DIRS: list[Path] = []
SCENARIOS_ENV = "SWARM_REGION_SCENARIOS"


def add_scenario_dir(path: str | Path) -> None:
    """Make the ``*.yaml`` scenarios of ``path`` known by name, as the shipped ones are (they may
    ``extends:`` a shipped one). A new level is one YAML there; its name may not shadow a shipped one.

    Raises:
        ConfigError: the folder does not exist, or one of its names is already a scenario.
    """
    folder = Path(path).resolve()
    if not folder.is_dir():
        raise ConfigError(f"scenario folder {str(path)!r} not found")
    if folder in _EXTRA_DIRS:
        return
    clash = sorted(set(_scenario_files()) & {p.stem for p in folder.glob("*.yaml")})
    if clash:
        raise ConfigError(f"scenario folder {str(path)!r}: {', '.join(clash)} already exist; rename them")
    _EXTRA_DIRS.append(folder)


def remove_scenario_dir(path: str | Path) -> None:
    """Forget a folder given to :func:`add_scenario_dir`."""
    folder = Path(path).resolve()
    if folder in _EXTRA_DIRS:
        _EXTRA_DIRS.remove(folder)


def _scenario_files() -> dict[str, Path]:
    files: dict[str, Path] = {}
    from_env = [Path(p) for p in os.environ.get(SCENARIOS_ENV, "").split(os.pathsep) if p]
    for folder in (configs_dir(), *_EXTRA_DIRS, *from_env):
        for path in sorted(folder.glob("*.yaml")):
            files.setdefault(path.stem, path)
    return files


def list_scenarios(kind: str | None = None) -> list[str]:
    """Names of the scenarios shipped in ``configs/`` and in folders given to :func:`add_scenario_dir`;
    with ``kind``, those whose YAML says ``kind: <kind>``
    (``"paper"``: the paper's four simulations; ``"level"``, or ``"learner"`` as before: the learning
    levels; ``"custom"``: any other).

    Raises:
        ConfigError: an unknown kind.
    """
    names = sorted(_scenario_files())
    if kind is None:
        return names
    kind = "level" if kind == "learner" else kind
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f"kind: unknown scenario kind {kind!r}; allowed: {', '.join(SCENARIO_KINDS)}")
    return [n for n in names if scenario_data(n).get("kind", "custom") == kind]


def scenario_names(name: str, allow_all: bool = False) -> list[str]:
    """``[name]`` if it is a shipped scenario (or every one for ``"all"`` where allowed).

    Raises:
        ConfigError: naming the scenarios there are.
    """
    names = list_scenarios()
    if allow_all and name == "all":
        return list_scenarios("paper")
    if name not in names:
        allowed = (["all"] if allow_all else []) + names
        raise ConfigError(f"scenario: unknown scenario {name!r}; allowed: {', '.join(allowed)}")
    return [name]


def parse_set(items: list[str]) -> dict[str, Any]:
    """Command-line overrides ``["num_robots=300", "robot.radius=0.04"]`` → ``{key: value}``, values
    parsed as YAML (dotted keys reach nested ones, as in :func:`load_config`).

    Raises:
        ConfigError: an item without ``=``, or a value that is not valid YAML.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. --set num_robots=300")
        try:
            out[key.strip()] = load_yaml(value)
        except yaml.YAMLError as err:
            first = str(err).splitlines()[0]
            raise ConfigError(f"--set {item!r}: the value is not valid YAML ({first})") from None
    return out


def deep_merge(base: dict[str, Any], update: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``update`` merged in key by key, at any depth; a dotted key (``"motion.s1.knots"``) is
    the nested mapping it names, also where ``base`` does not hold its parents yet."""
    out = copy.deepcopy(base)
    for key, value in update.items():
        if isinstance(key, str) and "." in key:
            head, rest = key.split(".", 1)
            value, key = {rest: value}, head
        if isinstance(value, dict):
            out[key] = deep_merge(out[key] if isinstance(out.get(key), dict) else {}, value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def scenario_data(name: str, _seen: tuple[str, ...] = ()) -> dict[str, Any]:
    """A scenario's YAML as a dict, with ``extends: <scenario>`` resolved (its keys merged over the base's)."""
    if name in _seen:
        raise ConfigError(f"extends: scenarios {' → '.join((*_seen, name))} extend each other in a circle")
    if name not in list_scenarios():
        raise ConfigError(f"extends: unknown scenario {name!r}; allowed: {', '.join(list_scenarios())}")
    data = _read_yaml(_scenario_files()[name])
    base = data.pop("extends", None)
    if base is None:
        return data
    return deep_merge(scenario_data(str(base), (*_seen, name)), data)


def _read_yaml(path: Path) -> dict[str, Any]:
    try:
        data = load_yaml(path.read_text())
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a config file must hold a mapping of keys, got {type(data).__name__}")
    return data


def _format_error(err: ValidationError) -> str:
    lines = []
    for e in err.errors():
        loc = ".".join(str(x) for x in e["loc"]) or "config"
        if e["type"] == "extra_forbidden":
            parent = _model_at(e["loc"][:-1])
            allowed = ", ".join(parent.model_fields) if parent else "see SwarmConfig"
            lines.append(f"{loc}: unknown key; allowed keys here: {allowed}")
        elif e["type"] == "value_error":  # our own checks: the message says it all
            msg = e["msg"].removeprefix("Value error, ")
            lines.append(msg if not e["loc"] else f"{loc}: {msg} (got {e.get('input')!r})")
        else:
            lines.append(f"{loc}: {e['msg']} (got {e.get('input')!r})")
    return "invalid swarm config:\n  " + "\n  ".join(lines)


def _model_at(loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The config model at a location such as ("robot",) or ("events", 0); None if there is none."""
    model: type[BaseModel] | None = SwarmConfig
    for part in loc:
        if isinstance(part, int):  # an item of a list field: same model
            continue
        if model is None or part not in model.model_fields:
            return None
        ann = model.model_fields[part].annotation
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else _inner_model(ann)
    return model


def _inner_model(annotation: Any) -> type[BaseModel] | None:
    for arg in getattr(annotation, "__args__", ()):
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
    return None


def load_config(
    scenario: str | None = "door_circle",
    config: str | Path | dict[str, Any] | SwarmConfig | None = None,
    **overrides: Any,
) -> SwarmConfig:
    """Build and validate a config: defaults ← scenario YAML ← ``config`` ← ``overrides``.

    Args:
        scenario: a name from :func:`list_scenarios`, or None for the bare defaults.
        config: a YAML path, a dict, or a ready SwarmConfig, merged key by key.
        overrides: top-level keys, nested dicts, or dotted keys (``"robot.radius"``).

    Raises:
        ConfigError: naming the field and the allowed values.
    """
    data: dict[str, Any] = {}
    if scenario is not None:
        data = scenario_data(scenario_names(scenario)[0])
    if isinstance(config, SwarmConfig):
        data = deep_merge(data, config.model_dump(exclude_unset=True))
    elif isinstance(config, (str, Path)):
        path = Path(config)
        if not path.is_file():
            raise ConfigError(f"config: file {str(path)!r} not found")
        data = deep_merge(data, _read_yaml(path))
    elif isinstance(config, dict):
        data = deep_merge(data, config)
    elif config is not None:
        raise ConfigError(f"config: expected a YAML path, a dict or a SwarmConfig, got {type(config).__name__}")
    data = deep_merge(data, overrides)
    try:
        return SwarmConfig.model_validate(data).with_scaled_geometry()
    except ValidationError as err:
        raise ConfigError(_format_error(err)) from None


__all__ = [
    "RAMPS",
    "ConfigError",
    "SwarmConfig",
    "add_scenario_dir",
    "configs_dir",
    "deep_merge",
    "list_scenarios",
    "load_config",
    "load_yaml",
    "parse_set",
    "remove_scenario_dir",
    "scenario_names",
]
