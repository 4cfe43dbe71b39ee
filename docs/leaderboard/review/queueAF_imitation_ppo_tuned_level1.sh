#!/bin/bash
# imitation+ppo-tuned on level1_translating at N = 100 (the family was searched on L3 only; its keys are used unchanged),
# training seeds 0-4 in turn, each trained, then its validation rows (500-519), then its test rows (1000-1019),
# so that a queue cut short leaves whole seeds. The first stage
# (imitation_half-tuned) is trained where missing. The other level ran beside it from a second clone.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
for S in 0 1 2 3 4; do
  date -u +"%H:%M:%S seed $S"
  $PY scripts/scale_runs.py --families imitation+ppo-tuned:level1_translating:100 --seeds $S --sizes 100 --split validation --parallel 1 --out runs/scale
  $PY scripts/scale_runs.py --families imitation+ppo-tuned:level1_translating:100 --seeds $S --sizes 100 --split test --parallel 1 --out runs/scale
done
date -u +"%H:%M:%S done"
