#!/bin/bash
# After queueR_ippo4.sh: PPO over mixed sizes on L3 to 5 runs.
while pgrep -f queueR_ippo4.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_ppo --seeds 1 2 3 4 --sizes 10 20 50 100 200
