"""The errors a user can fix, each with a message that says what was wrong and what to do.

Everything raised as one of these is a mistake in what the user gave (a config, an option, a path,
a missing extra), and the command line prints it as one line with exit status 2. Anything else is
a fault of this package and keeps its traceback. Each class also derives from the built-in error a
library user would catch for it (a bad config is a ``ValueError``), so ``except ValueError`` keeps
working.
"""

from __future__ import annotations


class SwarmRegionError(Exception):
    """A mistake the user can fix; the message names the field, option or path and what is allowed."""


class ConfigError(SwarmRegionError, ValueError):
    """A config that does not validate; the message names the field and what is allowed."""


class UsageError(SwarmRegionError, ValueError):
    """A bad command-line option, policy name or path given by the user."""


class MissingExtraError(SwarmRegionError, ImportError):
    """An optional dependency is not installed; the message names the module and the extra that has it."""


class NonFiniteStateError(SwarmRegionError, FloatingPointError):
    """The simulation of the user's scenario diverged (names the robot and the step, and what to change)."""


# Optional modules and the extra that installs each (pyproject's optional-dependencies).
EXTRAS = {"stable_baselines3": "rl", "torch": "rl", "tensorboard": "rl", "supersuit": "rl", "rliable": "rl",
          "arch": "rl", "pandas": "rl", "rich": "rl", "numba": "fast", "llvmlite": "fast", "torchrl": "torchrl",
          "tensordict": "torchrl"}


def missing_extra(err: ImportError) -> MissingExtraError | None:
    """The :class:`MissingExtraError` for an import of an optional module that failed, else None (an
    import that failed for any other reason is a fault, not a missing extra)."""
    name = getattr(err, "name", None)
    if not isinstance(err, ModuleNotFoundError) or not name:
        return None
    top = name.split(".")[0]
    extra = EXTRAS.get(top)
    if extra is None:
        return None
    return MissingExtraError(f"the optional module {top!r} is not installed; it comes with the {extra!r} extra: "
                             f"pip install 'swarm-region-env[{extra}]'")


__all__ = ["EXTRAS", "ConfigError", "MissingExtraError", "NonFiniteStateError", "SwarmRegionError", "UsageError",
           "missing_extra"]
