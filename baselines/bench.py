"""Step costs, measured in one run on one machine: ``swarm-region bench``.

    swarm-region bench --out runs/bench [--sizes 10 100 1000 10000] [--swarms 1 16 64 256] [--no-vmas] [--no-ppo]

One swarm at the paper's density (door_circle scaled to N robots, paper interface, one physics step
of 2 ms per env step, zero actions): (a) bare pymunk stepping the same bodies and walls, (a+) the same
plus cKDTree.query_pairs at the sensing radius, (b) the env's array path (the numba kernels), (c) the
PettingZoo parallel API, (d) the analytic controller's compute. Many
swarms: ``make_vector`` at K swarms × N robots (paper interface, the same door_circle scaled to N),
and VMAS 1.5.2 ``navigation`` with K vectorised envs × N agents on the CPU (one torch thread) where
installed. Learning: SB3 PPO end to end on level 0 with K = 32 × N = 10, and the share of its wall
time spent stepping the environment. Medians over repeats, the cases compared in a row timed in
turn within each repeat (their ratios then survive a slow spell of the machine); a table (stdout,
table.md), bench.json, and a log-log plot of cost against N.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pymunk
from scipy.spatial import cKDTree

from baselines.analytic import AnalyticController
from swarm_region_env import make, make_vector

SCALED = {"scale_geometry": True, "physics_dt": 0.002, "substeps": 1}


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


def _medians(cases: dict[str, Callable[[], Any]], repeats: int, min_time: float, fewer: tuple[str, ...] = ()
             ) -> dict[str, float]:
    """Median seconds per call of each case over ``repeats`` rounds, the cases timed in turn within a
    round, so that a slow spell of the machine falls on all of them and their ratios hold; the cases
    named in ``fewer`` (slow ones) are timed in the first half of the rounds only."""
    times: dict[str, list[float]] = {name: [] for name in cases}
    for r in range(repeats):
        for name, fn in cases.items():
            if name not in fewer or r < max(1, repeats // 2):
                times[name].append(_timeit(fn, min_time))
    return {name: float(np.median(t)) for name, t in times.items()}


def bare_pymunk(env) -> pymunk.Space:
    """The env's bodies and walls in a plain pymunk space (the floor of a step)."""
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


def single_swarm(n: int, repeats: int, min_time: float) -> dict[str, float]:
    """Seconds per step of each single-swarm case at N robots."""
    env = make("door_circle", num_robots=n, **SCALED)
    obs = env.reset_arrays(seed=0)
    space = bare_pymunk(env)
    dt = env.config.physics_dt
    x = env.positions
    radius = env.config.sensing.radius
    ctrl = AnalyticController()
    ctrl.reset(env)
    zeros = np.zeros((n, 2))
    par = make("door_circle", num_robots=n, **SCALED)
    par.reset(seed=0)
    zero_actions = {a: np.zeros(2, dtype=np.float32) for a in par.possible_agents}

    def stepper(e):
        def step():
            if not e.agents:
                e.reset_arrays(seed=0)
            e.step_arrays(zeros)
        return step

    def par_step():
        if not par.agents:
            par.reset(seed=0)
        par.step(zero_actions)

    cases = {
        "a_bare_pymunk": lambda: space.step(dt),
        "a_plus_query_pairs": lambda: (space.step(dt), cKDTree(x).query_pairs(radius, output_type="ndarray")),
        "b_env_array": stepper(env),
        "c_pettingzoo_parallel": par_step,
        "d_analytic_controller": lambda: ctrl.act(obs, env.agent_indices),
    }
    return _medians(cases, repeats, min_time)


def vector(k: int, n: int) -> Callable[[], Any]:
    """One step of ``make_vector`` with K swarms of N robots (a callable to time)."""
    venv = make_vector("door_circle", num_swarms=k, num_robots=n, **SCALED)
    venv.reset_arrays(seed=0)
    zeros = np.zeros((venv.num_rows, 2))
    return lambda: venv.step_arrays(zeros)


def vmas_navigation(k: int, n: int) -> Callable[[], Any] | None:
    """One step of VMAS navigation with K envs × N agents on the CPU (None if not installed)."""
    try:
        import torch
        import vmas
    except ImportError:
        return None
    torch.set_num_threads(1)
    room = max(1.0, 0.35 * np.sqrt(n))  # the default 1 m spawning box cannot hold many agents
    env = vmas.make_env("navigation", num_envs=k, device="cpu", n_agents=n, continuous_actions=True,
                        world_spawning_x=room, world_spawning_y=room)
    env.reset()
    acts = [torch.zeros(k, 2) for _ in range(n)]
    return lambda: env.step(acts)


def ppo_end_to_end(timesteps: int = 200_000) -> dict[str, float]:
    """SB3 PPO on level 0, K = 32 × N = 10: agent-steps/s end to end and the env's share of the wall time."""
    import torch
    from stable_baselines3 import PPO

    from baselines.sb3_vec_env import SwarmRunner, make_sb3_env

    torch.set_num_threads(1)
    venv = make_sb3_env("level0_static", 32, duration=4.0)
    spent = [0.0]
    for runner in venv.runners:
        original = runner.step

        def timed(actions, _step=original):
            t = time.perf_counter()
            out = _step(actions)
            spent[0] += time.perf_counter() - t
            return out
        runner.step = timed
    assert all(isinstance(r, SwarmRunner) for r in venv.runners)
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=1024, n_epochs=5, seed=0, device="cpu", verbose=0)
    start = time.perf_counter()
    model.learn(timesteps)
    wall = time.perf_counter() - start
    venv.close()
    return {"agent_steps_per_s": model.num_timesteps / wall, "env_share": spent[0] / wall, "wall_s": wall,
            "timesteps": model.num_timesteps}


def memory_over_resets(cycles: int = 1000) -> dict[str, float]:
    """RSS (MiB) after 100 and after ``cycles`` reset/step/close cycles of a 100-robot env."""
    import resource

    env = make("door_circle")
    rss = []
    for i in range(cycles):
        env.reset_arrays(seed=i)
        env.step_arrays(np.zeros((100, 2)))
        env.close()
        if i + 1 in (100, cycles):
            rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    return {"rss_mib_after_100": rss[0], f"rss_mib_after_{cycles}": rss[1]}


def tables(single: dict[int, dict[str, float]], many: dict[str, Any]) -> str:
    names = sorted({k for r in single.values() for k in r})
    lines = ["| N | case | µs/step | steps/s | agent-steps/s | × bare pymunk |", "|---|---|---|---|---|---|"]
    for n, r in single.items():
        for name in names:
            if name in r:
                t = r[name]
                lines.append(f"| {n} | {name} | {t * 1e6:,.0f} | {1 / t:,.0f} | {n / t:,.0f} | "
                             f"{t / r['a_bare_pymunk']:.1f} |")
    if many:
        lines += ["", "| K swarms × N robots | make_vector µs/step | agent-steps/s | VMAS navigation agent-steps/s | "
                  "× VMAS |", "|---|---|---|---|---|"]
        for key, r in many.items():
            if not key.startswith("K"):
                continue
            ours, vm = r["agents"] / r["make_vector"], (r["agents"] / r["vmas"]) if r.get("vmas") else None
            lines.append(f"| {key[1:].replace('xN', ' × ')} | {r['make_vector'] * 1e6:,.0f} | {ours:,.0f} | "
                         f"{'–' if vm is None else f'{vm:,.0f}'} | {'–' if vm is None else f'{ours / vm:.1f}'} |")
    if "ppo" in many:
        p = many["ppo"]
        lines += ["", f"SB3 PPO end to end, level 0, K = 32 × N = 10: {p['agent_steps_per_s']:,.0f} agent-steps/s "
                      f"({p['timesteps']:,} in {p['wall_s']:.1f} s), {p['env_share']:.0%} of the wall time in the env"]
    return "\n".join(lines)


def plot(single: dict[int, dict[str, float]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    sizes = sorted(single)
    for name in sorted({k for r in single.values() for k in r}):
        ns = [n for n in sizes if name in single[n]]
        ax.loglog(ns, [single[n][name] * 1e6 for n in ns], "o-", label=name)
    ax.set_xlabel("robots N")
    ax.set_ylabel("µs per step")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(sizes: list[int], out: Path, repeats: int = 5, swarms: list[int] | None = None, vmas: bool = True,
        ppo: bool = True, min_time: float = 0.3, memory: bool = True) -> str:
    """Measure everything named in the module docstring; write bench.json, table.md, cost_vs_n.png; the table."""

    single = {}
    for n in sizes:
        single[n] = single_swarm(n, repeats, min_time)
        print(f"N = {n}: " + ", ".join(f"{k} {v * 1e6:,.0f} µs" for k, v in single[n].items()), flush=True)
    many: dict[str, Any] = {}
    for n in (10, 100):
        for k in swarms or []:
            cases = {"make_vector": vector(k, n)}
            theirs = vmas_navigation(k, n) if vmas else None
            if theirs is not None:
                cases["vmas"] = theirs
            entry = {"agents": k * n, **_medians(cases, repeats, min_time, fewer=("vmas",))}
            many[f"K{k}xN{n}"] = entry
            print(f"K = {k} × N = {n}: " + ", ".join(f"{a} {b * 1e6:,.0f} µs" for a, b in entry.items()
                                                    if a != "agents" and b is not None), flush=True)
    if ppo:
        many["ppo"] = ppo_end_to_end()
    out.mkdir(parents=True, exist_ok=True)
    report = {"seconds_per_step": {str(n): r for n, r in single.items()}, "many_swarms": many}
    if memory:
        report["memory"] = memory_over_resets()
    (out / "bench.json").write_text(json.dumps(report, indent=1))
    text = tables(single, many)
    if memory:
        text += "\n\nmemory: " + ", ".join(f"{k} = {v:.0f}" for k, v in report["memory"].items())
    (out / "table.md").write_text(text + "\n")
    plot(single, out / "cost_vs_n.png")
    print(text)
    return text
