#!/bin/bash
# GNN PPO with both 5 M probes' changes, over 20 M: ppo-gnn-tuned paid the graded crowding indicator
# (formation_spacings at the score's five spacings; 0.696 at 5 M against 0.667) with its learning rate annealed
# to 0 over the run (0.685 at 5 M), L3 at N = 100, training seed 0, checkpoints at 1, 2, 5, 10, 15 and 20 M scored
# on validation seeds 500-507.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-gnn-tuned --level level3_door --seeds 0 --agent-steps 20000000 \
  --at 1 2 5 10 15 20 --episodes 8 --out runs/curves --set "lr_schedule={final: 0.0}" \
  --set "env.interface.reward.formation_spacings=[0.8, 0.85, 0.9, 0.95, 1.0]" --tag graded-lr0-20m
date -u +"%H:%M:%S done"
