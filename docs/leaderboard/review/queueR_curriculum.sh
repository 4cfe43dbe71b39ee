#!/bin/bash
# PPO from the reward alone through a curriculum over N (family ppo-curriculum: ppo-tuned's searched
# configuration, 1 M agent-steps each at N = 10, 20, 50, then 2 M at N = 100), 3 seeds, each checkpoint
# scored at N = 100 on 8 validation seeds (500-507) as PPO's curve was: does the curriculum help?
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S start"
$PY scripts/curve_runs.py --family ppo-curriculum --level level3_door --seeds 0 1 2 --agent-steps 5000000 --at 1 2 3 4 5 --episodes 8 --out runs/curves
date -u +"%H:%M:%S done"
