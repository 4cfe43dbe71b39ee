#!/bin/bash
# BenchMARL IPPO at its own defaults (lr 5e-5, 6,000 frames a batch, 45 minibatch passes, 10 envs a worker) with
# the robots' rewards standardised (the task's normalize_reward), on L3 at N = 100, 5 M agent-steps, training
# seed 0, evaluated on the 20 test seeds 1000-1019 (no choice is made from this run): queueBM_defaults.sh's IPPO,
# which was stopped unfinished there.
cd /work/clones/q6
export OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/bm-venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S ippo"
$PY scripts/benchmarl_runs.py --levels level3_door --algos ippo --seeds 0 --num-robots 100 --agent-steps 5000000 \
  --benchmarl-defaults --normalize-reward --episodes 20 --out runs/scale
date -u +"%H:%M:%S done"
