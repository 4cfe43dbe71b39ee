"""A CleanRL-style PPO over make_vector as a Gymnasium VectorEnv (every robot slot a sub-environment).

    python examples/cleanrl_ppo.py --level level0_static --updates 40 --save actor.pt
    swarm-region evaluate --scenario level0_static --model actor.pt --split validation   # its row

``--save`` writes the actor (observations (N, D) → mean actions (N, 2)) with ``torch.save``, which
``swarm-region evaluate --model`` ranks beside the board's rows (docs/compare.md). The swarms reset from the
training split's seeds (baselines.splits), apart from every validation and test seed.
"""

import argparse

import numpy as np
import torch
from torch import nn

from baselines.splits import training_seeds
from swarm_region_env import make_vector

p = argparse.ArgumentParser()
p.add_argument("--level", default="level0_static")
p.add_argument("--updates", type=int, default=40)
p.add_argument("--steps", type=int, default=32, help="steps per rollout, of 32 swarms × N slots")
p.add_argument("--num-robots", type=int, default=None, help="robots per swarm (default the level's, 10)")
p.add_argument("--seed", type=int, default=0, help="the run's seed (torch, and the training split's swarms)")
p.add_argument("--save", default=None, help="write the actor here (torch.save; for swarm-region evaluate --model)")
args = p.parse_args()
torch.manual_seed(args.seed)
torch.set_num_threads(1)
size = {} if args.num_robots is None else {"num_robots": args.num_robots}
env = make_vector(args.level, num_swarms=32, duration=4.0, autoreset_mode="SameStep", **size)
n, d, gamma, lam = env.num_envs, env.single_observation_space.shape[0], 0.98, 0.95


def mlp(out):
    return nn.Sequential(nn.Linear(d, 64), nn.Tanh(), nn.Linear(64, 64), nn.Tanh(), nn.Linear(64, out))


actor, critic, log_std = mlp(2), mlp(1), nn.Parameter(torch.zeros(2))
opt = torch.optim.Adam([*actor.parameters(), *critic.parameters(), log_std], lr=3e-4)
obs = torch.as_tensor(env.reset(seed=training_seeds(args.seed))[0])
for update in range(args.updates):
    rollout, inside = [], []
    for _ in range(args.steps):
        with torch.no_grad():
            dist = torch.distributions.Normal(actor(obs), log_std.exp())
            act = dist.sample()
        nxt, rew, term, trunc, infos = env.step(act.clamp(-1, 1).numpy())
        done = term | trunc
        nxt = torch.as_tensor(nxt)
        # SAME_STEP autoreset: a done slot's next observation starts a new episode; its value comes from final_obs
        final = torch.as_tensor(infos["final_obs"]) if done.any() else nxt
        last = torch.where(torch.as_tensor(done)[:, None], final, nxt)
        with torch.no_grad():
            boot = critic(last).squeeze(-1) * torch.as_tensor(~term, dtype=torch.float32)  # no value after termination
            value = critic(obs).squeeze(-1)
        rollout.append((obs, act, dist.log_prob(act).sum(-1), torch.as_tensor(rew, dtype=torch.float32), value, boot,
                        torch.as_tensor(done, dtype=torch.float32)))
        inside.append(infos["inside"][infos["_inside"]].mean())
        obs = nxt
    o, a, logp, r, v, boot, done = (torch.stack(x) for x in zip(*rollout, strict=True))
    adv, running = torch.zeros_like(r), torch.zeros(n)
    for t in reversed(range(args.steps)):  # GAE, cut where a slot's episode ended
        running = r[t] + gamma * boot[t] - v[t] + gamma * lam * (1.0 - done[t]) * running
        adv[t] = running
    flat = [x.reshape(args.steps * n, *x.shape[2:]) for x in (o, a, logp, adv, adv + v)]
    for _ in range(5):
        for idx in torch.randperm(args.steps * n).split(1024):
            bo, ba, blogp, badv, bret = (x[idx] for x in flat)
            badv = (badv - badv.mean()) / (badv.std() + 1e-8)
            ratio = (torch.distributions.Normal(actor(bo), log_std.exp()).log_prob(ba).sum(-1) - blogp).exp()
            policy_loss = -torch.min(ratio * badv, ratio.clamp(0.8, 1.2) * badv).mean()
            loss = policy_loss + 0.5 * ((critic(bo).squeeze(-1) - bret) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
    print(f"update {update + 1}: {(update + 1) * args.steps * n} agent-steps, mean reward {r.mean():.3f}, "
          f"within 2 cm {np.mean(inside):.3f}", flush=True)
if args.save:
    torch.save(actor, args.save)
    print(f"wrote {args.save}")
