#!/bin/bash
# GNN PPO's trial 28 (no fall by 5 M at seed 0, queueZ16_gnn_top.sh) again at training seed 1, to 5 M, every
# checkpoint on validation seeds 500-507: a second seed of the search's most promising run so far.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S trial 28 seed 1"
$PY scripts/top_trials.py /work/clones/q1/runs/tune/ppo-gnn_level3_door_n100_2000k.db --family ppo-gnn --level level3_door \
  --top 2 --skip 30 --seed 1 --agent-steps 5000000 --episodes 8 --out runs/top_trials_seed1
date -u +"%H:%M:%S done"
