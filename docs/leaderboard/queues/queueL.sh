#!/bin/bash
# lane L: the N = 100-weighted mix on L3, seeds 1-4 (seed 0: 0.971 at N = 100, 0.837 at N = 200)
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_mixed_large_imitation_ppo --seeds 1 2 3 4 --sizes 10 20 50 100 200
echo QUEUE L DONE
