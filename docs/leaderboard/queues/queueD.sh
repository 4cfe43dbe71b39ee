#!/bin/bash
# lane D: the permutation-invariant policy by imitation then PPO, over mixed sizes (the transfer to N = 200)
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_mixed_set_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
echo QUEUE D DONE
