"""``python -m benchmarks.bench_step [options]`` is ``swarm-region bench [options]`` (baselines/bench.py)."""

from __future__ import annotations

import sys

from baselines.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
