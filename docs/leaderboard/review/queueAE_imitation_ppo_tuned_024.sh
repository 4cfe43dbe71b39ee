#!/bin/bash
# imitation+ppo-tuned's record runs (its search's best, trial 40: 2.5 M DAgger agent-steps in
# imitation_half-tuned, then 2.5 M PPO from its model; final models), L3 at N = 100, training seeds 0 2 4 in
# turn: validation rows (500-519), then test rows (1000-1019). scale_runs trains the first stage where it is
# missing. Seeds 1 3 ran beside it from a second clone (queueAE_imitation_ppo_tuned_13.sh).
cd /work/clones/q2
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S validation"
$PY scripts/scale_runs.py --families imitation+ppo-tuned:level3_door:100 --seeds 0 2 4 --sizes 100 --split validation --parallel 1 --out runs/scale
date -u +"%H:%M:%S test"
$PY scripts/scale_runs.py --families imitation+ppo-tuned:level3_door:100 --seeds 0 2 4 --sizes 100 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
