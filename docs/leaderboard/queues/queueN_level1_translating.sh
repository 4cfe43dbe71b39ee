#!/bin/bash
# lane N: mixed sizes up to 150 on level1_translating, seed 0 (pilot), then seeds 1-4
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level1_translating_mixed_150_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
echo PILOT DONE
R --configs level1_translating_mixed_150_imitation_ppo --seeds 1 2 3 4 --sizes 10 20 50 100 200
echo QUEUE N DONE
