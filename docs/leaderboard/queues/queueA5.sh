#!/bin/bash
# lane A, last batch: after the L4/L1 PPO seeds 1-2 of A4, PPO at N = 100 on L3 seeds 3-4 (Deep Sets seeds 1-2 left out: 15 min each here)
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
while pgrep -f "configs level4_tunnel_n100_ppo level1_translating_n100_ppo" > /dev/null; do sleep 20; done
R --configs level3_door_n100_ppo --seeds 3 4
echo QUEUE A5 DONE
