#!/bin/bash
# After queue V: ppo-anneal-full (ppo-anneal trained on the full 16 s episodes) on L3 at N = 100, seed 0, 5 M
# agent-steps, a checkpoint every million scored on validation seeds 500-507.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueV_anneal.sh" > /dev/null; do sleep 20; done
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves
date -u +"%H:%M:%S done"
