"""Policies from outside the package, and their rows: bring your own method.

A policy trained anywhere (CleanRL, TorchRL, BenchMARL, RLlib, plain torch) is evaluated and ranked like the
shipped ones, from Python::

    from baselines.evaluate import evaluate_policy
    row = evaluate_policy(lambda obs: my_net(obs), "level3_door", num_robots=100, split="test", name="mine")

or from the command line::

    swarm-region evaluate --scenario level3_door --set num_robots=100 --policy my_package.policies:MyPolicy
    swarm-region evaluate --scenario level3_door --policy path/to/agent.py:act --name mine
    swarm-region evaluate --scenario level3_door --model actor.pt          # TorchScript or torch.save'd module

What a policy may be (:func:`load_policy`): a :class:`~baselines.policy.Policy` subclass or instance, or a
plain callable ``observations (N, D) float32 → actions (N, 2)`` (the learner interface's observation of every
live robot, in the action box; actions outside it are clipped, as the environment clips every action). A torch
module (``--model file.pt``) is such a callable: its forward maps a (N, D) float32 tensor to (N, 2) actions.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from baselines.policy import Policy
from swarm_region_env.errors import UsageError

TORCH_SUFFIXES = (".pt", ".pth", ".ts")


@dataclass
class Outside:
    """What an evaluation says of the outside policies beside its own rows (:func:`baselines.evaluate.evaluate`).

    Attributes:
        policies: :class:`Policy` objects to evaluate too (in this process).
        name: the row name of the one outside policy (its spec's ATTR by default).
        agent_steps, expert_labels: the budget their authors state, carried by their rows.
    """

    policies: list[Policy] = field(default_factory=list)
    name: str | None = None
    agent_steps: int | None = None
    expert_labels: int | None = None

    def budget(self) -> dict[str, int]:
        return {k: v for k, v in (("agent_steps", self.agent_steps), ("expert_labels", self.expert_labels))
                if v is not None}


class CallablePolicy(Policy):
    """A plain function (or any callable) ``observations (N, D) float32 → actions (N, 2)`` as a policy."""

    def __init__(self, fn, name: str = "external") -> None:
        self.fn = fn
        self.name = name

    def reset(self, env, seed: int | None = None) -> None:
        space = env.action_space(env.possible_agents[0])
        self._low, self._high = space.low.astype(float), space.high.astype(float)
        reset = getattr(self.fn, "reset", None)
        if callable(reset):
            reset()

    def act(self, obs: np.ndarray, agent_indices: np.ndarray) -> np.ndarray:
        out = np.asarray(self.fn(obs.astype(np.float32)), dtype=float)
        if out.shape != (len(obs), 2):
            raise UsageError(f"policy {self.name!r}: expected actions of shape ({len(obs)}, 2) for {len(obs)} "
                             f"observations, got {out.shape}")
        return np.clip(out, self._low, self._high)


class TorchModule:
    """A saved torch module as a callable: a whole module saved with ``torch.save`` (``.pt``, ``.pth``) or
    TorchScript (``.ts``, or a TorchScript archive under the others); its forward maps (N, D) float32
    observations to (N, 2) actions (evaluated without gradients, on one thread)."""

    def __init__(self, path: str | Path) -> None:
        import torch

        torch.set_num_threads(1)
        path = Path(path)
        if path.suffix == ".ts":
            self.module = torch.jit.load(str(path), map_location="cpu")
        else:
            try:  # a whole module saved by torch.save: trusted code, as the user's own file
                self.module = torch.load(str(path), map_location="cpu", weights_only=False)
            except RuntimeError:  # a TorchScript archive under another suffix
                self.module = torch.jit.load(str(path), map_location="cpu")
        if not callable(self.module):
            raise UsageError(f"--model: {str(path)!r} holds a {type(self.module).__name__}, not a torch module; "
                             "save the module itself (torch.save(module, path) or torch.jit.save)")
        if hasattr(self.module, "eval"):
            self.module.eval()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        import torch

        with torch.no_grad():
            return self.module(torch.as_tensor(obs, dtype=torch.float32)).numpy()


def _import_target(spec: str) -> tuple[Any, str]:
    """The object ``module.path:attr`` or ``file.py:attr`` names, and attr."""
    where, _, attr = spec.rpartition(":")
    if not where or not attr:
        raise UsageError(f"--policy: expected MODULE:ATTR or path/to/file.py:ATTR, got {spec!r}")
    if where.endswith(".py"):
        path = Path(where)
        if not path.is_file():
            raise UsageError(f"--policy: file {where!r} not found")
        name = f"_swarm_region_external_{path.stem}"
        module = sys.modules.get(name)
        if module is None:
            loader = importlib.util.spec_from_file_location(name, path)
            module = importlib.util.module_from_spec(loader)
            sys.modules[name] = module  # before running it, so that pickling and dataclasses find it
            loader.loader.exec_module(module)
    else:
        try:
            module = importlib.import_module(where)
        except ModuleNotFoundError as err:
            raise UsageError(f"--policy: module {where!r} not found ({err}); is it on PYTHONPATH?") from None
    try:
        return getattr(module, attr), attr
    except AttributeError:
        raise UsageError(f"--policy: {where!r} has no attribute {attr!r}") from None


def load_policy(spec: str, name: str | None = None) -> Policy:
    """A policy from ``MODULE:ATTR``, ``file.py:ATTR`` or a saved torch module (``.pt``, ``.pth``, ``.ts``).

    ATTR may be a :class:`Policy` subclass (made with no arguments), a :class:`Policy` instance, or a callable
    ``observations (N, D) float32 → actions (N, 2)``; the policy's row is ``name``, or ATTR (the file's stem for
    a torch module).

    Raises:
        UsageError: a spec that names nothing, or something that is not a policy.
    """
    if spec.endswith(TORCH_SUFFIXES):
        if not Path(spec).is_file():
            raise UsageError(f"--model: file {spec!r} not found")
        return CallablePolicy(TorchModule(spec), name or Path(spec).stem)
    target, attr = _import_target(spec)
    if inspect.isclass(target) and issubclass(target, Policy):
        policy = target()
    elif isinstance(target, Policy):
        policy = target
    elif callable(target):
        return CallablePolicy(target, name or attr)
    else:
        raise UsageError(f"--policy: {spec!r} is a {type(target).__name__}; expected a Policy subclass or instance, "
                         "or a callable observations (N, D) -> actions (N, 2)")
    if name is not None or policy.name in ("policy", ""):
        policy.name = name or attr
    return policy


def is_external(spec: str) -> bool:
    """Whether a policy spec names an outside policy (``MODULE:ATTR``, ``file.py:ATTR`` or a torch module)."""
    return ":" in spec or spec.endswith(TORCH_SUFFIXES)
