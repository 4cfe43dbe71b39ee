"""The benchmark's three seed sets: what trains, what chooses, what reports.

- **training**: the seeds a trainer's swarms are reset with, ``TRAINING_BASE + TRAINING_STRIDE · seed +
  slot`` for the run's seed (:func:`training_seeds`); no evaluation seed is among them;
- **validation** (:data:`VALIDATION`, 500–599): every choice — hyperparameters, gains, configs,
  checkpoints, the model to ship, the GIF — is made on these. The tuning tools read only these
  (:func:`check_split` refuses anything else);
- **test** (:data:`TEST`, 1000–1019): the final rows only, each touched once per row.

Every evaluation row says its ``split`` (:func:`split_of` of its seed).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Literal

from swarm_region_env.errors import UsageError

Split = Literal["training", "validation", "test", "other"]
SPLITS = ("validation", "test")
VALIDATION = range(500, 600)
TEST = range(1000, 1020)
TRAINING_BASE = 1_000_000
TRAINING_STRIDE = 100_000  # room for a run's slots: a VecEnv of up to 100,000 robot slots


def training_seeds(seed: int) -> int:
    """The seed a run of training seed ``seed`` hands its VecEnv (slot i is reset with it + i): far above
    every evaluation seed, and each run's slots apart from every other run's."""
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise UsageError(f"seed: expected an int >= 0, got {seed!r}")
    return TRAINING_BASE + TRAINING_STRIDE * seed


def split_of(seed: int) -> Split:
    """Which set an evaluation seed belongs to."""
    if seed in VALIDATION:
        return "validation"
    if seed in TEST:
        return "test"
    if seed >= TRAINING_BASE:
        return "training"
    return "other"


def split_seeds(split: str, episodes: int | None = None) -> list[int]:
    """The first ``episodes`` seeds of ``split`` (all of them by default).

    Raises:
        UsageError: an unknown split, or more episodes than the split has seeds.
    """
    if split not in SPLITS:
        raise UsageError(f"split: expected one of {', '.join(SPLITS)}, got {split!r}")
    seeds = VALIDATION if split == "validation" else TEST
    n = len(seeds) if episodes is None else episodes
    if not 1 <= n <= len(seeds):
        raise UsageError(f"episodes: the {split} split has seeds {seeds.start}–{seeds.stop - 1} ({len(seeds)}); "
                         f"expected 1 to {len(seeds)} episodes, got {n}")
    return list(seeds[:n])


def check_split(seeds: Iterable[int], allowed: tuple[str, ...], who: str) -> None:
    """Refuse seeds outside the ``allowed`` splits, so that a tool that chooses never reads a test seed.

    Raises:
        UsageError: naming ``who``, the seeds refused and the split's range to use instead.
    """
    bad = [s for s in seeds if split_of(s) not in allowed]
    if bad:
        ranges = ", ".join(f"{name} {r.start}–{r.stop - 1}" for name, r in (("validation", VALIDATION), ("test", TEST))
                           if name in allowed)
        raise UsageError(f"{who}: seeds {bad[:5]}{' …' if len(bad) > 5 else ''} are not in the {'/'.join(allowed)} "
                         f"split ({ranges}); choices are made on validation seeds, test seeds give final rows only")
