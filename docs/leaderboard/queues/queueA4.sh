#!/bin/bash
# lane A, second batch (trimmed: a Deep Sets PPO run at N = 100 takes 15 min here)
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
while pgrep -f queueA.sh > /dev/null; do sleep 20; done
R --configs level3_door_n100_imitation level4_tunnel_n100_imitation --seeds 0
R --configs level4_tunnel_n100_ppo level1_translating_n100_ppo --seeds 1 2
R --configs level3_door_n100_set --seeds 1 2
R --configs level3_door_n100_ppo --seeds 3 4
echo QUEUE A4 DONE
