#!/bin/bash
# IPPO at N = 100 on L3, seed 4 (with queueR_ippo.sh's seed 3: the protocol's 5 runs); after MAPPO.
while pgrep -f queueQ_mappo.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
/work/main/.venv-benchmarl/bin/python scripts/benchmarl_runs.py --levels level3_door --algos ippo --seeds 4 \
  --num-robots 100 --agent-steps 5000000 --swarms 4 --out runs/scale
