#!/bin/bash
# Late fall, the learning rate annealed to 0 (queueZ11_lr.sh), seeds 1 and 2 at 5 M, then seed 0 to 10 M (the
# rate and the std annealed over the 10 M), every checkpoint on validation seeds 500-507.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S seeds 1 2"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 1 2 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "lr_schedule={final: 0.0}" --tag lr0
date -u +"%H:%M:%S 10 M"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 10000000 \
  --at 1 2 3 4 5 6 7 8 9 10 --episodes 8 --out runs/curves --set "lr_schedule={final: 0.0}" --tag lr0-10m
date -u +"%H:%M:%S done"
