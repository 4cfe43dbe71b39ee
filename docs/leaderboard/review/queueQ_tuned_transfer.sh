#!/bin/bash
# The controller's gains tuned on L3 at N = 20, 50 and 200 (60 trials, 8 validation seeds 500-507, as at N = 10
# and 100), then the reference rows on the test seeds at those N with analytic-tuned beside the paper's gains:
# the transfer matrix against a controller tuned at every N. From a clone (configs/tuned/ is written there).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
for n in 20 50 200; do
  date -u +"%H:%M:%S tuning N = $n"
  $PY -m baselines.tuning reference --kind analytic --level level3_door --num-robots $n --trials 60 --episodes 8
done
date -u +"%H:%M:%S reference rows"
$PY scripts/scale_runs.py --references level3_door --sizes 20 50 200 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
