#!/bin/bash
# Late fall, the running normalisation: ppo-anneal-full with VecNormalize's statistics frozen at 1 M agent-steps
# (normalize_until), L3 at N = 100, seed 0, 5 M agent-steps, a checkpoint every million scored on validation
# seeds 500-507. Starts after queueZ_gamma.sh.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueZ_gamma.sh" > /dev/null; do sleep 20; done
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set normalize_until=1000000 --tag freeze1m
date -u +"%H:%M:%S done"
