"""A side-by-side GIF of one level's episode: the analytic controller (its own 2 ms, force actions; the
gains tuned on validation seeds by default, ``--reference analytic`` for the paper's) and a learned model,
from the same start (the same seed, a validation seed by default), one frame per 0.1 s of the episode.

    python scripts/side_by_side.py --model docs/leaderboard/review/models/level3_door_n100_imitation+ppo.zip \\
        --num-robots 100 --seed 500 --out docs/leaderboard/review/level3_door_n100.gif

Prints each side's formation score, its fraction in formation at 0.9 r·s and collisions per robot for the
episode drawn.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from baselines.evaluate import PAPER_PERIOD, analytic_config
from baselines.learned import LearnedPolicy
from baselines.policies import make_policy
from baselines.results import write_gif
from baselines.rollout import frame_stride, run_episode
from swarm_region_env import SwarmRegionEnv


def labelled(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame with ``text`` drawn in its bottom left corner (pygame-ce's default font; the renderer
    writes the time at the top)."""
    import pygame

    pygame.font.init()
    surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.swapaxes(0, 1)))
    surface.blit(pygame.font.Font(None, 26).render(text, True, (20, 20, 20)), (10, frame.shape[0] - 28))
    return pygame.surfarray.array3d(surface).swapaxes(0, 1).copy()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--model", required=True, help="a saved model .zip (its task is the level)")
    p.add_argument("--num-robots", type=int, default=None, help="robots (default: the model's task)")
    p.add_argument("--seed", type=int, default=500,
                   help="the episode (default 500, a validation seed: a picture is a choice)")
    p.add_argument("--reference", choices=("analytic-tuned", "analytic"), default="analytic-tuned",
                   help="the gains: tuned on validation seeds (configs/tuned/; the default) or the paper's")
    p.add_argument("--label", default=None, help="the learned side's label (default: the model's folder)")
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args()
    learned = LearnedPolicy.load(args.model)
    task = learned.task_config(**({} if args.num_robots is None else {"num_robots": args.num_robots}))
    controller = "tuned controller" if args.reference == "analytic-tuned" else "paper's controller"
    sides = [(f"{controller} (2 ms, force)", args.reference, analytic_config(task, PAPER_PERIOD)),
             (args.label or Path(args.model).stem, learned, task)]
    frames = []
    for label, policy, cfg in sides:
        env = SwarmRegionEnv(None, config=cfg, render_mode="rgb_array")
        roll = run_episode(env, make_policy(policy) if isinstance(policy, str) else policy, seed=args.seed,
                           gif_every=frame_stride(env))
        s = roll.summary
        print(f"{label}: formation score {s['formation_score']:.3f}, in formation at 0.9 "
              f"{s['time_avg_fraction_in_formation']:.3f}, within 2 cm {s['time_avg_fraction_inside']:.3f}, "
              f"collisions/robot {s['collisions_per_robot']:.2f}")
        frames.append([labelled(f, f"{label}: formation score {s['formation_score']:.2f}")
                       for f in roll.frames])
        env.close()
    count = min(len(f) for f in frames)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_gif([np.hstack([side[i] for side in frames]) for i in range(count)], args.out)
    print(f"wrote {args.out} ({count} frames)")


if __name__ == "__main__":
    main()
