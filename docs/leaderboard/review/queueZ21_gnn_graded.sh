#!/bin/bash
# GNN PPO paid what the score measures: ppo-gnn-tuned with its crowding indicator averaged over the score's five
# spacings (interface.reward.formation_spacings [0.8, 0.85, 0.9, 0.95, 1.0]) instead of 0.9 alone, L3 at
# N = 100, training seed 0, 5 M agent-steps, a checkpoint every million scored on validation seeds 500-507.
# Its record run at seed 0 holds 82 % of its robots at 0.90 r·s and 43 % at 0.95, the tuned controller 99 % and
# 98 %: most of the gap is at 0.95, where the reward's indicator at 0.9 pays nothing.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
while pgrep -f queueZ20_gnn_plain_curve.sh > /dev/null; do sleep 20; done
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-gnn-tuned --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "env.interface.reward.formation_spacings=[0.8, 0.85, 0.9, 0.95, 1.0]" --tag graded
date -u +"%H:%M:%S done"
