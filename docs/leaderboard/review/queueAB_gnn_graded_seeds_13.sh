#!/bin/bash
# ppo-gnn-graded's record runs (the family file, 20 M agent-steps, final models), L3 at N = 100, training
# seeds 1 3 in turn: validation rows (500-519), then test rows (1000-1019). The seeds are split over two clones so
# that two run at once; a run cut short at a session's end is retrained from the start.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S validation"
$PY scripts/scale_runs.py --families ppo-gnn-graded:level3_door:100 --seeds 1 3 --sizes 100 --split validation --parallel 1 --out runs/scale
date -u +"%H:%M:%S test"
$PY scripts/scale_runs.py --families ppo-gnn-graded:level3_door:100 --seeds 1 3 --sizes 100 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
