"""Instructions per step of the bench's array and PettingZoo steps, counted by valgrind's callgrind.

    python -m benchmarks.instruction_count [--steps 200] [--tree DIR]

Time on a shared VM moves by tens of per cent between processes; an instruction count does not, so two
trees (``--tree``, a checkout of another commit) compare exactly, if not in seconds. The swarm of
``swarm-region bench`` (door_circle scaled to N = 100, one 2 ms physics step per env step, zero actions).
The child runs under callgrind with instrumentation off while it imports, compiles or loads its kernels
and warms up (30 steps of each); it is switched on for ``--steps`` array steps, dumped, and counts
``--steps`` PettingZoo steps to its exit. Needs valgrind (``callgrind_control``); a run takes minutes.
Prints "<array instructions/step> <PettingZoo instructions/step>".
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def child(steps: int, go: Path) -> None:
    """The counted process: waits for ``go`` (then ``go``.2) before each block of steps."""
    import numpy as np

    from baselines.bench import SCALED
    from swarm_region_env import make

    env, pz = make("door_circle", num_robots=100, **SCALED), make("door_circle", num_robots=100, **SCALED)
    env.reset_arrays(seed=0)
    pz.reset(seed=0)
    zeros = np.zeros((100, 2))
    actions = {a: np.zeros(2, np.float32) for a in pz.agents}
    for _ in range(30):
        env.step_arrays(zeros)
        pz.step(actions)
    for name, step, arg in (("ready", env.step_arrays, zeros), ("half", pz.step, actions)):
        print(name, flush=True)
        flag = go if name == "ready" else go.with_suffix(".2")
        while not flag.exists():
            time.sleep(0.05)
        for _ in range(steps):
            step(arg)
    assert env.agents and pz.agents, "an episode ended inside the counted steps"
    os._exit(0)  # no interpreter teardown in the count


def total(path: Path) -> int:
    """The ``summary:`` instruction total of a callgrind output file."""
    for line in path.read_text().splitlines():
        if line.startswith(("summary:", "totals:")):
            return int(line.split()[1])
    raise RuntimeError(f"{path} has no summary line")


def count(tree: Path, steps: int) -> tuple[float, float]:
    """Instructions per array step and per PettingZoo step of the checkout ``tree``."""
    with tempfile.TemporaryDirectory() as tmp:
        out, go = Path(tmp) / "cg.out", Path(tmp) / "go"
        env = {**os.environ, "PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1",
               "NUMBA_CACHE_DIR": os.environ.get("NUMBA_CACHE_DIR", str(Path(tmp) / "numba"))}
        cmd = ["valgrind", "--tool=callgrind", "--instr-atstart=no", f"--callgrind-out-file={out}",
               sys.executable, str(Path(__file__).resolve()), "--child", str(go), "--steps", str(steps)]
        proc = subprocess.Popen(cmd, cwd=tree, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        for signal, switch, flag in (("ready", "-i", go), ("half", "-d", go.with_suffix(".2"))):
            line = proc.stdout.readline().strip()
            if line != signal:
                proc.kill()
                raise RuntimeError(f"the counted process said {line!r}, expected {signal!r}")
            args = ["callgrind_control", switch] + (["on"] if switch == "-i" else []) + [str(proc.pid)]
            subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
            flag.touch()
        if proc.wait() != 0:
            raise RuntimeError(f"the counted process exited with {proc.returncode}")
        return total(Path(f"{out}.1")) / steps, total(out) / steps


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--tree", type=Path, default=Path(__file__).resolve().parents[1], help="a checkout to count")
    p.add_argument("--child", type=Path, default=None, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child is not None:
        child(args.steps, args.child)
        return
    array, parallel = count(args.tree.resolve(), args.steps)
    print(f"{array:.0f} {parallel:.0f}")


if __name__ == "__main__":
    main()
