"""AgileRL's IPPO on a learning level, through a robot leaving (and any robot the policy loses).

    python3 -m venv .venv-agilerl && . .venv-agilerl/bin/activate
    pip install torch==2.13.0 agilerl==2.58.0 peft && pip install -e .
    python examples/agilerl_ippo.py --level level0_static --steps 5000

AgileRL keeps one slot per possible agent and fills the slot of an agent that left with NaN
rewards and dones, which IPPO 2.58 feeds into its advantages: every action then becomes NaN. The
env is therefore wrapped in :func:`swarm_region_env.wrappers.all_agents` (every possible agent in
every step, an absent one with a zero observation, reward 0 and terminated True). ``--no-wrapper``
runs without it, to see the failure. AgileRL 2.58 needs ``peft`` installed to import IPPO.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch


def make_env(level: str, leave_at: float, wrap: bool):
    from swarm_region_env import swarm_region_v0
    from swarm_region_env.wrappers import all_agents

    env = swarm_region_v0.parallel_env(scenario=level, events=[{"time": leave_at, "kind": "leave", "robot": 3}])
    return all_agents(env) if wrap else env


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--level", default="level0_static", help="a learning level (default level0_static)")
    p.add_argument("--steps", type=int, default=5000, help="environment steps to train, all envs together")
    p.add_argument("--num-envs", type=int, default=2, help="AgileRL's vectorised env copies (processes)")
    p.add_argument("--leave-at", type=float, default=0.3, help="robot_3 leaves at this time, s")
    p.add_argument("--no-wrapper", action="store_true", help="without all_agents (AgileRL's NaN placeholders)")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()

    from agilerl.algorithms import IPPO
    from agilerl.vector.pz_async_vec_env import AsyncPettingZooVecEnv

    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    torch.set_num_threads(1)
    fns = [lambda: make_env(args.level, args.leave_at, not args.no_wrapper) for _ in range(args.num_envs)]
    venv = AsyncPettingZooVecEnv(fns)
    probe = fns[0]()
    agents = list(probe.possible_agents)
    agent = IPPO([probe.observation_space(a) for a in agents], [probe.action_space(a) for a in agents],
                 agent_ids=agents, learn_step=256, batch_size=256, lr=3e-4, device="cpu")
    obs, info = venv.reset(seed=args.seed)
    start, steps, updates, episodes = time.perf_counter(), 0, 0, 0
    while steps < args.steps:
        buffers = {k: {a: [] for a in agents} for k in ("states", "actions", "log_probs", "rewards", "dones",
                                                         "values")}
        done = {a: np.zeros(args.num_envs) for a in agents}
        for _ in range(agent.learn_step // args.num_envs):
            action, log_prob, _, value = agent.get_action(obs=obs, infos=info)
            clipped = {a: np.clip(act, probe.action_space(a).low, probe.action_space(a).high)
                       for a, act in action.items()}
            next_obs, reward, terminated, truncated, info = venv.step(clipped)
            for a in obs:
                for key, item in (("states", obs), ("actions", action), ("log_probs", log_prob),
                                  ("rewards", reward), ("values", value), ("dones", done)):
                    buffers[key][a].append(item[a])
            done = {a: np.logical_or(terminated[a], truncated[a]).astype(float) for a in terminated}
            episodes += int(sum(all(d[i] for d in done.values()) for i in range(args.num_envs)))
            obs = next_obs
            steps += args.num_envs
        agent.learn((buffers["states"], buffers["actions"], buffers["log_probs"], buffers["rewards"],
                     buffers["dones"], buffers["values"], obs, done))
        updates += 1
        # the actions of robots present (a finite observation) must be finite; an absent one's are dropped
        finite = all(np.all(np.isfinite(np.asarray(action[a])[np.all(np.isfinite(np.asarray(obs[a])), axis=-1)]))
                     for a in agents)
        mean_reward = float(np.nanmean([np.nanmean(np.asarray(r)) for r in buffers["rewards"].values()]))
        print(f"update {updates}: {steps} steps, {episodes} episodes ended, mean reward {mean_reward:.3f}, "
              f"actions finite: {finite}, {time.perf_counter() - start:.1f} s", flush=True)
        if not finite:
            raise SystemExit("IPPO's actions became NaN")
    venv.close()
    print(f"IPPO trained {steps} steps on {args.level} through robot_3 leaving at {args.leave_at} s")


if __name__ == "__main__":
    main()
