#!/bin/bash
# The baseline for queueZ19: ppo-gnn-tuned's record run at training seed 0 (constant learning rate, clone q3),
# its checkpoints at 1-5 M scored on validation seeds 500-507, as the probe's are.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
while pgrep -f queueZ19_gnn_lr.sh > /dev/null; do sleep 20; done
date -u +"%H:%M:%S evaluate"
$PY -c "
import sys; sys.path.insert(0, 'scripts')
from pathlib import Path
from curve_runs import checkpoint_curve
print(checkpoint_curve(Path('/work/clones/q3/runs/scale/level3_door_n100_ppo-gnn-tuned/seed0'), [1, 2, 3, 4, 5], 8, 100,
                       'ppo-gnn-tuned seed 0'))
"
date -u +"%H:%M:%S done"
