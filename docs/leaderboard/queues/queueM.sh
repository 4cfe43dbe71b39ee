#!/bin/bash
# lane M: the N = 100-weighted mix on L1, seeds 1-4; waits for lane K
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
while pgrep -f "queueK.sh" > /dev/null; do sleep 15; done
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level1_translating_mixed_large_imitation_ppo --seeds 1 2 3 4 --sizes 10 20 50 100 200
echo QUEUE M DONE
