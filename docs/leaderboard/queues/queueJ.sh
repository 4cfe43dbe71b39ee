#!/bin/bash
# lane J: the N = 10 imitation+ppo rows of L1 and L4, seeds 1-4; waits for lane F (IPPO)
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
while pgrep -f "benchmarl_runs.py" > /dev/null; do sleep 20; done
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level1_translating_imitation_ppo level4_tunnel_imitation_ppo --seeds 1 2 3 4 --sizes 10
echo QUEUE J DONE
