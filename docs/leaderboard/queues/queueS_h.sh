#!/bin/bash
# After queueR_ippo.sh: the 5 M imitation (DAgger) rows at N = 100 to 5 runs, L3 then L4.
while pgrep -f queueR_ippo.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_n100_imitation --seeds 1 2 3 4 --sizes 100
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level4_tunnel_n100_imitation --seeds 1 2 3 4 --sizes 100
