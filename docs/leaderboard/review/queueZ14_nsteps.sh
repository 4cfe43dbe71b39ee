#!/bin/bash
# Late fall, the critic's bootstrap: ppo-anneal-full with rollouts of 128 control periods instead of 32 (the
# same minibatch of 6,400 and as many gradient steps in all; at γ = 0.98 a 32-step rollout takes half of each
# return's weight from the critic's value at its end, a 128-step one 8 %), L3 at N = 100, seed 0, 5 M
# agent-steps, a checkpoint every million scored on validation seeds 500-507.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set hyperparams.n_steps=128 --tag n128
date -u +"%H:%M:%S done"
