#!/bin/bash
# ppo-anneal-lr (reading 10 of late_fall.md: ppo-anneal-full with its learning rate annealed to 0) at the
# board's 5 M agent-steps, 5 training seeds, L3 at N = 100: validation rows, then test rows. The DAgger-then-PPO
# search (queueAA) is paused meanwhile (SIGSTOP) so that the cores hold two GNN workers and this.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S validation"
$PY scripts/scale_runs.py --families ppo-anneal-lr:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split validation --parallel 1 --out runs/scale
date -u +"%H:%M:%S test"
$PY scripts/scale_runs.py --families ppo-anneal-lr:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
