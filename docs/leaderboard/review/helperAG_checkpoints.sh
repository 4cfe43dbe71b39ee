#!/bin/bash
# queueAG's checkpoints scored on validation seeds 500-507 while its runs train (or after they were stopped at
# the session's end): the checkpoints nearest to the millions given, as curve_runs.py scores them, each
# evaluation kept where it is (curve_runs.py reads it, not reruns it). Usage: helperAG_checkpoints.sh 1 2 5
export OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
AT=("$@")
for pair in "q4 level3_door_n100_ppo-gnn-tuned+lr0-20m" "q3 level3_door_n100_ppo-gnn-tuned+graded-20m"; do
  set -- $pair
  (cd /work/clones/$1 && PYTHONPATH=$PWD $PY -c "
import sys; from pathlib import Path
sys.path.insert(0, 'scripts'); from curve_runs import checkpoint_curve
folder = Path('runs/curves/$2/seed0')
print(checkpoint_curve(folder, [float(m) for m in sys.argv[1:]], 8, 100, '$2'), flush=True)" "${AT[@]}") &
done
wait
