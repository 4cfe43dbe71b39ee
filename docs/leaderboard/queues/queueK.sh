#!/bin/bash
# lane K: mixed sizes weighted to N = 100, L3 and L1, seed 0; waits for lane I
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
while pgrep -f "queueI.sh" > /dev/null; do sleep 20; done
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_mixed_large_imitation_ppo level1_translating_mixed_large_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
echo QUEUE K DONE
