#!/bin/bash
# lane G: mixed-size imitation+ppo with the speed field (learner.observe_speed), L3 then L1, seed 0; waits for lane E
cd /work/trainH
export PYTHONPATH=/work/trainH OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
while pgrep -f "configs level3_door_n100_set" > /dev/null; do sleep 20; done
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_mixed_speed_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
echo QUEUE G DONE
