#!/bin/bash
# The controller's gains tuned on L3 at N = 200 (60 trials on validation seeds 500-507, as at N = 10, 20, 50 and
# 100; the study resumes where queue Q stopped), then its row on the test seeds (20 episodes, as at N = 20 and 50).
# A second worker (helperT_second_worker.sh) joins the same study; the count is shared (a94da84).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S tuning N = 200"
$PY -m baselines.tuning reference --kind analytic --level level3_door --num-robots 200 --trials 60 --episodes 8
# the second worker writes the best gains when its last trial ends
while pgrep -f "num-robots 200 --trials" > /dev/null; do sleep 30; done
date -u +"%H:%M:%S test-seed row N = 200"
$PY -m baselines.cli evaluate --scenario level3_door --set num_robots=200 --policy analytic-tuned --no-analytic \
  --episodes 20 --out runs/transfer_tuned/eval_n200
date -u +"%H:%M:%S done"
