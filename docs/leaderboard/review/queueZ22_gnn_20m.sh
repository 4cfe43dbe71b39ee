#!/bin/bash
# GNN PPO's learning curve past 5 M: ppo-gnn-tuned as its family file has it (constant learning rate), L3 at
# N = 100, training seed 0, 20 M agent-steps, checkpoints at 1, 2, 5, 10, 15 and 20 M scored on validation seeds
# 500-507. At 5 M its record run at seed 0 was still rising (0.449, 0.593, 0.583, 0.609, 0.667 at 1-5 M).
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-gnn-tuned --level level3_door --seeds 0 --agent-steps 20000000 \
  --at 1 2 5 10 15 20 --episodes 8 --out runs/curves
date -u +"%H:%M:%S done"
