#!/bin/bash
# After queueR_ippo4.sh: MAPPO with a critic per robot, seed 1.
while pgrep -f queueR_ippo4.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
/work/main/.venv-benchmarl/bin/python scripts/benchmarl_runs.py --levels level3_door --algos mappo --seeds 1 \
  --num-robots 100 --agent-steps 5000000 --swarms 4 --critic-per-robot --out runs/scale
