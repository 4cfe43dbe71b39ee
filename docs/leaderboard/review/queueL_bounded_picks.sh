#!/bin/bash
# Each PPO run's checkpoint picked again on the same validation episodes with a collision bound of 1 per robot
# (scripts/pick_checkpoint.py --max-collisions 1; the fewest collisions where no checkpoint is within it),
# the pick on the test seeds: the rule proposed after the score-only picks on L1 and L4 were seen to collide
# 32 and 64 times per robot on the test seeds (so reported as a rule made after seeing them).
export OMP_NUM_THREADS=1 MPLBACKEND=Agg
cd /work/main
PY=/work/main/.venv/bin/python
git log --oneline -1
$PY scripts/pick_checkpoint.py /work/clones/q3/runs/scale/level1_translating_n100_ppo-tuned /work/clones/q3/runs/scale/level4_tunnel_n100_ppo-tuned /work/clones/q3/runs/scale/level3_door_n100_ppo-tuned /work/clones/q2/runs/scale/level3_door_n100_ppo --episodes 8 --max-collisions 1 --out /work/clones/q3/runs/picked
