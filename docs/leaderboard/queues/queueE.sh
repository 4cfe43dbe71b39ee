#!/bin/bash
# lane E: the SB3 families short of five runs at N = 100 (PPO on L1 and L4, Deep Sets PPO on L3), seeds 3-4
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level1_translating_n100_ppo level4_tunnel_n100_ppo --seeds 3 4 --sizes 100
R --configs level3_door_n100_set --seeds 3 4 --sizes 100
echo QUEUE E DONE
