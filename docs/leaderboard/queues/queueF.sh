#!/bin/bash
# lane F: IPPO seeds 1-2 and MAPPO (lr 1e-4) at N = 100 on level 3, PPO's 5 M budget
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv-benchmarl/bin/python
$PY scripts/benchmarl_runs.py --levels level3_door --algos mappo --seeds 0 --num-robots 100 --agent-steps 5000000 --swarms 4 --lr 1e-4 --out runs/scale
$PY scripts/benchmarl_runs.py --levels level3_door --algos ippo --seeds 1 2 --num-robots 100 --agent-steps 5000000 --swarms 4 --out runs/scale
echo QUEUE F DONE
