#!/bin/bash
# After queueS_g.sh: the 5 M imitation (DAgger) row of L4 at N = 100 to 5 runs, then PPO over mixed sizes on L3.
while pgrep -f queueS_g.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level4_tunnel_n100_imitation --seeds 1 2 3 4 --sizes 100
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_ppo --seeds 1 2 3 4 --sizes 10 20 50 100 200
