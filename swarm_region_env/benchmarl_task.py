"""The learning levels as a BenchMARL task (MAPPO, IPPO, ... with a centralised critic on the state).

BenchMARL 1.5.2 needs torchrl < 0.12, so it lives in its own environment (see the README):

    from swarm_region_env.benchmarl_task import SwarmRegionTask
    task = SwarmRegionTask.LEVEL1_TRANSLATING.get_task({"num_robots": 10})

The task's config holds :func:`swarm_region_env.make_vector` overrides; BenchMARL's ``num_envs``
is the number of swarms K, so one batch is K swarms stepped as one array program. One key is the task's
own: ``normalize_reward: true`` standardises each robot's reward by a running mean and standard deviation
over the batch (torchrl's ``VecNorm``, new API) before the algorithm sees it; BenchMARL has no reward or
value normalisation of its own.
"""

from __future__ import annotations

from collections.abc import Callable

from benchmarl.environments.common import Task, TaskClass
from torchrl.data import Composite
from torchrl.envs import EnvBase, Transform, VecNorm

from swarm_region_env.torchrl_env import GROUP, SwarmTorchEnv


class SwarmRegionClass(TaskClass):
    """Builds :class:`~swarm_region_env.torchrl_env.SwarmTorchEnv` for a level (its name, lower case)."""

    def get_env_fun(self, num_envs: int, continuous_actions: bool, seed: int | None, device) -> Callable[[], EnvBase]:
        config = dict(self.config)
        scenario = config.pop("scenario", self.name.lower())
        config.pop("normalize_reward", None)

        def build() -> EnvBase:
            env = SwarmTorchEnv(scenario, num_swarms=num_envs, device=device, **config)
            env.set_seed(seed)
            return env

        return build

    def get_env_transforms(self, env: EnvBase) -> list[Transform]:
        if not self.config.get("normalize_reward", False):
            return []
        # the statistics over every robot of the batch (reduce_batch_dims), not one per slot
        return [VecNorm(in_keys=[(GROUP, "reward")], new_api=True, reduce_batch_dims=True)]

    def supports_continuous_actions(self) -> bool:
        return True

    def supports_discrete_actions(self) -> bool:
        return False

    def max_steps(self, env: EnvBase) -> int:
        return env.vector.config.num_steps

    def has_render(self, env: EnvBase) -> bool:
        return False

    def group_map(self, env: EnvBase) -> dict[str, list[str]]:
        return {GROUP: [f"robot_{i}" for i in range(env.P)]}

    def observation_spec(self, env: EnvBase) -> Composite:
        spec = env.full_observation_spec_unbatched.clone()
        del spec["state"]
        del spec[(GROUP, "mask")]
        return spec

    def info_spec(self, env: EnvBase) -> Composite | None:
        return None

    def state_spec(self, env: EnvBase) -> Composite | None:
        return Composite({"state": env.full_observation_spec_unbatched["state"].clone()})

    def action_spec(self, env: EnvBase) -> Composite:
        return env.full_action_spec_unbatched

    def action_mask_spec(self, env: EnvBase) -> Composite | None:
        return None

    @staticmethod
    def env_name() -> str:
        return "swarm_region"


class SwarmRegionTask(Task):
    """The learning levels (configs/level*.yaml)."""

    LEVEL0_STATIC = None
    LEVEL1_TRANSLATING = None
    LEVEL2_SCALING = None
    LEVEL3_DOOR = None
    LEVEL4_TUNNEL = None

    @staticmethod
    def associated_class():
        return SwarmRegionClass
