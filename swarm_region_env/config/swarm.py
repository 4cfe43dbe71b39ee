"""The whole scenario's config (:class:`SwarmConfig`): its sections, its checks across them, and
``scale_geometry``."""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, Literal

from pydantic import Field, SerializeAsAny, field_validator, model_validator

from swarm_region_env import packing
from swarm_region_env.config.sections import (
    ActionConfig,
    ControllerConfig,
    EventConfig,
    InterfaceSettings,
    MotionConfig,
    ObstacleConfig,
    PaperSettings,
    PhysicsConfig,
    RegionConfig,
    RewardConfig,
    RobotConfig,
    SensingConfig,
    StartConfig,
    _Strict,
    _value_or_range,
    region_member,
    union_member,
    union_tag,
)
from swarm_region_env.errors import ConfigError
from swarm_region_env.registry import INTERFACES, backend_class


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
    interface: SerializeAsAny[InterfaceSettings] = Field(
        PaperSettings(), description="what agents observe and are rewarded with, and that interface's settings: "
        "{name: paper} (the paper's world-frame state and cost; no settings), {name: learner, ...} (the learner's "
        "region-frame observation and bounded reward, with LearnerConfig's fields), or an interface registered "
        "with interfaces.register_interface; the bare name stands for its defaults")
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
    control_reference_robots: int | None = Field(
        None, ge=1, description="with scale_geometry and learner_reference_robots, the largest swarm whose control "
        "period stays as given: above it the substeps shrink by √(this / num_robots) (rounded, at least 1), so "
        "that a robot at its speed bound, which grows with √N, moves no further per control period in the "
        "spacing's units than at this N; the physics step stays. None: the control period stays at every N")
    kernels: str = Field(
        "numba", description="the backend of the step's hot loops: numba, the package's compiled kernels (auto, "
        "the old default, is the same), or a name given to backend.register_backend (the tests register their "
        "numpy references as numpy)")
    action: ActionConfig = ActionConfig()
    robot: RobotConfig = RobotConfig()
    region: SerializeAsAny[RegionConfig] = Field(
        default_factory=lambda: region_member({}), description="the region's shape and its parameters, "
        "{shape: circle, radius: 1.5} by default (see RegionConfig)")
    motion: MotionConfig = MotionConfig()
    obstacle: ObstacleConfig = ObstacleConfig()
    start: StartConfig = StartConfig()
    sensing: SensingConfig = SensingConfig()
    reward: RewardConfig = RewardConfig()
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

    @field_validator("kernels")
    @classmethod
    def _registered_kernels(cls, v: str) -> str:
        try:
            backend_class(v)
        except ConfigError as err:  # pydantic names the field itself: keep the rest of the message
            raise ValueError(str(err).removeprefix("kernels: ")) from None
        return v

    @field_validator("interface", mode="before")
    @classmethod
    def _registered_interface(cls, v: Any) -> Any:
        """The union's members are the registered interfaces' settings models, picked by ``name`` (none: the
        paper's)."""
        name = union_tag("interface", v)
        model = union_member("interface", name)
        if model is None:
            raise ValueError(f"unknown interface {name!r}; allowed: {', '.join(sorted(INTERFACES))}")
        if isinstance(v, model):
            return v
        return model.model_validate({"name": name} if isinstance(v, str) else v)

    @field_validator("region", mode="before")
    @classmethod
    def _registered_shape(cls, v: Any) -> Any:
        return region_member(v)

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
        leaves: dict[int, int] = {}
        for i, ev in enumerate(self.events):
            if ev.kind == "leave" and ev.robot >= self.num_robots + sum(e.kind == "join" for e in self.events):
                raise ValueError(f"events[{i}].robot = {ev.robot} does not exist (num_robots = {self.num_robots})")
            if ev.kind == "leave" and ev.robot in leaves:
                raise ValueError(f"events[{i}].robot = {ev.robot} already leaves in events[{leaves[ev.robot]}]; "
                                 "a robot leaves once")
            if ev.kind == "leave":
                leaves[ev.robot] = i
            if ev.kind == "join" and not self.scale_geometry:  # else checked on the scaled walls
                x, y = ev.position
                for x0, x1, y0, y1 in self.obstacle.boxes():
                    if math.hypot(max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1)) <= self.robot.radius:
                        raise ValueError(
                            f"events[{i}].position = {list(ev.position)} is within a robot radius "
                            f"({self.robot.radius:g} m) of the {self.obstacle.kind}'s wall x1 ∈ [{x0:g}, {x1:g}], "
                            f"x2 ∈ [{y0:g}, {y1:g}]; a robot joins clear of the walls")
        return self

    @model_validator(mode="after")
    def _check_control_reference(self) -> SwarmConfig:
        if self.control_reference_robots is not None and self.learner_reference_robots is None:
            raise ValueError("control_reference_robots: applies to the learner's speed bound, which scales only "
                             "with learner_reference_robots; set both, or neither")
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
        reward length scale too, by √(num_robots / learner_reference_robots), and with
        ``control_reference_robots`` the substeps shrink by √(control_reference_robots / num_robots) above
        it."""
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
            data["interface"] = self.interface.scaled(q)
            if self.control_reference_robots is not None and self.num_robots > self.control_reference_robots:
                # v_max·dt, the step's reach, is what a policy acting on r-relative neighbours is calibrated to
                shrink = math.sqrt(self.control_reference_robots / self.num_robots)
                data["substeps"] = max(1, round(self.substeps * shrink))
        data.update(scale_geometry=False, geometry_scale=self.geometry_scale * c)
        return SwarmConfig.model_validate(data)


@lru_cache(maxsize=512)
def _region_capacity(region: RegionConfig, spacing: float) -> int:
    return packing.capacity(region.build(), spacing)
