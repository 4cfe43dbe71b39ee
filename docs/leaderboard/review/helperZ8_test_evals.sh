#!/bin/bash
# Beside queueZ8: the test-seed evaluations of imitation-tuned's seeds 0-2, already trained (a model in place is
# kept), so that queueZ8's test phase only has seeds 3 and 4 left.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
date -u +"%H:%M:%S test 0-2"
/work/main/.venv/bin/python scripts/scale_runs.py --families imitation-tuned:level3_door:100 --seeds 0 1 2 --sizes 100 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
