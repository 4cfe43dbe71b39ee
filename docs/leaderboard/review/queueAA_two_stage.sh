#!/bin/bash
# Imitation + PPO's search (DAgger then PPO from its model, 1 M + 1 M agent-steps a trial), as PPO's
# (queueB_ppo.sh): 40 trials of 2 M agent-steps on L3 at N = 100, each scored on validation seeds 500-507.
# Resumes where it stopped (Optuna in SQLite).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
$PY -m baselines.tuning learner --family imitation+ppo --level level3_door --trials 40 --trial-steps 2000000 --episodes 8 --out runs/tune
