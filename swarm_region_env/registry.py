"""The registries the config is validated against: interfaces and kernel backends by name (a leaf module).

The modules that define the members fill them (:mod:`swarm_region_env.interfaces` registers ``paper`` and
``learner``, :mod:`swarm_region_env.backend` ``numba``; :func:`interfaces.register_interface` and
:func:`backend.register_backend` add more), and the config reads them here, so that neither the config
imports the modules that import it nor they it through a function-local import.
"""

from __future__ import annotations

from typing import Any

from swarm_region_env.errors import ConfigError

INTERFACES: dict[str, Any] = {}  # name → an Interface class (swarm_region_env.interfaces.Interface)
BACKENDS: dict[str, Any] = {}  # name → a Backend class (swarm_region_env.backend.Backend)


def backend_class(choice: str) -> Any:
    """The class the config's ``kernels`` names: ``numba`` or a registered one (``auto``, the old default, is
    read as ``numba`` by :func:`config.legacy.migrate` before it gets here).

    Raises:
        ConfigError: a name that is not registered (naming the registered ones).
    """
    cls = BACKENDS.get(choice)
    if cls is None:
        raise ConfigError(f"kernels: {choice!r} is not one of {sorted(BACKENDS)} (numba is the package's; "
                          "the numpy references live in tests/oracles.py)")
    return cls
