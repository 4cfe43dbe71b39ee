"""The config's sections, one pydantic model each (robot, region, schedules and motion, walls,
starts, sensing, actions, rewards, the learner, the controller, physics, events). Units: m, s, kg, N, rad."""

from __future__ import annotations

import inspect
import itertools
import typing
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, create_model, field_validator, model_validator

from swarm_region_env import regions
from swarm_region_env.registry import INTERFACES
from swarm_region_env.schedules import RampKind, Schedule


def _value_or_range(v: float | tuple[float, float], strict: bool) -> float | tuple[float, float]:
    """A value, or a range [lo, hi] drawn from per episode, above zero (``strict``) or at least zero."""
    values = v if isinstance(v, tuple) else (v,)
    positive = all(x > 0 if strict else x >= 0 for x in values)
    if not positive or (isinstance(v, tuple) and v[0] > v[1]):
        sign = ">" if strict else "≥"
        raise ValueError(f"must be {sign} 0, or a range [lo, hi] with 0 {'<' if strict else '≤'} lo ≤ hi")
    return v


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)  # a NaN or inf is never a setting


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


# The config's unions: field → (its tag, the member a mapping without the tag is)
UNIONS = {"interface": ("name", "paper"), "region": ("shape", "circle")}


class RegionConfig(_Strict):
    """Region shape in its own frame y; sizes in m. A union tagged by ``shape``: each shape of
    :data:`regions.SHAPES` is one member (:func:`region_model`), whose fields are its constructor's
    parameters (``region: {shape: ring, a: 1.0, b: 2.25, c: 0.5, d: 2.0}``); ``regions.register_shape``
    adds one. A key the shape does not have is an error naming the ones it has."""

    shape: str

    def build(self) -> regions.Region:
        """The region objects with analytic gradients and Hessians."""
        return regions.SHAPES[self.shape].build(**self.model_dump(exclude={"shape"}))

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
        for key in regions.SHAPES[self.shape].lengths:
            data[key] *= c
        return data

    def __reduce__(self):  # pickled as its data: the members are made at run time, not importable by name
        return region_member, (self.model_dump(),)


_REGION_MODELS: dict[tuple[str, regions.Shape], type[RegionConfig]] = {}


def region_model(shape: str) -> type[RegionConfig]:
    """The union's member for a shape of :data:`regions.SHAPES`: ``shape: Literal[<shape>]`` and one
    field per parameter of its constructor (its annotation, its default; a length above zero)."""
    entry = regions.SHAPES[shape]
    key = (shape, entry)
    if key not in _REGION_MODELS:
        hints = typing.get_type_hints(entry.build)
        fields: dict[str, Any] = {"shape": (Literal[shape], shape)}
        for name, param in entry.parameters.items():
            default = ... if param.default is inspect.Parameter.empty else param.default
            length = name in entry.lengths
            fields[name] = (hints.get(name, float), Field(default, gt=0 if length else None,
                                                          description="m" if length else None))
        model = create_model(f"{shape.title().replace('_', '')}Region", __base__=RegionConfig, **fields)
        model.__doc__ = f"The {shape} region: the parameters of {entry.build.__name__}."
        _REGION_MODELS[key] = model
    return _REGION_MODELS[key]


def union_tag(field: str, value: Any) -> Any:
    """The tag (:data:`UNIONS`) that a config value of the union ``field`` gives: a bare name, a mapping's
    tag or the default member's, a member's own; None for anything else."""
    tag, default = UNIONS[field]
    if isinstance(value, str):
        return value
    return value.get(tag, default) if isinstance(value, dict) else getattr(value, tag, None)


def union_member(field: str, name: Any) -> type[BaseModel] | None:
    """The member of the union ``field`` (``interface``: a registered interface's ``Settings``;
    ``region``: :func:`region_model`) that the tag ``name`` picks; None for a tag that is not registered."""
    if not isinstance(name, str):
        return None
    if field == "interface":
        return INTERFACES[name].Settings if name in INTERFACES else None
    return region_model(name) if name in regions.SHAPES else None


def region_member(v: Any) -> Any:
    """The region config ``v`` (a mapping, or a member already) as its shape's member; no ``shape`` is the
    circle, and ``params: {...}``, the older spelling of a registered shape's parameters, is read."""
    if isinstance(v, RegionConfig):
        return v
    if not isinstance(v, dict):
        return v  # pydantic names the type it wanted
    shape = union_tag("region", v)
    model = union_member("region", shape)
    if model is None:
        raise ValueError(f"unknown shape {shape!r}; allowed: {', '.join(regions.SHAPES)}")
    params = v.get("params")
    if isinstance(params, dict):
        v = {**params, **{k: x for k, x in v.items() if k != "params"}}
    return model.model_validate({**v, "shape": shape})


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
    formation_spacings: Annotated[tuple[Annotated[float, Field(gt=0, le=2)], ...], Field(min_length=1)] | None = Field(
        None, description="the spacings (× r·s) at which w_formation's indicator is averaged: a robot "
        "pays the fraction of them at which a neighbour is closer (1 while out of formation, if formation is "
        "out_of_formation); [0.8, 0.85, 0.9, 0.95, 1.0] pays what formation_score measures (metrics.SCORE_SPACINGS). "
        "None: formation_spacing alone")
    shaping: float = Field(0.0, ge=0, description="weight of potential-based shaping γΦ(s') − Φ(s), Φ = −sat(d/d0)")
    gamma: float = Field(0.99, gt=0, lt=1, description="the learner's discount: the shaping's γ, and the default "
                         "lost penalty is the per-step bound / (1 − γ); train with a discount ≤ this")
    neighbor_share: float = Field(
        0.0, ge=0, le=1, description="β: each robot is paid (1 − β) its own reward plus β the mean of its sensed "
        "neighbours' (the K slots it observes), term by term; 0: its own. A robot's spacing costs its neighbours "
        "too, and a learner paid its own reward alone does not see that part")


class InterfaceSettings(_Strict):
    """What every interface's settings have: the interface's name, the tag of the config's ``interface``
    union (see :data:`swarm_region_env.interfaces.INTERFACES`, where each interface registers its
    settings model). A subclass adds its interface's own fields and names it with a ``Literal``."""

    name: str

    def scaled(self, q: float) -> dict[str, Any]:
        """These settings' data with their lengths and speeds times q = √(num_robots /
        learner_reference_robots) (see :meth:`SwarmConfig.with_scaled_geometry`); none here."""
        return self.model_dump()


class PaperSettings(InterfaceSettings):
    """The paper interface (``interface: paper``) has no settings of its own: its reward weights are
    ``reward:``, its clip ``observation_clip``, which the global state reads under every interface."""

    name: Literal["paper"] = "paper"


class LearnerConfig(InterfaceSettings):
    """The learner interface's settings (``interface: {name: learner, ...}``): observation scales, the
    reward, lost robots."""

    name: Literal["learner"] = "learner"
    velocity_scale: float = Field(1.0, gt=0, description="velocities in the observation are divided by this, m/s")
    clip: float = Field(5.0, gt=0, description="every observation value is clipped to ±clip")
    lost_distance: float = Field(1.0, gt=0, description="a robot farther outside than this (m) is lost: terminated")
    lost_penalty: float | None = Field(
        None, ge=0, description="paid once by a lost robot; None: the per-step bound / (1 − reward.gamma), the "
        "most a robot can lose by staying for a learner discounting by reward.gamma or less")
    observe_speed: bool = Field(
        False, description="append one field, speed: the spacing r over the distance a robot covers in one control "
        "period at its speed bound, r / (10 v_max dt) (1.5 on the levels at N = 10, 0.47 at N = 100); v_max grows "
        "with √N under learner_reference_robots, so this tells one policy over several sizes how far its action "
        "carries")
    reward: LearnerRewardConfig = LearnerRewardConfig()

    def scaled(self, q: float) -> dict[str, Any]:
        data = self.model_dump()
        for key in ("velocity_scale", "lost_distance"):
            data[key] *= q
        data["reward"]["region_scale"] *= q
        return data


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
