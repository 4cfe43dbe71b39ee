#!/bin/bash
# IPPO at N = 100 on L3, seeds 3 and 4 (the protocol's 5 runs), PPO's 5 M budget, as queueC / queueF.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
/work/main/.venv-benchmarl/bin/python scripts/benchmarl_runs.py --levels level3_door --algos ippo --seeds 3 \
  --num-robots 100 --agent-steps 5000000 --swarms 4 --out runs/scale
