#!/bin/bash
# Late fall, the swarms in step: ppo-anneal-full with its 8 training swarms' episodes spread over the
# episode's length (stagger: swarm j's first episode cut after j/8 of it), so that a rollout of 32 steps
# holds every phase of the 16 s episode and not one; L3 at N = 100, seed 0, 5 M agent-steps, a checkpoint
# every million scored on validation seeds 500-507.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set stagger=true --tag stagger
date -u +"%H:%M:%S done"
