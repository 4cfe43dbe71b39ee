#!/bin/bash
# lane C, second batch: PPO and Deep Sets PPO from scratch over mixed sizes
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_mixed_ppo level3_door_mixed_set --seeds 0 --sizes 10 20 50 100 200
echo QUEUE C2 DONE
