#!/bin/bash
# imitation+ppo (its first stage imitation_half comes with it) on one level at N = 100, five seeds, under the
# review's protocol: test rows for the board, validation rows for the model to ship. Their configuration
# was chosen before 2026-12-22 on the test seeds (configs/train/families/imitation+ppo.yaml says so).
# Usage: queueI_imitation.sh "<the queue to wait for, as its command line ends>" <level>, from a clone at
# main's code; here: "queueH_curves.sh queueG_after_restart.sh" level1_translating in q2, and
# "queueH_curves.sh queueF_after_restart.sh" level4_tunnel in q3.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
wait_for=$1; level=$2
while pgrep -f "queues/$wait_for" > /dev/null; do sleep 30; done
git log --oneline -1
$PY scripts/scale_runs.py --families imitation+ppo:$level:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
$PY scripts/scale_runs.py --families imitation+ppo:$level:100 imitation_half:$level:100 --seeds 0 1 2 3 4 --sizes 100 --split validation --parallel 1 --out runs/scale
