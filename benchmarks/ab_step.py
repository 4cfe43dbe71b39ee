"""The bench's array and PettingZoo steps in one process, for comparing two trees in alternation.

    python -m benchmarks.ab_step            # prints "<array µs> <PettingZoo µs>"
    for i in 1 2 3 4; do for d in /tmp/old .; do (cd $d && PYTHONPATH=$d python -m benchmarks.ab_step); done; done

The swarm of ``swarm-region bench`` (door_circle scaled to N = 100, one 2 ms physics step per env step,
zero actions); process time, best of five rounds of 2,000 steps each.
"""

from __future__ import annotations

import numpy as np

from baselines.bench import SCALED
from benchmarks.step_floor import _per_call
from swarm_region_env import make


def main() -> None:
    env, pz = make("door_circle", num_robots=100, **SCALED), make("door_circle", num_robots=100, **SCALED)
    env.reset_arrays(seed=0)
    pz.reset(seed=0)
    zeros = np.zeros((100, 2))

    def array_step() -> None:
        if not env.agents:
            env.reset_arrays(seed=0)
        env.step_arrays(zeros)

    actions = {a: np.zeros(2, np.float32) for a in pz.agents}  # made once: the step is timed, not the dict

    def dict_step() -> None:
        nonlocal actions
        if not pz.agents:
            pz.reset(seed=0)
            actions = {a: np.zeros(2, np.float32) for a in pz.agents}
        pz.step(actions)

    print(f"{_per_call(array_step, 5, 2000):.1f} {_per_call(dict_step, 5, 2000):.1f}")


if __name__ == "__main__":
    main()
