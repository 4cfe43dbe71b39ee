"""The SB3 callbacks of a training run (:func:`baselines.train.train`): its curve (one CSV row per swarm
episode), its checkpoints (each a loadable run) and its progress lines."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from baselines.results import CURVE_KEYS


def curve_callback(path: Path):
    """An SB3 callback appending one row per finished swarm episode to ``path`` (CSV)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Curve(BaseCallback):
        def _on_training_start(self) -> None:
            self._file = open(path, "a", newline="")
            self._writer = csv.writer(self._file)
            if path.stat().st_size == 0:
                self._writer.writerow(["timesteps", *CURVE_KEYS])

        def _on_step(self) -> bool:
            for info in self.locals.get("infos", ()):
                if info.get("swarm_episode_end"):
                    s = info["swarm"]
                    self._writer.writerow([self.num_timesteps, *(f"{s.get(k, float('nan')):.6g}" for k in CURVE_KEYS)])
            return True

        def _on_training_end(self) -> None:
            self._file.close()

    return Curve()


def checkpoint_callback(out: Path, every: int, config: dict[str, Any], norm_obs: bool):
    """An SB3 callback saving, every ``every`` agent-steps and at the end, a loadable run under
    ``out/checkpoints/<agent-steps>/``:
    ``model.zip``, ``train_config.yaml`` (``config``, the run's training config as a mapping) and, with
    ``norm_obs``, ``obs_rms.npz`` (the VecNormalize statistics of that moment), so that a learning curve
    evaluates checkpoints as it evaluates runs (``swarm-region evaluate --model``)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Checkpoints(BaseCallback):
        def _on_training_start(self) -> None:
            self._next = (self.num_timesteps // every + 1) * every

        def _on_step(self) -> bool:
            if self.num_timesteps >= self._next:
                self._next += every
                self._save()
            return True

        def _on_training_end(self) -> None:  # the last point of a curve is the run's own end
            if not (out / "checkpoints" / str(self.num_timesteps)).is_dir():
                self._save()

        def _save(self) -> None:
            folder = out / "checkpoints" / str(self.num_timesteps)
            folder.mkdir(parents=True, exist_ok=True)
            self.model.save(folder / "model.zip")
            (folder / "train_config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
            venv = self.model.get_env()
            if norm_obs and hasattr(venv, "obs_rms"):
                np.savez(folder / "obs_rms.npz", mean=venv.obs_rms.mean, var=venv.obs_rms.var,
                         clip=venv.clip_obs, epsilon=venv.epsilon)

    return Checkpoints()


def report_callback(label: str, total: int, every: float = 30.0):
    """An SB3 callback printing one line of progress (``label``: agent-steps done of ``total``) at most every
    ``every`` seconds: for runs without a progress bar (batches of runs in worker processes)."""
    import time

    from stable_baselines3.common.callbacks import BaseCallback

    class Report(BaseCallback):
        def _on_training_start(self) -> None:
            self._start = self._last = time.perf_counter()
            print(f"{label}: training, {total / 1e6:g} M agent-steps", flush=True)

        def _on_step(self) -> bool:
            now = time.perf_counter()
            if now - self._last >= every:
                self._last = now
                print(f"{label}: {self.num_timesteps / 1e6:.2f} M of {total / 1e6:g} M agent-steps "
                      f"({now - self._start:.0f} s)", flush=True)
            return True

    return Report()


def scheduled_std(start: np.ndarray, final: float, over: int, done: int) -> np.ndarray:
    """(A,) the action std after ``done`` agent-steps of a schedule going linearly from ``start`` (A,) to
    ``final`` over ``over`` agent-steps, then holding ``final``."""
    progress = min(1.0, max(0, done) / over)
    return np.asarray(start, dtype=float) + (float(final) - np.asarray(start, dtype=float)) * progress


def std_schedule_callback(start: np.ndarray, final: float, over: int):
    """An SB3 callback for a Gaussian policy (PPO) that sets its action std before each rollout to
    :func:`scheduled_std` of the run's agent-steps so far, and freezes ``log_std`` so that the updates between
    rollouts leave it: the std follows the schedule instead of being learnt."""
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    class StdSchedule(BaseCallback):
        def _on_training_start(self) -> None:
            self.model.policy.log_std.requires_grad_(False)

        def _on_rollout_start(self) -> None:
            std = scheduled_std(start, final, over, self.model.num_timesteps)
            log_std = self.model.policy.log_std
            with torch.no_grad():
                log_std.copy_(torch.as_tensor(np.log(std), dtype=log_std.dtype))

        def _on_step(self) -> bool:
            return True

    return StdSchedule()


def lr_schedule_callback(start: float, final: float, over: int):
    """An SB3 callback that sets the learning rate before each rollout to the value linear in the run's
    agent-steps from ``start`` to ``final`` over ``over`` agent-steps, then held (:func:`scheduled_std`'s line):
    SB3 applies ``model.lr_schedule`` at each update, and its own progress restarts with every ``learn`` call
    (a curriculum's stage), where this one counts the whole run."""
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.utils import ConstantSchedule

    class LearningRateSchedule(BaseCallback):
        def _on_rollout_start(self) -> None:
            lr = float(scheduled_std(start, final, over, self.model.num_timesteps))
            self.model.lr_schedule = ConstantSchedule(lr)

        def _on_step(self) -> bool:
            return True

    return LearningRateSchedule()


def freeze_normalization_callback(until: int):
    """An SB3 callback that stops the run's VecNormalize from updating its running statistics at the first
    rollout starting at or after ``until`` agent-steps (``training = False``): the observations and rewards are
    normalised with the statistics of then for the rest of the run, so that the policy's inputs and the value's
    targets stop moving under it."""
    from stable_baselines3.common.callbacks import BaseCallback

    class FreezeNormalization(BaseCallback):
        def _on_rollout_start(self) -> None:
            venv = self.model.get_vec_normalize_env()
            if venv is not None and self.model.num_timesteps >= until:
                venv.training = False

        def _on_step(self) -> bool:
            return True

    return FreezeNormalization()
