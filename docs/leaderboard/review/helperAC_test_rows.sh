#!/bin/bash
# Beside the queueAB runs (which go on to seeds 3 and 4): as soon as seeds 1 (q5) and 2 (q4) have their
# validation rows, give them and seed 0 (the 20 M probe, queueZ23, the same config) their test rows, so that
# these do not wait for seeds 3 and 4.
export PYTHONPATH=. OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
R=runs/scale/level3_door_n100_ppo-gnn-graded
test_rows() {  # clone, seeds...
  local c=$1; shift
  for s in "$@"; do until [ -f /work/clones/$c/$R/seed$s/eval_n100_validation/metrics.json ]; do sleep 30; done; done
  (cd /work/clones/$c && $PY scripts/scale_runs.py --families ppo-gnn-graded:level3_door:100 --seeds "$@" \
     --sizes 100 --split test --parallel 1 --out runs/scale)
  date -u +"%H:%M:%S $c: test rows of seeds $*"
}
test_rows q5 0 1
test_rows q4 2
