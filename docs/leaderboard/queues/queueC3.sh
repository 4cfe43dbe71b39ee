#!/bin/bash
# lane C, third batch: mixed-size imitation+ppo seeds 2-4 on L3 and L1
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_mixed_imitation_ppo level1_translating_mixed_imitation_ppo --seeds 2 3 4 --sizes 10 20 50 100 200
echo QUEUE C3 DONE
