#!/bin/bash
# GNN PPO's search, second rung, before the search ends (31 of 40 trials, 2026-12-23 23:20 UTC): its best two
# trials so far (30: 0.667, 28: 0.649 at 2 M on validation) at the board's 5 M, training seed 0, every
# checkpoint on validation seeds 500-507 — does the GNN family fall after its peak as PPO's MLP does?
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S top trials"
$PY scripts/top_trials.py /work/clones/q1/runs/tune/ppo-gnn_level3_door_n100_2000k.db --family ppo-gnn --level level3_door \
  --top 2 --agent-steps 5000000 --episodes 8 --out runs/top_trials
date -u +"%H:%M:%S done"
