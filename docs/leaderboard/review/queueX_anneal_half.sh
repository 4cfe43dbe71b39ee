#!/bin/bash
# ppo-anneal-full with its std at 0.1 from half the run on (std_schedule.fraction 0.5), L3 at N = 100, seed 0,
# 5 M agent-steps, every checkpoint on validation seeds 500-507: does PPO recover its best mean once the noise
# is small for 2.5 M agent-steps?
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --set std_schedule.fraction=0.5 --tag half --out runs/curves
date -u +"%H:%M:%S done"
