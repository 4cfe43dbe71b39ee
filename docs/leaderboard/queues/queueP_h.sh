#!/bin/bash
# After queueO_h.sh: the first stages (DAgger) of the same runs at N = 200.
while pgrep -f queueO_h.sh > /dev/null; do sleep 30; done
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_large_imitation_half level1_translating_mixed_large_imitation_half --seeds 0 1 2 3 4 --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_150_imitation_half level1_translating_mixed_150_imitation_half --seeds 0 1 2 3 4 --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_speed_imitation_half --seeds 0 --sizes 200
