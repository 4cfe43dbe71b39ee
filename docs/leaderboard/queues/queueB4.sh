#!/bin/bash
# lane B, after B: N = 10 seeds 3 and 4 of L3's PPO and imitation+ppo
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
while pgrep -f queueB.sh > /dev/null; do sleep 20; done
R --configs level3_door_ppo level3_door_imitation_ppo --seeds 3 4 --sizes 10 20 50 100 200
echo QUEUE B4 DONE
