#!/bin/bash
# Late fall, the learning rate: ppo-anneal-full with its learning rate annealed linearly to 0 over the run
# (lr_schedule, CleanRL's PPO default), L3 at N = 100, seed 0, 5 M agent-steps, a checkpoint every million
# scored on validation seeds 500-507.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "lr_schedule={final: 0.0}" --tag lr0
date -u +"%H:%M:%S done"
