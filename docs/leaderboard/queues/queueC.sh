#!/bin/bash
# lane C (a third process while A and B train): IPPO and MAPPO at N = 100 on level 3, PPO's 5 M budget
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv-benchmarl/bin/python
$PY scripts/benchmarl_runs.py --levels level3_door --algos ippo --seeds 0 --num-robots 100 --agent-steps 5000000 --swarms 4 --out runs/scale
$PY scripts/benchmarl_runs.py --levels level3_door --algos mappo --seeds 0 --num-robots 100 --agent-steps 5000000 --swarms 4 --out runs/scale
echo QUEUE C DONE
