#!/bin/bash
# Late fall, the discount: ppo-anneal-full with gamma 0.995 (a 4 s horizon at the 20 ms step against 0.98's 1 s),
# the reward's shaping and lost penalty at the same discount (env.interface.reward.gamma), L3 at N = 100, seed 0,
# 5 M agent-steps, a checkpoint every million scored on validation seeds 500-507.
cd /work/clones/q2
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set hyperparams.gamma=0.995 --set env.interface.reward.gamma=0.995 --tag g995
date -u +"%H:%M:%S done"
