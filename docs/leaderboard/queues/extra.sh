#!/bin/bash
# run by hand after the queues, two at a time: Deep Sets PPO at N = 100 on L3, seeds 1 and 2
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
for s in 1 2; do
  /work/main/.venv/bin/python scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_n100_set --seeds $s &
done
wait
