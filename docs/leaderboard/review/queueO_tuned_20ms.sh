#!/bin/bash
# The controller's gains tuned at the learners' period on L3, then L1 and L4, at N = 100 (python -m baselines.tuning reference
# --period level: 60 trials, 8 validation seeds each, as at 2 ms), then its row on the test seeds
# (analytic-tuned@20ms). From a clone (configs/tuned/ is written there).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
for level in level3_door level1_translating level4_tunnel; do
  $PY -m baselines.tuning reference --kind analytic --period level --level $level --num-robots 100 --trials 60 --episodes 8
  $PY -m baselines.cli evaluate --scenario $level --set num_robots=100 --policy analytic-tuned@level --no-analytic --episodes 20 --out runs/scale/$level/reference_at_level_period/eval_n100 --quiet
done
