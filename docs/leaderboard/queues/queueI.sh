#!/bin/bash
# lane I: the N = 10 rows of L1 and L4 to five runs (PPO, imitation+ppo), seeds 1-4
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level1_translating_ppo level4_tunnel_ppo --seeds 1 2 3 4 --sizes 10
echo QUEUE I DONE
