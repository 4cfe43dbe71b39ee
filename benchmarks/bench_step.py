"""Cost of a step against N, measured in one run on one machine.

    python -m benchmarks.bench_step --out runs/bench [--sizes 10 100 1000 10000] [--repeats 5]

(a) bare pymunk: the same bodies and walls stepped at the same dt (the floor);
(a+) bare pymunk plus cKDTree.query_pairs at the sensing radius (what a step cannot avoid);
(b) the env's array path, one physics substep per step, with the numba kernels and (where
numba is installed) again with the numpy path; (c) the PettingZoo parallel API; (d) the
analytic controller's compute per step, likewise both ways; (e) MPE2 simple_spread and VMAS navigation
with the same N, where installed. Reports the median over repeats of steps/s and agent-steps/s
and the ratio to (a), as a table (stdout, table.md), JSON and a log-log plot.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import pymunk
from scipy.spatial import cKDTree

from baselines.analytic import AnalyticController
from swarm_region_env import make


def scaled(n: int, **extra):
    """door_circle with n robots at the paper's density (radius 1.5·√(n/100)), one substep."""
    return make("door_circle", num_robots=n, region={"radius": 1.5 * np.sqrt(n / 100)}, substeps=1, **extra)


def _timeit(fn, min_time: float) -> float:
    """Seconds per call: repeat until ``min_time`` has passed."""
    fn()
    calls, start = 0, time.perf_counter()
    while True:
        fn()
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_time:
            return elapsed / calls


def bare_pymunk(env) -> pymunk.Space:
    space = pymunk.Space()
    space.iterations = env.config.physics.iterations
    space.collision_slop = env.config.physics.collision_slop
    for x0, x1, y0, y1 in env.walls:
        space.add(pymunk.Poly(space.static_body, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]))
    for p in env.positions:
        b = pymunk.Body(1.0, float("inf"))
        b.position = tuple(p)
        space.add(b, pymunk.Circle(b, env.config.robot.radius))
    return space


def measure(n: int, repeats: int, min_time: float) -> dict[str, float]:
    env = scaled(n)
    obs = env.reset_arrays(seed=0)
    dt = env.config.physics_dt
    space = bare_pymunk(env)
    x = env.positions
    radius = env.config.sensing.radius
    ctrl = AnalyticController()
    ctrl.reset(env)
    zeros = np.zeros((n, 2))
    # the same with the numpy path (no numba kernels), to show what the kernels buy
    env_np = scaled(n, kernels="numpy")
    obs_np = env_np.reset_arrays(seed=0)
    ctrl_np = AnalyticController()
    ctrl_np.reset(env_np)
    par = scaled(n)
    par.reset(seed=0)
    zero_actions = {a: np.zeros(2, dtype=np.float32) for a in par.agents}

    def reset_if_done(e):
        if not e.agents:
            e.reset_arrays(seed=0)

    def env_step():
        reset_if_done(env)
        env.step_arrays(zeros)

    def env_step_numpy():
        reset_if_done(env_np)
        env_np.step_arrays(zeros)

    def par_step():
        if not par.agents:
            par.reset(seed=0)
        par.step(zero_actions)

    cases = {
        "a_bare_pymunk": lambda: space.step(dt),
        "a_plus_query_pairs": lambda: (space.step(dt), cKDTree(x).query_pairs(radius, output_type="ndarray")),
        "b_env_array": env_step,
        "b_env_array_numpy_path": env_step_numpy,
        "c_pettingzoo_parallel": par_step,
        "d_analytic_controller": lambda: ctrl.act(obs, env.agent_indices),
        "d_analytic_controller_numpy_path": lambda: ctrl_np.act(obs_np, env_np.agent_indices),
    }
    if not env._compiled:  # numba not installed: both rows would time the numpy path
        del cases["b_env_array_numpy_path"], cases["d_analytic_controller_numpy_path"]
    out = {}
    for name, fn in cases.items():
        out[name] = float(np.median([_timeit(fn, min_time) for _ in range(repeats)]))
    out.update(_peers(n, repeats, min_time))
    return out


def _peers(n: int, repeats: int, min_time: float, max_n: int = 1000) -> dict[str, float]:
    """MPE2 simple_spread and VMAS navigation as a user would run them, where installed.

    Both cost O(N²) per step (seconds at N = 1,000), so they run up to ``max_n`` with one
    timed step after a warm-up step.
    """
    out: dict[str, float] = {}
    if n > max_n:
        return out
    repeats, min_time = 1, 0.0
    try:
        from mpe2 import simple_spread_v3

        penv = simple_spread_v3.parallel_env(N=n, continuous_actions=True)
        penv.reset(seed=0)
        acts = {a: penv.action_space(a).sample() for a in penv.agents}
        out["e_mpe2_simple_spread"] = float(np.median([_timeit(lambda: penv.step(acts), min_time)
                                                       for _ in range(repeats)]))
    except ImportError:
        pass
    try:
        import torch
        import vmas

        room = max(1.0, 0.35 * np.sqrt(n))  # the default 1 m spawning box cannot hold many agents
        venv = vmas.make_env("navigation", num_envs=1, device="cpu", n_agents=n, continuous_actions=True,
                             world_spawning_x=room, world_spawning_y=room)
        venv.reset()
        acts = [torch.zeros(1, 2) for _ in range(n)]
        out["e_vmas_navigation"] = float(np.median([_timeit(lambda: venv.step(acts), min_time)
                                                    for _ in range(repeats)]))
    except ImportError:
        pass
    return out


def memory_over_resets(cycles: int = 1000) -> dict[str, float]:
    """RSS (MiB) after 100 and after ``cycles`` reset/step/close cycles of a 100-robot env."""
    import resource

    env = scaled(100)
    rss = []
    for i in range(cycles):
        env.reset_arrays(seed=i)
        env.step_arrays(np.zeros((100, 2)))
        env.close()
        if i + 1 in (100, cycles):
            rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    return {"rss_mib_after_100": rss[0], f"rss_mib_after_{cycles}": rss[1]}


def table(results: dict[int, dict[str, float]]) -> str:
    names = sorted({k for r in results.values() for k in r})
    lines = ["| N | case | µs/step | steps/s | agent-steps/s | × bare pymunk |", "|---|---|---|---|---|---|"]
    for n, r in results.items():
        for name in names:
            if name in r:
                t = r[name]
                lines.append(f"| {n} | {name} | {t * 1e6:,.0f} | {1 / t:,.0f} | {n / t:,.0f} | "
                             f"{t / r['a_bare_pymunk']:.1f} |")
    return "\n".join(lines)


def plot(results: dict[int, dict[str, float]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    sizes = sorted(results)
    for name in sorted({k for r in results.values() for k in r}):
        ns = [n for n in sizes if name in results[n]]
        ax.loglog(ns, [results[n][name] * 1e6 for n in ns], "o-", label=name)
    ax.set_xlabel("robots N")
    ax.set_ylabel("µs per step")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--min-time", type=float, default=0.3, help="seconds per timing (default 0.3)")
    p.add_argument("--out", type=Path, default=Path("runs/bench"))
    p.add_argument("--no-memory", action="store_true")
    args = p.parse_args(argv)
    results = {}
    for n in args.sizes:
        results[n] = measure(n, args.repeats, args.min_time)
        print(f"N = {n}: " + ", ".join(f"{k} {v * 1e6:,.0f} µs" for k, v in results[n].items()), flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    from swarm_region_env import kernels

    report = {"seconds_per_step": {str(n): r for n, r in results.items()}, "numba": kernels.AVAILABLE}
    if not args.no_memory:
        report["memory"] = memory_over_resets()
    (args.out / "bench.json").write_text(json.dumps(report, indent=1))
    text = table(results)
    if "memory" in report:
        text += "\n\nmemory: " + ", ".join(f"{k} = {v:.0f}" for k, v in report["memory"].items())
    (args.out / "table.md").write_text(text + "\n")
    plot(results, args.out / "cost_vs_n.png")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
