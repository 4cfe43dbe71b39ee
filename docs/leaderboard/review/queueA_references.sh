#!/bin/bash
# Tuned references on the validation seeds 500-507 at N = 100: the controller's gains (60 trials), then the
# velocity field's kappa (30 trials), on L3, L1, L4. From a clone at the commit in the log.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
for level in level3_door level1_translating level4_tunnel; do
  $PY -m baselines.tuning reference --kind analytic --level $level --num-robots 100 --trials 60 --episodes 8
done
for level in level3_door level1_translating level4_tunnel; do
  $PY -m baselines.tuning reference --kind analytic-velocity --level $level --num-robots 100 --trials 30 --episodes 8
done
