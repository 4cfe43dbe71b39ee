"""How far the env's array step could fall without changing what its kernels compute.

    python -m benchmarks.step_floor [--robots 100] [--repeats 5]

Times, in one process and in turn: a bare pymunk step of the same bodies and walls, the env's array
step (``step_arrays``, the bench's case b: door_circle scaled to N, one 2 ms physics step per env step,
zero actions), and the *floor*: the same compiled calls that step makes (force pass, velocity update
written back through pymunk.batch, pymunk's step, contact counting, the clock, the fused observation
pass, the paper reward, the bookkeeping, the step metrics) called back to back with none of the
engine's Python around them. The floor reaches into the world's buffers on purpose and skips what the
engine must do (events, interfaces, lost robots, the snapshot, the results), so it is a bound to read,
not a step to use. Process time, best of ``repeats`` rounds of 3,000 calls each.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pymunk.batch as pb

from baselines.bench import SCALED, bare_pymunk
from swarm_region_env import actions as act
from swarm_region_env import kernels, make
from swarm_region_env.metrics import SCORE_SPACINGS, STEP_KEYS
from swarm_region_env.physics import _ARB, _VEL


def _per_call(fn, repeats: int, calls: int = 3000) -> float:
    """Best process time per call of ``fn`` over ``repeats`` rounds, µs."""
    for _ in range(200):
        fn()
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - start) / calls)
    return best * 1e6


def floor_step(env, actions: np.ndarray | None = None):
    """A callable making the array step's compiled calls back to back (see the module docstring), with
    force actions (N, 2) in [−1, 1] held at every call (default zeros)."""
    core, cfg = env.core, env.config
    world, backend = core.world, core.backend
    fused = backend.fused_pass(cfg, core.region, core.motion, paper_observation=True)
    n, K, dt = world.num_robots, core.num_swarms, core.control_dt
    held = np.zeros((n, 2)) if actions is None else np.asarray(actions, dtype=float)
    factor, w = float(cfg.action.u_max) if cfg.action.scale == "normalized" else 1.0, cfg.reward
    clock = core.clock
    state = {"steps": clock.steps}
    score_d2 = (np.asarray(SCORE_SPACINGS) * cfg.spacing_radius) ** 2
    box = float(act.bound(cfg.action))
    no_terms = np.empty((0, 4))
    paper_c = kernels.PaperRewardConstants(w.w_region, w.w_spacing, w.w_effort, w.w_collision, dt)

    def step():
        u, _ = kernels.force_command(held, box, factor, float(cfg.action.u_max))
        world._native_u[world._row_native] = u
        counts = (np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(K, np.int64), np.zeros(K, np.int64))
        scratch = np.empty((2, n), np.int64)
        kernels.semi_implicit_velocity(world._records(_VEL, 2), world._native_u, world._native_beta, world._native_dt_m,
                                       world._velocity)
        pb.set_space_bodies(world.space, _VEL, world._velocity_buf)
        world.space.step(world.dt)
        buf = world._arb_buf
        buf.clear()
        pb.get_space_arbiters(world.space, _ARB, buf)
        kernels.count_contacts(np.frombuffer(buf.int_buf(), dtype=np.int64), world._sorted_ids, world._sorted,
                               world.swarm, counts, scratch)
        state["steps"], t, up, _ = kernels.tick(state["steps"], clock.done, clock.t0, dt, 10**9)
        states, a, _, obs = fused(t, world)
        reward = kernels.paper_reward(a.region_penalty, a.spacing_penalty, u, counts[0], counts[1], paper_c, no_terms)
        kernels.account((reward, reward.copy(), world.swarm, core.slot, counts[0], counts[1], a.outside),
                        core.episodes.returns, core.episodes.paper_returns, up, cfg.inside_tolerance)
        kernels.step_metrics((world.swarm, a.outside, a.f, a.neighbor_distance, a.spacing_pairs, a.spacing_d2,
                              a.wall_distance, a.x, states.xo, u, t, counts[2], counts[3], core.episodes.lost,
                              counts[0]), (dt, cfg.spacing_radius, cfg.inside_tolerance, True, core.wall_far_side,
                                           0.0, score_d2), np.empty((K, len(STEP_KEYS))))
        return obs, reward
    return step


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robots", type=int, default=100)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args(argv)
    env = make("door_circle", num_robots=args.robots, **SCALED)
    env.reset_arrays(seed=0)
    space, dt = bare_pymunk(env), env.config.physics_dt
    zeros = np.zeros((args.robots, 2))

    def engine():
        if not env.agents:
            env.reset_arrays(seed=0)
        env.step_arrays(zeros)

    floor_env = make("door_circle", num_robots=args.robots, **SCALED)
    floor_env.reset_arrays(seed=0)
    floor = floor_step(floor_env)
    for _ in range(3):
        bare = _per_call(lambda: space.step(dt), args.repeats, 20000)
        full, low = _per_call(engine, args.repeats), _per_call(floor, args.repeats)
        print(f"N = {args.robots}: bare pymunk {bare:.2f} µs; env array step {full:.1f} µs ({full / bare:.1f}×); "
              f"its compiled calls back to back {low:.1f} µs ({low / bare:.1f}×)", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
