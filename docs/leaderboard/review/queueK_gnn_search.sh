#!/bin/bash
# PPO over the neighbour graph (the `ppo-gnn` family) on L3 at N = 100: the same search as PPO's (queueB_ppo.sh), 40 trials of
# 2 M agent-steps, each scored on validation seeds 500-507. Resumes where it stopped (Optuna in SQLite).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
$PY -m baselines.tuning learner --family ppo-gnn --level level3_door --trials 40 --trial-steps 2000000 --episodes 8 --out runs/tune
