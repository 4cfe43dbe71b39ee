#!/bin/bash
# GNN PPO after its search: ppo-gnn-tuned (trial 45's configuration) at the board's 5 M agent-steps, training
# seeds 0-4 in turn, L3 at N = 100: validation rows, then test rows. Started at a session's end; a run cut
# short there is retrained from the start.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S validation"
$PY scripts/scale_runs.py --families ppo-gnn-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split validation --parallel 1 --out runs/scale
date -u +"%H:%M:%S test"
$PY scripts/scale_runs.py --families ppo-gnn-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
