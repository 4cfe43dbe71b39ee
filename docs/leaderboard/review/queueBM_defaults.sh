#!/bin/bash
# BenchMARL at its own defaults (lr 5e-5, 6,000 frames a batch, 45 minibatch passes, 10 envs a worker) with the
# robots' rewards standardised (the task's normalize_reward), on L3 at N = 100, 5 M agent-steps (50,000 swarm-
# steps), MAPPO then IPPO, training seed 0, each evaluated on the 20 test seeds 1000-1019 (no choice is made
# from these runs). Runs in the BenchMARL venv (/work/bm-venv: torch 2.13.0, torchrl 0.11.1, benchmarl 1.5.2).
cd /work/clones/q6
export OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/bm-venv/bin/python
git log --oneline -1
while pgrep -f "queueZ9_adam_long.sh" > /dev/null; do sleep 10; done
for algo in mappo ippo; do
  date -u +"%H:%M:%S $algo"
  $PY scripts/benchmarl_runs.py --levels level3_door --algos $algo --seeds 0 --num-robots 100 --agent-steps 5000000 \
    --benchmarl-defaults --normalize-reward --episodes 20 --out runs/scale
done
date -u +"%H:%M:%S done"
