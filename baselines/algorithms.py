"""The Stable-Baselines3 algorithms training and loading use, in one table."""

from __future__ import annotations

# ``imitation`` (baselines.imitation: behaviour cloning / DAgger of the analytic controller) trains the
# policy network of a PPO model and saves it as one, so it loads as PPO.
ALGORITHMS = ("ppo", "sac", "td3", "imitation")


def algorithm(name: str):
    """The SB3 class of an algorithm name (``ppo``, ``sac``, ``td3``; ``imitation`` saves a PPO model).

    Raises:
        ConfigError: naming the algorithms there are.
    """
    from stable_baselines3 import PPO, SAC, TD3

    from swarm_region_env.errors import ConfigError

    classes = {"ppo": PPO, "sac": SAC, "td3": TD3, "imitation": PPO}
    if name not in classes:
        raise ConfigError(f"algo: unknown algorithm {name!r}; allowed: {', '.join(ALGORITHMS)}")
    return classes[name]
