#!/bin/bash
# After queueR_ippo.sh: the 5 M imitation (DAgger) row of L3 at N = 100 to 5 runs, then MAPPO with a
# critic per robot, seed 2.
while pgrep -f queueR_ippo.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
/work/main/.venv/bin/python scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_n100_imitation --seeds 1 2 3 4 --sizes 100
/work/main/.venv-benchmarl/bin/python scripts/benchmarl_runs.py --levels level3_door --algos mappo --seeds 2 \
  --num-robots 100 --agent-steps 5000000 --swarms 4 --critic-per-robot --out runs/scale
