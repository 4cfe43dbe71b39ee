#!/bin/bash
# PPO's learning curve to 20 M agent-steps on L3 at N = 100, seeds 1 and 2 beside queue D's seed 0, each
# checkpoint scored on 8 validation seeds. Usage: queueH_curves.sh <queue to wait for> <seed> [more seeds]
# (run from a clone at main's code; one seed per clone, started when that clone's queue ends).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
wait_for=$1; shift
while pgrep -f "queues/$wait_for" > /dev/null; do sleep 30; done
git log --oneline -1
$PY scripts/curve_runs.py --family ppo-tuned --level level3_door --seeds "$@" --agent-steps 20000000 --at 1 2 3 5 10 20 --episodes 8 --out runs/curves
