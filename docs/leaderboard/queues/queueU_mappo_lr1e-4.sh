#!/bin/bash
# MAPPO at N = 100 on L3 with one critic output per robot and Adam 1e-4 (the step size not tried with that
# critic), PPO's 5 M budget; seeds $@ one after another.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
for s in "$@"; do
  /work/main/.venv-benchmarl/bin/python scripts/benchmarl_runs.py --levels level3_door --algos mappo --seeds $s \
    --num-robots 100 --agent-steps 5000000 --swarms 4 --critic-per-robot --lr 1e-4 --out runs/mappo_lr1e-4
done
