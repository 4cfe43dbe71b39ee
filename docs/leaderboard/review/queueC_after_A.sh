#!/bin/bash
# After queue A (the tuned references, in ../q1): the reference rows on the test seeds at N = 100 with the
# tuned gains, then the untuned families re-run at N = 100 on L3 for formation_score rows (5 seeds each).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while kill -0 3669 2>/dev/null; do sleep 60; done
mkdir -p configs/tuned && cp ../q1/configs/tuned/*.yaml configs/tuned/
ls configs/tuned
$PY scripts/scale_runs.py --references level3_door level1_translating level4_tunnel --sizes 100 --parallel 1 --out runs/scale
$PY scripts/scale_runs.py --families imitation+ppo:level3_door:100 ppo:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --parallel 1 --out runs/scale
