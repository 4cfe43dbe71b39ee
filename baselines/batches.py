"""Long batches of independent jobs (training runs, evaluations) across worker processes, where one failed
job is reported and the rest go on: the batch scripts under ``scripts/`` share it."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any


def run_reported(fn: Callable[[Any], str], jobs: Sequence[Any], parallel: int,
                 describe: Callable[[Any], Any] = lambda job: job) -> None:
    """Run ``fn(job)`` for every job on ``parallel`` processes, printing each result line as it finishes, or
    ``FAILED <describe(job)>: <error>`` for a job that raised (the others are not stopped)."""
    with ProcessPoolExecutor(parallel) as pool:
        futures = {pool.submit(fn, job): job for job in jobs}
        for done in as_completed(futures):
            try:
                print(done.result(), flush=True)
            except Exception as err:  # one failed job does not stop the batch; it is reported
                print(f"FAILED {describe(futures[done])}: {type(err).__name__}: {err}", flush=True)
