#!/bin/bash
# MAPPO at N = 100 on L3 with one critic output per robot (--critic-per-robot), PPO's 5 M budget; after the
# N = 200 re-evaluations of the other clone.
while pgrep -f queueP_h.sh > /dev/null || pgrep -f queueO_h.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
/work/main/.venv-benchmarl/bin/python scripts/benchmarl_runs.py --levels level3_door --algos mappo --seeds 0 \
  --num-robots 100 --agent-steps 5000000 --swarms 4 --critic-per-robot --out runs/scale
